#include "server/net/api_error.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "server/io/json_input.hpp"

namespace psplab::net {

nlohmann::json error_json(const std::string& code, const std::string& message, const std::string& field) {
  nlohmann::json error = {{"code", code}, {"message", message}, {"field", nullptr}};
  if (!field.empty()) error["field"] = field;
  return nlohmann::json{{"error", error}};
}

std::string error_body(const std::string& code, const std::string& message, const std::string& field) {
  return error_json(code, message, field).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

HttpResponse error_response(int status, const std::string& code, const std::string& message, const std::string& field) {
  HttpResponse r;
  r.status = status;
  r.body = error_body(code, message, field);
  r.error_message = message;
  return r;
}

HttpResponse error_response(const ApiError& e) { return error_response(e.status(), e.code(), e.what(), e.field()); }

int http_status(classroom::Reason reason) {
  using classroom::Reason;
  switch (reason) {
    case Reason::invalid: return 400;
    case Reason::unauthorized: return 401;
    case Reason::forbidden: return 403;
    case Reason::gains_locked: return 403;
    case Reason::not_found: return 404;
    case Reason::conflict: return 409;
    case Reason::too_large: return 413;
    case Reason::rate_limited: return 429;
    case Reason::queue_full: return 429;
    case Reason::internal: return 500;
    case Reason::busy: return 503;
    case Reason::stopped: return 503;
    case Reason::insufficient_storage: return 507;
    case Reason::store_failing: return 503;
  }
  return 500;
}

HttpResponse error_response(const classroom::Refusal& refusal) {
  HttpResponse r = error_response(http_status(refusal.reason), std::string(classroom::code_name(refusal.reason)),
                                  refusal.message, refusal.field);
  if (refusal.reason == classroom::Reason::unauthorized) r.headers.emplace_back("WWW-Authenticate", "Bearer");
  if (refusal.reason == classroom::Reason::queue_full) r.headers.emplace_back("Retry-After", "1");
  if (refusal.reason == classroom::Reason::rate_limited)
    r.headers.emplace_back("Retry-After", std::to_string(static_cast<long long>(std::ceil(refusal.retry_after_s))));
  return r;
}

HttpResponse current_error_response() {
  try {
    throw;
  } catch (const ApiError& e) {
    return error_response(e);
  } catch (const classroom::Refused& e) {
    return error_response(e.refusal());
  } catch (const InputError& e) {
    return error_response(400, "invalid_field", e.message(), e.field());
  } catch (const store::StoreError& e) {
    return error_response(classroom::store_refusal(e));
  } catch (const std::exception& e) {
    return error_response(500, "internal_error", std::string("internal error: ") + e.what());
  } catch (...) {
    return error_response(500, "internal_error", "internal error: unknown exception");
  }
}

}  // namespace psplab::net
