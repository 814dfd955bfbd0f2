// The one router of the REST API on a table of test routes: matching on the normalised path, 404 and
// 405 with Allow, HEAD, who may call a route (401 with WWW-Authenticate, 403), the rate limit, the
// JSON body, and what a handler throws turned into the API's error shape.
#include "server/net/router.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <future>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "server/io/json_input.hpp"
#include "server/net/api_error.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {
namespace {

using classroom::testing::ClassBench;
using nlohmann::json;

/// Answers with what the route saw: its params, its body and who called.
void echo(RouteCall& call) {
  call.done(json_response(200, {{"params", call.params},
                                {"body", call.body},
                                {"caller", static_cast<int>(call.caller.kind)},
                                {"session", call.caller.session}}));
}

class RouterTest : public ::testing::Test {
 protected:
  /// `token`: the teacher's (none: writes open); `rate`: commands a second allowed, 3 at once (0: any number).
  explicit RouterTest(std::optional<std::string> token = kTeacherToken, double rate = 0)
      : bench_(std::move(token)), limiter_(rate, 3) {
    router_.add({"GET", "/api/v1/things", Who::anyone, false, echo});
    router_.add({"POST", "/api/v1/things", Who::writer, true, echo});
    router_.add({"GET", "/api/v1/things/{id}", Who::anyone, false, echo});
    router_.add({"DELETE", "/api/v1/things/{id}", Who::teacher, false, echo, "removing things"});
    router_.add({"PUT", "/api/v1/things/{id}/parts/{part}", Who::writer, false, echo});
    router_.add({"GET", "/api/v1/queued", Who::queued, false, echo});
    router_.add({"POST", "/api/v1/throws/{what}", Who::anyone, false, [](RouteCall& call) {
                   const std::string& what = call.params[0];
                   if (what == "refused") throw classroom::Refused(classroom::Reason::conflict, "x", "not now");
                   if (what == "input") throw InputError("body.y", "must be a number");
                   if (what == "api") throw ApiError(418, "teapot", "short and stout", "z");
                   throw std::runtime_error("a defect");
                 }});
  }

  HttpResponse call(const std::string& method, const std::string& target, const std::string& body = {},
                    const std::string& token = kTeacherToken) {
    return answer(router_, request(method, target, body, token));
  }
  static json body_of(const HttpResponse& r) { return json::parse(r.body); }

