// The API's one error shape: its body, each classroom refusal's status and headers, and what a
// caught exception answers.
#include "server/net/api_error.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "server/io/json_input.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {
namespace {

using classroom::Reason;
using nlohmann::json;

/// The response current_error_response() makes of `thrown`.
template <class E>
HttpResponse answer_to(const E& thrown) {
  try {
    throw thrown;
  } catch (...) {
    return current_error_response();
  }
}

TEST(ApiError, TheBodyNamesCodeMessageAndFieldOrNull) {
  EXPECT_EQ(error_json("conflict", "not now", "name"),
            json::parse(R"({"error": {"code": "conflict", "message": "not now", "field": "name"}})"));
  EXPECT_TRUE(error_json("conflict", "not now", "")["error"]["field"].is_null());
  const HttpResponse r = error_response(409, "conflict", "not now");
  EXPECT_EQ(r.status, 409);
  EXPECT_EQ(r.error_message, "not now");
  EXPECT_EQ(json::parse(error_body("x", "bad \xff byte", "")).at("error").at("message"), "bad \xef\xbf\xbd byte")
      << "invalid UTF-8 replaced";
}

TEST(ApiError, EachRefusalHasItsStatus) {
  for (const auto& [reason, status] : std::vector<std::pair<Reason, int>>{{Reason::invalid, 400},
                                                                          {Reason::unauthorized, 401},
                                                                          {Reason::forbidden, 403},
                                                                          {Reason::gains_locked, 403},
                                                                          {Reason::not_found, 404},
                                                                          {Reason::conflict, 409},
                                                                          {Reason::too_large, 413},
                                                                          {Reason::queue_full, 429},
                                                                          {Reason::internal, 500},
                                                                          {Reason::busy, 503},
                                                                          {Reason::stopped, 503}})
    EXPECT_EQ(http_status(reason), status) << classroom::code_name(reason);
}

TEST(ApiError, ARefusalsResponseCarriesItsHeaders) {
  const HttpResponse unauthorized =
      error_response(classroom::Refused(Reason::unauthorized, "authorization", "a token").refusal());
  EXPECT_EQ(unauthorized.status, 401);
  EXPECT_EQ(header_of(unauthorized, "WWW-Authenticate"), "Bearer");
  EXPECT_EQ(error_of(unauthorized),
            json::parse(R"({"code": "unauthorized", "message": "a token", "field": "authorization"})"));
  const HttpResponse full = error_response(classroom::Refused(Reason::queue_full, "", "full").refusal());
  EXPECT_EQ(full.status, 429);
  EXPECT_EQ(header_of(full, "Retry-After"), "1");
  EXPECT_EQ(error_of(full)["code"], "busy");
  const HttpResponse locked =
      error_response(classroom::Refused(Reason::gains_locked, "authorization", "locked").refusal());
  EXPECT_EQ(error_of(locked)["code"], "gains_locked");
  EXPECT_TRUE(locked.headers.empty());
}

TEST(ApiError, ACaughtExceptionIsAnsweredAsItSays) {
  const HttpResponse api = answer_to(ApiError(418, "teapot", "short and stout", "z"));
  EXPECT_EQ(api.status, 418);
  EXPECT_EQ(error_of(api)["field"], "z");
  const HttpResponse refused = answer_to(classroom::Refused(Reason::not_found, "session", "no such session"));
  EXPECT_EQ(refused.status, 404);
  EXPECT_EQ(error_of(refused)["code"], "not_found");
  const HttpResponse input = answer_to(InputError("body.speed", "must be a factor"));
  EXPECT_EQ(input.status, 400);
  EXPECT_EQ(error_of(input)["code"], "invalid_field");
  EXPECT_EQ(error_of(input)["field"], "body.speed");
  const HttpResponse defect = answer_to(std::logic_error("a defect"));
  EXPECT_EQ(defect.status, 500);
  EXPECT_EQ(error_of(defect)["message"], "internal error: a defect");
  EXPECT_EQ(answer_to(42).status, 500);
}

}  // namespace
}  // namespace psplab::net
