#include "server/net/api_routes.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "server/io/sample_fields.hpp"
#include "server/net/api_error.hpp"
#include "tests/server/io/sample_testing.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;

/// Routes over a session that is built but not started: reads work, commands answer "stopped".
class ApiRoutesTest : public ::testing::Test {
 protected:
  ApiRoutesTest() = default;
  /// A session that starts paused once started (tests that start it step it by hand).
  explicit ApiRoutesTest(bool start_paused) : session_{test_session_config(start_paused)} {}

  HttpResponse call(const std::string& method, const std::string& target, const std::string& body = {},
                    const std::string& authorization = "Bearer secret-token",
                    const std::string& type = "application/json") {
    HttpRequest r;
    r.method = method;
    EXPECT_TRUE(parse_target(target, r.path, r.query));
    r.body = body;
    r.content_type = body.empty() ? "" : type;
    r.authorization = authorization;
    r.client = "127.0.0.1:1";
    r.client_key = "127.0.0.1";
    std::optional<HttpResponse> response;
    routes_.handle(r, [&](HttpResponse x) { response = std::move(x); });
    EXPECT_TRUE(response) << "answered synchronously";
    return response.value_or(HttpResponse{});
  }

  static json error_of(const HttpResponse& r) { return json::parse(r.body).at("error"); }
  static std::string header(const HttpResponse& r, const std::string& name) {
    for (const auto& [n, v] : r.headers)
      if (n == name) return v;
    return {};
  }

  live::LiveSession session_{test_session_config()};
  AccessPolicy access_{std::string("secret-token"), false, true};
  RateLimiter limiter_{1, 3};
  NetMetrics metrics_;
  live::HistoryRecorder recorder_{[](const std::string&) {}};
  live::HistoryRecorder::Registration history_ = recorder_.add("main", session_);
  ApiRoutes routes_{{session_, history_.history(), recorder_, access_, limiter_, metrics_,
                     std::chrono::steady_clock::now()}};
};

TEST_F(ApiRoutesTest, ReadsAnswer) {
  const HttpResponse state = call("GET", "/api/v1/state");
  EXPECT_EQ(state.status, 200);
  EXPECT_EQ(json::parse(state.body)["step"], 0);
  EXPECT_EQ(call("GET", "/api/v1/schema").status, 200);
  EXPECT_EQ(json::parse(call("GET", "/api/v1/openapi.json").body)["openapi"], "3.1.0");
  const HttpResponse metrics = call("GET", "/api/v1/metrics");
  EXPECT_EQ(metrics.content_type, "text/plain; version=0.0.4; charset=utf-8");
  EXPECT_NE(metrics.body.find("psplab_loop_overruns_total 0\n"), std::string::npos);
  EXPECT_TRUE(call("HEAD", "/api/v1/healthz").head_only);
}

TEST_F(ApiRoutesTest, UnknownPathsAndMethods) {
  const HttpResponse missing = call("GET", "/api/v1/nope");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(error_of(missing)["field"], "path");
  const HttpResponse wrong = call("POST", "/api/v1/controller", "{}");
  EXPECT_EQ(wrong.status, 405);
  EXPECT_EQ(header(wrong, "Allow"), "GET, HEAD, PATCH");
  EXPECT_EQ(call("GET", "/api/v1/disturbances/3").status, 405);
}

TEST_F(ApiRoutesTest, WritesNeedTheToken) {
  const HttpResponse none = call("POST", "/api/v1/sim/pause", "", "");
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(header(none, "WWW-Authenticate"), "Bearer");
  EXPECT_EQ(call("POST", "/api/v1/sim/pause", "", "Bearer nope").status, 403);
  EXPECT_EQ(call("GET", "/api/v1/state", "", "").status, 200);
}

TEST_F(ApiRoutesTest, BodiesAreJson) {
  EXPECT_EQ(error_of(call("PATCH", "/api/v1/sim", "{\"speed\":")).at("code"), "invalid_json");
  const HttpResponse range =
      call("PATCH", "/api/v1/sim", "{\"speed\": 100}", "Bearer secret-token", "application/json; charset=utf-8");
  EXPECT_EQ(range.status, 400);
  EXPECT_EQ(error_of(range)["field"], "speed");
}