  ClassBench bench_;
  RateLimiter limiter_;
  Router router_{bench_.room, limiter_};
};

TEST(NormalisePath, DropsDoubledAndTrailingSlashesAndDotSegments) {
  EXPECT_EQ(normalise_path("/api/v1/sessions/A//./controller/"), "/api/v1/sessions/A/controller");
  EXPECT_EQ(normalise_path("/api/v1/state"), "/api/v1/state");
  EXPECT_EQ(normalise_path("//api///v1/"), "/api/v1");
  EXPECT_EQ(normalise_path("/api/v1/sessions/A/../../state"), "/api/v1/state");
  EXPECT_EQ(normalise_path("/a/b/.."), "/a");
  EXPECT_EQ(normalise_path("/a/./b/."), "/a/b");
  EXPECT_EQ(normalise_path("/a/.b/..c"), "/a/.b/..c") << "only whole dot segments";
  EXPECT_EQ(normalise_path("/"), "/");
  EXPECT_EQ(normalise_path(""), "/");
}

TEST(NormalisePath, NeverClimbsAboveTheRoot) {
  EXPECT_EQ(normalise_path("/.."), "/");
  EXPECT_EQ(normalise_path("/../../.."), "/");
  EXPECT_EQ(normalise_path("/../api/v1/../../../etc/passwd"), "/etc/passwd");
  EXPECT_EQ(normalise_path("/a/../../b"), "/b");
}

TEST(NormalisePath, WorksOnTheDecodedPath) {
  std::string path;
  std::map<std::string, std::string> query;
  ASSERT_TRUE(parse_target("/api/v1/sessions/A/%2e%2E/%2E/state%2F", path, query));
  EXPECT_EQ(normalise_path(path), "/api/v1/sessions/state");
  ASSERT_TRUE(parse_target("/api/v1/x/%2e%2e%2f%2e%2e%2fstate", path, query));
  EXPECT_EQ(normalise_path(path), "/api/state") << "an encoded slash is a slash once decoded";
}

TEST(ParseJsonBody, IsAnObjectWhereTheRouteWantsOne) {
  EXPECT_EQ(parse_json_body("", true), json::object());
  EXPECT_EQ(parse_json_body("[1, 2]", false), json::array({1, 2}));
  EXPECT_EQ(parse_json_body(R"({"a": 1})", true), (json{{"a", 1}}));
  const auto refusal = [](const std::string& body, bool object) {
    try {
      parse_json_body(body, object);
    } catch (const ApiError& e) {
      EXPECT_EQ(e.status(), 400);
      EXPECT_EQ(e.field(), "body");
      return e.code();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal("{\"a\":", false), "invalid_json");
  EXPECT_EQ(refusal("[1, 2]", true), "invalid_field");
  EXPECT_EQ(refusal("3", true), "invalid_field");
  EXPECT_EQ(refusal(std::string(kMaxJsonDepth + 1, '[') + std::string(kMaxJsonDepth + 1, ']'), false), "invalid_json");
  EXPECT_EQ(refusal(std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']'), false), "accepted");
}

TEST_F(RouterTest, UnknownPathsAre404AndOtherMethods405WithAllow) {
  const HttpResponse missing = call("GET", "/api/v1/nope");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(error_of(missing)["code"], "not_found");
  EXPECT_EQ(error_of(missing)["field"], "path");
  EXPECT_EQ(call("GET", "/api/v1/things/3/more").status, 404) << "a pattern matches whole";
  const HttpResponse wrong = call("PATCH", "/api/v1/things", "{}");
  EXPECT_EQ(wrong.status, 405);
  EXPECT_EQ(error_of(wrong)["code"], "method_not_allowed");
  EXPECT_EQ(error_of(wrong)["field"], "method");
  EXPECT_EQ(header_of(wrong, "Allow"), "GET, HEAD, POST");
  EXPECT_EQ(header_of(call("POST", "/api/v1/things/3"), "Allow"), "GET, HEAD, DELETE");
  EXPECT_EQ(router_.allowed("/api/v1/things/3/parts/7"), "PUT");
  EXPECT_EQ(router_.allowed("/api/v1/nope"), "");
  EXPECT_TRUE(router_.owns("/api/v1/things/3"));
  EXPECT_FALSE(router_.owns("/api/v1/thingsx"));
}

TEST_F(RouterTest, HeadIsGetWithoutTheBody) {
  const HttpResponse head = call("HEAD", "/api/v1/things/5");
  EXPECT_EQ(head.status, 200);
  EXPECT_TRUE(head.head_only);
  EXPECT_EQ(body_of(head)["params"], json::array({"5"})) << "the GET's headers and length";
  EXPECT_FALSE(call("GET", "/api/v1/things/5").head_only);
  EXPECT_EQ(call("HEAD", "/api/v1/things/5/parts/1").status, 405) << "no GET there";
}

TEST_F(RouterTest, ThePathIsNormalisedBeforeAnyMatching) {
  EXPECT_EQ(body_of(call("GET", "/api/v1//things/./9/"))["params"], json::array({"9"}));
  EXPECT_EQ(body_of(call("GET", "/api/v1/things/9/../8"))["params"], json::array({"8"}));
  EXPECT_EQ(body_of(call("GET", "/api/v1/x/%2e%2e/things/7"))["params"], json::array({"7"}));
  EXPECT_EQ(call("GET", "/api/v1/things/../../../api/v1/nope").status, 404);
  EXPECT_EQ(body_of(call("PUT", "/api/v1/things/a/parts/b"))["params"], json::array({"a", "b"}));
}

TEST_F(RouterTest, AWriterRouteNeedsValidCredentials) {
  const HttpResponse none = call("POST", "/api/v1/things", "{}", "");
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(header_of(none, "WWW-Authenticate"), "Bearer");
  EXPECT_EQ(error_of(none)["code"], "unauthorized");
  EXPECT_EQ(error_of(none)["field"], "authorization");
  const HttpResponse unknown = call("POST", "/api/v1/things", "{}", "not-a-token");
  EXPECT_EQ(unknown.status, 403);
  EXPECT_EQ(error_of(unknown)["code"], "forbidden");
  EXPECT_EQ(header_of(unknown, "WWW-Authenticate"), "");
  const HttpResponse teacher = call("POST", "/api/v1/things", "{}");
  EXPECT_EQ(teacher.status, 200);
  EXPECT_EQ(body_of(teacher)["caller"], static_cast<int>(classroom::Caller::Kind::teacher));
  EXPECT_EQ(call("GET", "/api/v1/things", "", "").status, 200) << "reads are open";
  EXPECT_EQ(call("GET", "/api/v1/things", "", "not-a-token").status, 200);
}

TEST_F(RouterTest, AStudentsTokenPassesAWriterRouteForTheTypedCallToDecideButNoTeachersRoute) {
  const classroom::Created ada = bench_.fork("Ada");
  const HttpResponse write = call("PUT", "/api/v1/things/x/parts/y", "", ada.token);
  ASSERT_EQ(write.status, 200);
  EXPECT_EQ(body_of(write)["caller"], static_cast<int>(classroom::Caller::Kind::student));
  EXPECT_EQ(body_of(write)["session"], ada.id);
  const HttpResponse teach = call("DELETE", "/api/v1/things/3", "", ada.token);
  EXPECT_EQ(teach.status, 403);
  EXPECT_NE(error_of(teach)["message"].get<std::string>().find("removing things"), std::string::npos) << teach.body;
  EXPECT_EQ(call("DELETE", "/api/v1/things/3", "", "").status, 401);
  EXPECT_EQ(call("DELETE", "/api/v1/things/3").status, 200);
}

/// One command a second, three at once.
class LimitedRouterTest : public RouterTest {
 protected:
  LimitedRouterTest() : RouterTest(kTeacherToken, 1) {}
};

TEST_F(LimitedRouterTest, WhatIsNotAPlainReadIsRateLimited) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(call("POST", "/api/v1/things", "{}").status, 200);
  const HttpResponse limited = call("POST", "/api/v1/things", "{}");
  EXPECT_EQ(limited.status, 429);
  EXPECT_EQ(error_of(limited)["code"], "rate_limited");
  EXPECT_EQ(header_of(limited, "Retry-After"), "1");
  EXPECT_EQ(call("GET", "/api/v1/queued").status, 429) << "a read through a command queue";
  EXPECT_EQ(call("DELETE", "/api/v1/things/3").status, 429);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(call("GET", "/api/v1/things").status, 200);
  EXPECT_EQ(call("POST", "/api/v1/things", "{}", "").status, 401) << "the credentials first";
}

