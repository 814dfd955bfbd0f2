#pragma once
// One student session as the classroom holds it (roster.cpp, forks.cpp): the session, its history
// registration and the transport's attachment, in the order they must be freed.
#include <memory>
#include <string>

#include "server/classroom/classroom.hpp"

namespace psplab::classroom {

struct Classroom::Entry {
  std::string id, name, token_hash;        ///< the token itself is only in the reply that created the session
  std::uint64_t serial = 0;                ///< order of creation: the list's order
  std::string owner;                       ///< the student session whose branch quota this counts against ("" none)
  std::shared_ptr<Attachment> attachment;  ///< declared before the session: freed after it
  std::unique_ptr<live::LiveSession> session;
  live::HistoryRecorder::Registration history;  ///< ends (waiting for a poll of it) before the session is freed
  ~Entry() {
    if (session) session->stop();  // before the attachment its event handler publishes to
  }
};

/// The member an entry lends (it keeps the entry alive).
inline Member member_of(const std::shared_ptr<Classroom::Entry>& e) {
  return {e->id, e->name, e->token_hash, e->serial, e->session.get(), &e->history.history(), e->attachment.get(), e};
}

}  // namespace psplab::classroom