TEST_F(ApiRoutesTest, ValidCommandsReachTheSession) {
  const HttpResponse r = call("POST", "/api/v1/sim/step", "{\"steps\": 2}");
  EXPECT_EQ(r.status, 503);  // built, never started
  EXPECT_EQ(error_of(r)["code"], "stopped");
}

TEST_F(ApiRoutesTest, CommandsAreRateLimitedReadsAreNot) {
  for (int i = 0; i < 3; ++i) EXPECT_NE(call("POST", "/api/v1/sim/pause").status, 429);
  const HttpResponse limited = call("POST", "/api/v1/sim/pause");
  EXPECT_EQ(limited.status, 429);
  EXPECT_EQ(header(limited, "Retry-After"), "1");
  EXPECT_EQ(call("GET", "/api/v1/controller/snapshot").status, 429);  // runs through the command queue
  for (int i = 0; i < 10; ++i) EXPECT_EQ(call("GET", "/api/v1/state").status, 200);
}

TEST_F(ApiRoutesTest, QueryAndPathParameters) {
  EXPECT_EQ(error_of(call("GET", "/api/v1/history?robot=5")).at("field"), "query.robot");
  EXPECT_EQ(error_of(call("GET", "/api/v1/history?limit=0")).at("field"), "query.limit");
  EXPECT_EQ(error_of(call("GET", "/api/v1/history?format=csv&fields=time")).at("field"), "query.fields");
  EXPECT_EQ(error_of(call("DELETE", "/api/v1/ghosts/zero")).at("field"), "path.id");
  EXPECT_EQ(call("GET", "/api/v1/controller?robot=2").status, 404);
  EXPECT_EQ(json::parse(call("GET", "/api/v1/history?since=0").body)["samples"].size(), 0u);
}

TEST_F(ApiRoutesTest, APostedScenarioIsValidatedBeforeItIsSubmitted) {
  const HttpResponse bad =
      call("POST", "/api/v1/session/scenario", R"({"trajectory": {"kind": "circle", "radius": 0.5}})");
  EXPECT_EQ(bad.status, 400);
  EXPECT_EQ(error_of(bad)["field"], "trajectory.radius");
  const HttpResponse file = call("POST", "/api/v1/session/scenario",
                                 R"({"trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
                                     "warm_start": {"rules_file": "../../etc/passwd"}})");
  EXPECT_EQ(file.status, 400);
  EXPECT_EQ(error_of(file)["field"], "warm_start.rules_file");
  EXPECT_EQ(call("POST", "/api/v1/session/scenario", "{}", "").status, 401) << "a write";
  const HttpResponse good =
      call("POST", "/api/v1/session/scenario", R"({"trajectory": {"kind": "circle"}, "controller": {"kind": "pid"}})");
  EXPECT_EQ(good.status, 503) << "valid, then submitted to a session that never started";
}

TEST_F(ApiRoutesTest, APostedScenarioNeedsABody) {
  EXPECT_EQ(error_of(call("POST", "/api/v1/session/scenario")).at("field"), "body");
}

TEST_F(ApiRoutesTest, WithoutADemosFolderThereAreNoDemos) {
  EXPECT_EQ(json::parse(call("GET", "/api/v1/demos").body), json::parse(R"({"demos": []})"));
  const HttpResponse missing = call("GET", "/api/v1/demos/push");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(error_of(missing)["field"], "path.name");
}

/// Routes over a started, paused session stepped by hand.
class ApiRoutesHistoryTest : public ApiRoutesTest {
 protected:
  ApiRoutesHistoryTest() : ApiRoutesTest(true) {}
  void SetUp() override { session_.start(); }
  void TearDown() override { session_.stop(); }
};

