#include "server/classroom/refusal.hpp"

namespace psplab::classroom {

std::string_view code_name(Reason reason) {
  switch (reason) {
    case Reason::invalid: return "invalid_field";
    case Reason::unauthorized: return "unauthorized";
    case Reason::forbidden: return "forbidden";
    case Reason::gains_locked: return "gains_locked";
    case Reason::not_found: return "not_found";
    case Reason::conflict: return "conflict";
    case Reason::busy: return "busy";
    case Reason::queue_full: return "busy";
    case Reason::stopped: return "stopped";
    case Reason::too_large: return "too_large";
    case Reason::rate_limited: return "rate_limited";
    case Reason::insufficient_storage: return "insufficient_storage";
    case Reason::store_failing: return "store_failing";
    case Reason::internal: return "internal_error";
  }
  return "internal_error";
}

Refusal from_command(const live::CommandError& error) {
  Reason reason = Reason::internal;
  switch (error.code) {
    case live::ErrorCode::invalid: reason = Reason::invalid; break;
    case live::ErrorCode::not_found: reason = Reason::not_found; break;
    case live::ErrorCode::conflict: reason = Reason::conflict; break;
    case live::ErrorCode::busy: reason = Reason::queue_full; break;
    case live::ErrorCode::stopped: reason = Reason::stopped; break;
    case live::ErrorCode::internal: reason = Reason::internal; break;
  }
  return {reason, error.field, error.message, 0};
}

Refusal store_refusal(const store::StoreError& error) {
  if (error.full())
    return {Reason::insufficient_storage, "store", "not kept: the store is full (" + std::string(error.what()) + ")",
            0};
  return {Reason::store_failing, "store", "not kept: the store failed (" + std::string(error.what()) + ")", 0};
}

}  // namespace psplab::classroom
