#pragma once
// The one error shape of the API, REST and socket alike:
//   {"error": {"code": "…", "message": "…", "field": "…"}}   (field is null when no field is at fault)
// with the HTTP status that goes with it.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "server/classroom/refusal.hpp"
#include "server/net/http_message.hpp"

namespace psplab::net {

/// A refused request: thrown by routes, turned into an error response by the router.
class ApiError : public std::runtime_error {
 public:
  /// `status` the HTTP status (400…503), `code` a stable machine-readable name ("invalid_field",
  /// "unauthorized", …), `message` for people, `field` the offending JSON path or "" for none.
  ApiError(int status, std::string code, const std::string& message, std::string field = {})
      : std::runtime_error(message), status_(status), code_(std::move(code)), field_(std::move(field)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  int status_;
  std::string code_;
  std::string field_;
};

/// The error body {"error": {"code", "message", "field"}}.
nlohmann::json error_json(const std::string& code, const std::string& message, const std::string& field);
/// error_json() as the text of a response body.
std::string error_body(const std::string& code, const std::string& message, const std::string& field);
/// A complete error response.
HttpResponse error_response(int status, const std::string& code, const std::string& message,
                            const std::string& field = {});
/// The response for a caught ApiError.
HttpResponse error_response(const ApiError& e);
/// The HTTP status of a classroom refusal (invalid 400, unauthorized 401, forbidden and gains_locked
/// 403, not_found 404, conflict 409, too_large 413, queue_full 429, internal 500, busy, stopped and
/// store_failing 503, insufficient_storage 507).
int http_status(classroom::Reason reason);
/// The response for a classroom refusal (401 with WWW-Authenticate, 429 with Retry-After).
HttpResponse error_response(const classroom::Refusal& refusal);
/// The response for the exception being handled (call it inside a catch block): an ApiError or a classroom refusal as
/// it says, an InputError as 400 invalid_field naming its field, a store's failure as store_refusal() says, anything
/// else 500 internal_error (a defect: answered, and logged by the site, and the server goes on).
HttpResponse current_error_response();

}  // namespace psplab::net
