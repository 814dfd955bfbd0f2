// The site over the class's router, without sockets: the Host and content checks first, the API's
// paths normalised and routed (with the probes' root paths), OPTIONS from the router's table, /ws
// and the static files, and a refusal logged with who asked.
#include "server/net/site.hpp"

#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <vector>

#include "tests/server/net/class_testing.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;

class SiteTest : public ::testing::Test {
 protected:
  /// `r` through a site of its own on the rig's router (whose log this test reads).
  HttpResponse call(HttpRequest r) { return answer(site_, std::move(r)); }
  HttpResponse call(const std::string& method, const std::string& target) { return call(request(method, target)); }
  std::vector<std::string> lines() {
    const std::lock_guard lock(mutex_);
    return lines_;
  }

  ClassRig rig_{std::string(kTeacherToken), 3};
  std::mutex mutex_;
  std::vector<std::string> lines_;
  Site site_{rig_.router, StaticFiles({}), rig_.origins, [this](const std::string& line) {
               const std::lock_guard lock(mutex_);
               lines_.push_back(line);
             }};
};

TEST_F(SiteTest, TheApisPathsAreNormalisedAndRouted) {
  EXPECT_EQ(call("GET", "/api/v1//state/").status, 200);
  EXPECT_EQ(call("GET", "/api/v1/sessions/../state").status, 200);
  EXPECT_EQ(call("GET", "/api/v1/sessions/").status, 200) << "the class's routes on the same router";
  EXPECT_EQ(json::parse(call("GET", "/healthz").body)["status"], "ok") << "the probes' root path";
  EXPECT_EQ(call("GET", "/metrics").content_type, "text/plain; version=0.0.4; charset=utf-8");
  EXPECT_EQ(call("GET", "/api/v1/nope").status, 404);
}

TEST_F(SiteTest, OptionsAnswersTheRoutersMethods) {
  const HttpResponse session = call("OPTIONS", "/api/v1/sessions/ab12cd34/");
  EXPECT_EQ(session.status, 204);
  EXPECT_EQ(header_of(session, "Allow"), "GET, HEAD, DELETE, OPTIONS");
  EXPECT_EQ(header_of(call("OPTIONS", "/api/v1/controller"), "Allow"), "GET, HEAD, PATCH, OPTIONS");
  EXPECT_EQ(call("OPTIONS", "/api/v1/nope").status, 404);
  EXPECT_EQ(header_of(call("OPTIONS", "/app.js"), "Allow"), "GET, HEAD, OPTIONS") << "a static file's";
}

TEST_F(SiteTest, TheHostAndTheContentTypeAreCheckedFirst) {
  HttpRequest foreign = request("GET", "/api/v1/state");
  foreign.host = "evil.example:8080";
  EXPECT_EQ(error_of(call(foreign))["code"], "forbidden_host");
  HttpRequest form = request("POST", "/api/v1/sim/pause");
  form.content_type = "application/x-www-form-urlencoded";
  EXPECT_EQ(call(form).status, 415);
  EXPECT_EQ(call("POST", "/api/v1/sim/pause").status, 200) << "application/json";
}

TEST_F(SiteTest, TheRestIsTheWebSocketAndTheStaticFiles) {
  EXPECT_EQ(call("GET", "/ws").status, 426);
  EXPECT_EQ(call("GET", "/foxglove").status, 426);
  const HttpResponse index = call("GET", "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(index.body, fallback_index_page()) << "no index.html in the web folder";
  const HttpResponse post = call("POST", "/index.html");
  EXPECT_EQ(post.status, 405);
  EXPECT_EQ(header_of(post, "Allow"), "GET, HEAD");
  EXPECT_EQ(call("GET", "/nope.js").status, 404);
}

TEST_F(SiteTest, ARefusalIsLoggedWithWhoAsked) {
  call("GET", "/api/v1/nope");
  call("GET", "/api/v1/state");
  const std::vector<std::string> logged = lines();
  ASSERT_EQ(logged.size(), 1u) << "refusals only";
  EXPECT_EQ(logged[0].rfind("refused GET /api/v1/nope from 127.0.0.1:5123: 404 no such endpoint", 0), 0u) << logged[0];
}

}  // namespace
}  // namespace psplab::net