TEST_F(RouterTest, TheBodyIsJsonAndAnObjectWhereTheRouteWantsOne) {
  EXPECT_EQ(body_of(call("POST", "/api/v1/things"))["body"], json::object()) << "none: {}";
  EXPECT_EQ(body_of(call("POST", "/api/v1/things", R"({"a": [1]})"))["body"], (json{{"a", {1}}}));
  const HttpResponse broken = call("POST", "/api/v1/things", "{\"a\":");
  EXPECT_EQ(broken.status, 400);
  EXPECT_EQ(error_of(broken)["code"], "invalid_json");
  EXPECT_EQ(error_of(broken)["field"], "body");
  const HttpResponse deep = call("PUT", "/api/v1/things/1/parts/2", std::string(100, '[') + std::string(100, ']'));
  EXPECT_EQ(deep.status, 400);
  EXPECT_NE(error_of(deep)["message"].get<std::string>().find("deeper than 64"), std::string::npos);
  const HttpResponse array = call("POST", "/api/v1/things", "[1]");
  EXPECT_EQ(array.status, 400);
  EXPECT_EQ(error_of(array)["code"], "invalid_field");
  EXPECT_EQ(error_of(array)["field"], "body");
  EXPECT_EQ(body_of(call("PUT", "/api/v1/things/1/parts/2", "[1]"))["body"], json::array({1}))
      << "any JSON where the route takes it";
}

