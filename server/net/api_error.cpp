#include "server/net/api_error.hpp"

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

HttpResponse error_response(const ApiError& e) {
  return error_response(e.status(), e.code(), e.what(), e.field());
}

HttpResponse current_error_response() {
  try {
    throw;
  } catch (const ApiError& e) {
    return error_response(e);
  } catch (const InputError& e) {
    return error_response(400, "invalid_field", e.message(), e.field());
  } catch (const std::exception& e) {
    return error_response(500, "internal_error", std::string("internal error: ") + e.what());
  } catch (...) {
    return error_response(500, "internal_error", "internal error: unknown exception");
  }
}

}  // namespace psplab::net