TEST_F(ApiRoutesHistoryTest, JsonAndCsvHaveEveryFieldOfTheTableUnderItsName) {
  ASSERT_TRUE(session_.call(live::StepN{5}).ok);
  const json samples = json::parse(call("GET", "/api/v1/history?since=0").body).at("samples");
  ASSERT_EQ(samples.size(), 5u);
  const HttpResponse csv = call("GET", "/api/v1/history?since=0&format=csv");
  EXPECT_EQ(csv.content_type, "text/csv; charset=utf-8");
  std::istringstream lines(csv.body);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header, sample_fields_csv_header());
  for (const json& sample : samples) {
    ASSERT_EQ(sample.size(), kSampleFieldCount);
    std::string line;
    ASSERT_TRUE(std::getline(lines, line));
    const auto cells = psplab::testing::split_csv_line(line);
    ASSERT_EQ(cells.size(), kSampleFieldCount) << line;
    for (std::size_t i = 0; i < kSampleFieldCount; ++i) {
      ASSERT_TRUE(sample.contains(kSampleFieldNames[i])) << kSampleFieldNames[i];
      EXPECT_EQ(std::stod(cells[i]), sample[kSampleFieldNames[i]].get<double>()) << kSampleFieldNames[i] << " in both";
    }
  }
  const json latest = json::parse(call("GET", "/api/v1/state").body)["robots"][0]["sample"];
  EXPECT_EQ(latest, samples.back()) << "GET /state's sample is the same object";
}

TEST_F(ApiRoutesHistoryTest, AWindowIsReadFromTheHistoryInPartsThatNameTheirDecimation) {
  ASSERT_TRUE(session_.call(live::StepN{800}).ok);
  recorder_.poll_once();
  const HttpResponse r = call("GET", "/api/v1/history?window=0.5&decimation=10&fields=tool_error,theta_1");
  ASSERT_EQ(r.status, 200) << r.body;
  const json body = json::parse(r.body);
  EXPECT_EQ(header(r, "X-Next-Step"), "800");
  ASSERT_EQ(body.at("parts").size(), 1u);
  EXPECT_EQ(body.at("parts")[0].at("decimation"), 10);
  EXPECT_EQ(body.at("parts")[0].at("from_step"), 300);
  EXPECT_EQ(body.at("fields"), json::parse(R"(["step", "tool_error", "theta_1", "robot"])"));
}

TEST_F(ApiRoutesHistoryTest, EveryWindowParameterIsCheckedNamingItsLimit) {
  ASSERT_TRUE(session_.call(live::StepN{100}).ok);
  for (const auto& [query, field, words] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"window=0", "query.window", "[0.001, 600]"},
           {"window=600.5", "query.window", "[0.001, 600]"},
           {"window=ten", "query.window", "got 'ten'"},
           {"window=5&since=0", "query.since", "not both"},
           {"window=5&format=csv", "query.format", "JSON only"},
           {"window=5&fields=edot_1", "query.fields", "does not keep \"edot_1\""},
           {"window=5&fields=nope", "query.fields", "unknown field"},
           {"window=5&decimation=0", "query.decimation", "[1, 100000]"},
           {"window=5&until=-1", "query.until", "whole number in [0, "},
           {"since=0&until=5", "query.until", "give window=S too"},
           {"window=5&limit=70000", "query.limit", "[1, 65536]"},
           {"window=0.1&limit=50", "query.limit", "more than limit = 50"},
       }) {
    const HttpResponse r = call("GET", "/api/v1/history?" + query);
    EXPECT_EQ(r.status, 400) << query;
    EXPECT_EQ(error_of(r)["field"], field) << query;
    EXPECT_NE(error_of(r)["message"].get<std::string>().find(words), std::string::npos) << query << ": " << r.body;
  }
  EXPECT_EQ(call("GET", "/api/v1/history?window=5&robot=3").status, 404);
}

TEST_F(ApiRoutesHistoryTest, MetricsNameTheBytesEverySessionsHistoryHolds) {
  ASSERT_TRUE(session_.call(live::StepN{10}).ok);
  recorder_.poll_once();
  const std::string text = call("GET", "/api/v1/metrics").body;
  const auto bytes = static_cast<double>(live::HistoryLayout::for_period(1e-3).robot_bytes());
  EXPECT_NE(text.find("psplab_history_bytes{session=\"main\"} " + prometheus_number(bytes) + "\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("psplab_history_budget_bytes " + prometheus_number(16e6) + "\n"), std::string::npos);
  EXPECT_NE(text.find("psplab_history_polls_total 1\n"), std::string::npos);
  EXPECT_NE(text.find("psplab_history_missed_samples_total{session=\"main\"} 0\n"), std::string::npos);
}

}  // namespace
}  // namespace psplab::net