TEST_F(RouterTest, WhatAHandlerThrowsIsTheApisErrorShape) {
  const HttpResponse refused = call("POST", "/api/v1/throws/refused");
  EXPECT_EQ(refused.status, 409);
  EXPECT_EQ(body_of(refused), json::parse(R"({"error": {"code": "conflict", "message": "not now", "field": "x"}})"));
  const HttpResponse input = call("POST", "/api/v1/throws/input");
  EXPECT_EQ(input.status, 400);
  EXPECT_EQ(error_of(input)["field"], "body.y");
  EXPECT_EQ(call("POST", "/api/v1/throws/api").status, 418);
  const HttpResponse defect = call("POST", "/api/v1/throws/other");
  EXPECT_EQ(defect.status, 500);
  EXPECT_EQ(error_of(defect)["code"], "internal_error");
  EXPECT_TRUE(error_of(defect)["field"].is_null());
}

/// A server without a token: writes are open, to everyone.
class OpenRouterTest : public RouterTest {
 protected:
  OpenRouterTest() : RouterTest(std::nullopt) {}
};

TEST_F(OpenRouterTest, OpenWritesLetEveryoneThrough) {
  EXPECT_EQ(call("POST", "/api/v1/things", "{}", "").status, 200);
  EXPECT_EQ(call("POST", "/api/v1/things", "{}", "any-token").status, 200);
  EXPECT_EQ(call("DELETE", "/api/v1/things/3", "", "").status, 200);
}

TEST(RouterHeavy, AHeavyRouteRunsOffTheCallersThreadAndIsRefusedWhenTheWorkIsFull) {
  ClassBench bench;
  RateLimiter limiter(0, 3);
  Router router(bench.room, limiter);
  std::promise<void> open_gate;
  std::shared_future<void> gate = open_gate.get_future().share();
  router.add({"GET", "/api/v1/heavy/{wait}", Who::anyone, false,
              [gate](RouteCall& call) {
                if (call.params[0] == "wait") gate.wait();
                const auto id = std::hash<std::thread::id>{}(std::this_thread::get_id());
                call.done(json_response(200, {{"thread", std::to_string(id)}}));
              },
              "", true});
  const auto here = std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  const auto thread_of = [&](const std::string& path) {
    return json::parse(answer(router, request("GET", path)).body).at("thread").get<std::string>();
  };
  EXPECT_EQ(thread_of("/api/v1/heavy/now"), here) << "without its work a heavy route runs where it is called";

  HeavyWork heavy(1, 1);
  router.set_heavy_work(&heavy);
  EXPECT_NE(thread_of("/api/v1/heavy/now"), here);
  // Its job still counts for a moment after it answered.
  for (int k = 0; k < 500 && heavy.under_way() > 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(heavy.under_way(), 0u);
  auto blocked = std::make_shared<std::promise<HttpResponse>>();
  router.handle(request("GET", "/api/v1/heavy/wait"), [blocked](HttpResponse r) { blocked->set_value(std::move(r)); });
  const HttpResponse full = answer(router, request("GET", "/api/v1/heavy/now"));
  EXPECT_EQ(full.status, 503);
  EXPECT_EQ(error_of(full)["code"], "busy");
  EXPECT_EQ(header_of(full, "Retry-After"), "1");
  EXPECT_NE(error_of(full)["message"].get<std::string>().find("1 expensive requests"), std::string::npos);
  open_gate.set_value();
  EXPECT_EQ(blocked->get_future().get().status, 200);
}

}  // namespace
}  // namespace psplab::net
