#pragma once
// The classroom's typed refusals: why a call of the class's domain was not done, the field at
// fault and a message for people. server/net maps each reason to an HTTP status and the API's error
// shape; nothing here knows HTTP.
#include <stdexcept>
#include <string>
#include <string_view>

#include "server/live/command.hpp"
#include "server/store/sqlite_db.hpp"

namespace psplab::classroom {

/// Why a call was refused.
enum class Reason {
  invalid,               ///< bad input: `field` names it, the message the value and the limit
  unauthorized,          ///< no credentials where a token is needed
  forbidden,             ///< credentials that do not give this right
  gains_locked,          ///< a student's controller change while the teacher locked the gains
  not_found,             ///< no such session, entry or robot
  conflict,              ///< not now: a limit reached, a name taken, a challenge being scored
  busy,                  ///< the session is busy or stopped for the moment; retry shortly
  queue_full,            ///< the session's command queue is full; retry shortly
  stopped,               ///< the session is not running
  too_large,             ///< more bytes than an entry may hold
  rate_limited,          ///< too many tries from one address: retry after `retry_after_s`
  insufficient_storage,  ///< the store is full: what was asked could not be kept
  store_failing,         ///< the store failed otherwise (read-only, gone): retry when it is back
  internal,              ///< a defect or an unforeseen failure
};

/// A refusal: its reason, the offending field ("" for none) and a message naming the limit.
struct Refusal {
  Reason reason = Reason::invalid;
  std::string field;
  std::string message;
  double retry_after_s = 0;  ///< rate_limited: [s] until the next try may succeed
};

/// A refusal thrown through the classroom's calls; the caller turns it into its own error shape.
class Refused : public std::runtime_error {
 public:
  Refused(Reason reason, std::string field, const std::string& message, double retry_after_s = 0)
      : std::runtime_error(message), refusal_{reason, std::move(field), message, retry_after_s} {}
  explicit Refused(Refusal refusal) : std::runtime_error(refusal.message), refusal_(std::move(refusal)) {}
  const Refusal& refusal() const { return refusal_; }

 private:
  Refusal refusal_;
};

/// The stable machine-readable name of `reason` ("invalid_field", "gains_locked", …).
std::string_view code_name(Reason reason);
/// A live command's refusal as the classroom's.
Refusal from_command(const live::CommandError& error);
/// A store's failure as a refusal naming the store (field "store"): insufficient_storage when it is
/// full, else store_failing.
Refusal store_refusal(const store::StoreError& error);

}  // namespace psplab::classroom
