#pragma once
// Small helpers of the net unit tests: the classroom tests' live session (the circle with DGFNC, no
// real-time priority, small rings), a request as a client on loopback sends it, a handler's answer
// waited for, and what a response says.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "server/net/http_message.hpp"
#include "tests/server/classroom/classroom_testing.hpp"

namespace psplab::net {

using classroom::testing::kTeacherToken;
using classroom::testing::test_session_config;

/// `method` `target` from 127.0.0.1:5123 to 127.0.0.1:8080 with a JSON `body` (its content type
/// always said), and `token` as its bearer token unless empty.
inline HttpRequest request(const std::string& method, const std::string& target, const std::string& body = {},
                           const std::string& token = kTeacherToken) {
  HttpRequest r;
  r.method = method;
  EXPECT_TRUE(parse_target(target, r.path, r.query)) << target;
  r.body = body;
  r.content_type = "application/json";
  r.host = "127.0.0.1:8080";
  if (!token.empty()) r.authorization = "Bearer " + token;
  r.client = "127.0.0.1:5123";
  r.client_key = "127.0.0.1";
  return r;
}

/// `handler.handle(r, done)` (a router, a site, …), waiting for its answer, maybe later on another thread.
template <class Handler>
HttpResponse answer(Handler& handler, HttpRequest r) {
  auto answered = std::make_shared<std::promise<HttpResponse>>();
  auto future = answered->get_future();
  const std::string what = r.method + " " + r.path;
  handler.handle(std::move(r), [answered](HttpResponse x) { answered->set_value(std::move(x)); });
  EXPECT_EQ(future.wait_for(std::chrono::seconds(10)), std::future_status::ready) << what;
  return future.get();
}

/// The {"code", "message", "field"} of an error response.
inline nlohmann::json error_of(const HttpResponse& r) { return nlohmann::json::parse(r.body).at("error"); }

/// The value of header `name` of `r`, "" when it has none.
inline std::string header_of(const HttpResponse& r, const std::string& name) {
  for (const auto& [n, v] : r.headers)
    if (n == name) return v;
  return {};
}

}  // namespace psplab::net
