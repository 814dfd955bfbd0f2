// The routes of one session on the router, without sockets: reads, the REST bodies parsed into typed
// commands and handed to the classroom (the rights and the gains lock on the command's type), query
// and path parameters, the history, the metrics; each route under /api/v1/… for the main session
// and under /api/v1/sessions/{session}/… for any session of the class.
#include "server/net/session_routes.hpp"

#include <gtest/gtest.h>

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

using classroom::testing::ClassBench;
using nlohmann::json;

/// The routes over a class whose main session runs (or, with `start_paused`, waits to be stepped by
/// hand), `rate` commands a second allowed (0: any number).
class SessionRoutesTest : public ::testing::Test {
 protected:
  explicit SessionRoutesTest(bool start_paused = false, double rate = 0)
      : bench_(kTeacherToken, 3, {}, test_session_config(start_paused)), limiter_(rate, 3) {
    add_session_routes(router_, context_);
  }

  HttpResponse call(const std::string& method, const std::string& target, const std::string& body = {},
                    const std::string& token = kTeacherToken) {
    return answer(router_, request(method, target, body, token));
  }
  static json body_of(const HttpResponse& r) { return json::parse(r.body); }

  ClassBench bench_;
  RateLimiter limiter_;
  NetMetrics metrics_;
  SessionRoutesContext context_{bench_.room, bench_.recorder, metrics_, std::chrono::steady_clock::now()};
  Router router_{bench_.room, limiter_};
};

TEST_F(SessionRoutesTest, ReadsAnswer) {
  const HttpResponse state = call("GET", "/api/v1/state");
  EXPECT_EQ(state.status, 200);
  EXPECT_TRUE(body_of(state).contains("step"));
  EXPECT_EQ(call("GET", "/api/v1/schema").status, 200);
  EXPECT_EQ(body_of(call("GET", "/api/v1/openapi.json"))["openapi"], "3.1.0");
  const HttpResponse metrics = call("GET", "/api/v1/metrics");
  EXPECT_EQ(metrics.content_type, "text/plain; version=0.0.4; charset=utf-8");
  EXPECT_NE(metrics.body.find("psplab_loop_overruns_total "), std::string::npos);
  EXPECT_TRUE(call("HEAD", "/api/v1/healthz").head_only);
  EXPECT_EQ(body_of(call("GET", "/api/v1/healthz"))["session"], bench_.main.id());
  EXPECT_EQ(body_of(call("GET", "/api/v1/sim"))["paused"], false);
  EXPECT_EQ(body_of(call("GET", "/api/v1/ghosts")), json::parse(R"({"ghosts": [], "max": 3})"));
  EXPECT_EQ(body_of(call("GET", "/api/v1/controller"))["kind"], "dgfnc");
  EXPECT_EQ(call("GET", "/api/v1/controller/rules", "", "").status, 200) << "open, through the queue";
}

TEST_F(SessionRoutesTest, UnknownPathsAndMethods) {
  const HttpResponse missing = call("GET", "/api/v1/nope");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(error_of(missing)["field"], "path");
  const HttpResponse wrong = call("POST", "/api/v1/controller", "{}");
  EXPECT_EQ(wrong.status, 405);
  EXPECT_EQ(header_of(wrong, "Allow"), "GET, HEAD, PATCH");
  EXPECT_EQ(call("GET", "/api/v1/disturbances/3").status, 405);
}

TEST_F(SessionRoutesTest, EveryRouteOfTheMainSessionIsEveryRouteOfASession) {
  for (const char* path : {"/state",
                           "/history",
                           "/config",
                           "/trajectory",
                           "/controller",
                           "/controller/rules",
                           "/controller/snapshot",
                           "/disturbances",
                           "/disturbances/4",
                           "/actions",
                           "/sim",
                           "/sim/pause",
                           "/sim/resume",
                           "/sim/reset",
                           "/sim/step",
                           "/ghosts",
                           "/ghosts/2",
                           "/session/scenario",
                           "/demos",
                           "/demos/push",
                           "/events",
                           "/recording.mcap",
                           "/schema",
                           "/openapi.json",
                           "/healthz",
                           "/metrics"}) {
    const std::string allowed = router_.allowed(std::string("/api/v1") + path);
    EXPECT_NE(allowed, "") << path;
    EXPECT_EQ(router_.allowed(std::string("/api/v1/sessions/ab12cd34") + path), allowed) << path;
  }
  const HttpResponse missing = call("GET", "/api/v1/sessions/feedbeef/state");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(error_of(missing)["field"], "session");
  EXPECT_EQ(body_of(call("GET", "/api/v1/sessions/main/healthz"))["session"], bench_.main.id());
}

TEST_F(SessionRoutesTest, WritesNeedTheToken) {
  const HttpResponse none = call("POST", "/api/v1/sim/pause", "", "");
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(header_of(none, "WWW-Authenticate"), "Bearer");
  EXPECT_EQ(call("POST", "/api/v1/sim/pause", "", "nope").status, 403);
  EXPECT_EQ(call("GET", "/api/v1/state", "", "").status, 200);
  EXPECT_EQ(call("POST", "/api/v1/sim/pause").status, 200);
  EXPECT_TRUE(bench_.main.state().paused);
}

TEST_F(SessionRoutesTest, BodiesAreParsedIntoCommandsNamingTheirField) {
  EXPECT_EQ(error_of(call("PATCH", "/api/v1/sim", "{\"speed\":")).at("code"), "invalid_json");
  const HttpResponse range = call("PATCH", "/api/v1/sim", "{\"speed\": 100}");
  EXPECT_EQ(range.status, 400);
  EXPECT_EQ(error_of(range)["field"], "speed");
  EXPECT_EQ(error_of(call("POST", "/api/v1/actions", "{}"))["code"], "invalid_field");
  EXPECT_EQ(error_of(call("PATCH", "/api/v1/controller", R"({"params": {"nope": 1}})"))["field"], "params.nope");
  const HttpResponse step = call("POST", "/api/v1/sim/step", R"({"steps": 2})");
  EXPECT_EQ(step.status, 409) << "only while paused: the session's own refusal";
  EXPECT_EQ(error_of(step)["code"], "conflict");
}

TEST_F(SessionRoutesTest, AChangeAnswersItsStepTimeAndEvent) {
  const HttpResponse changed = call("PATCH", "/api/v1/controller", R"({"params": {"k1": 33}})");
  ASSERT_EQ(changed.status, 200) << changed.body;
  const json body = body_of(changed);
  EXPECT_GT(body["event_seq"].get<std::uint64_t>(), 0u);
  EXPECT_TRUE(body.contains("step"));
  EXPECT_TRUE(body.contains("time"));
  EXPECT_EQ(body_of(call("GET", "/api/v1/controller"))["params"][0]["k1"], 33);
  const HttpResponse pushed =
      call("POST", "/api/v1/disturbances", R"({"channel": "tool_force", "profile": "step", "force": [1, 2, 3]})");
  ASSERT_EQ(pushed.status, 200) << pushed.body;
  EXPECT_EQ(body_of(pushed)["id"], 1) << "the disturbance's id";
  EXPECT_EQ(body_of(call("GET", "/api/v1/disturbances"))["disturbances"].size(), 1u);
  const HttpResponse ghost = call("POST", "/api/v1/ghosts", R"({"controller": {"kind": "pid"}})");
  ASSERT_EQ(ghost.status, 200) << ghost.body;
  EXPECT_EQ(body_of(ghost)["robot"], 1);
  EXPECT_EQ(call("DELETE", "/api/v1/ghosts/1").status, 200);
}

TEST_F(SessionRoutesTest, ACommandToAStoppedSessionIsRefused) {
  bench_.main.stop();
  const HttpResponse r = call("POST", "/api/v1/sim/pause");
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(error_of(r)["code"], "stopped");
}

/// One command a second, three at once.
class SessionRoutesLimitTest : public SessionRoutesTest {
 protected:
  SessionRoutesLimitTest() : SessionRoutesTest(false, 1) {}
};

TEST_F(SessionRoutesLimitTest, CommandsAreRateLimitedReadsAreNot) {
  for (int i = 0; i < 3; ++i) EXPECT_NE(call("POST", "/api/v1/sim/pause").status, 429);
  const HttpResponse limited = call("POST", "/api/v1/sim/pause");
  EXPECT_EQ(limited.status, 429);
  EXPECT_EQ(header_of(limited, "Retry-After"), "1");
  EXPECT_EQ(call("GET", "/api/v1/controller/snapshot").status, 429);  // runs through the command queue
  for (int i = 0; i < 10; ++i) EXPECT_EQ(call("GET", "/api/v1/state").status, 200);
}

TEST_F(SessionRoutesTest, QueryAndPathParameters) {
  EXPECT_EQ(error_of(call("GET", "/api/v1/history?robot=5")).at("field"), "query.robot");
  EXPECT_EQ(error_of(call("GET", "/api/v1/history?limit=0")).at("field"), "query.limit");
  EXPECT_EQ(error_of(call("GET", "/api/v1/history?format=csv&fields=time")).at("field"), "query.fields");
  EXPECT_EQ(error_of(call("DELETE", "/api/v1/ghosts/zero")).at("field"), "path.id");
  EXPECT_EQ(error_of(call("DELETE", "/api/v1/disturbances/0")).at("field"), "path.id");
  EXPECT_EQ(call("GET", "/api/v1/controller?robot=2").status, 404);
  EXPECT_EQ(error_of(call("GET", "/api/v1/controller/rules?robot=x")).at("field"), "query.robot");
  EXPECT_EQ(error_of(call("GET", "/api/v1/events?limit=10001")).at("field"), "query.limit");
  EXPECT_TRUE(body_of(call("GET", "/api/v1/events?since=0&limit=5"))["events"].is_array());
}

TEST_F(SessionRoutesTest, APostedScenarioIsValidatedBeforeItIsSubmitted) {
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
  EXPECT_EQ(good.status, 200) << good.body;
  EXPECT_EQ(body_of(call("GET", "/api/v1/controller"))["kind"], "pid");
}

TEST_F(SessionRoutesTest, APostedScenarioNeedsABody) {
  EXPECT_EQ(error_of(call("POST", "/api/v1/session/scenario")).at("field"), "body");
}

TEST_F(SessionRoutesTest, WithoutADemosFolderThereAreNoDemos) {
  EXPECT_EQ(body_of(call("GET", "/api/v1/demos")), json::parse(R"({"demos": []})"));
  const HttpResponse missing = call("GET", "/api/v1/demos/push");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(error_of(missing)["field"], "path.name");
}

TEST_F(SessionRoutesTest, AStudentsTokenWritesItsOwnSessionOnly) {
  const classroom::Created ada = bench_.fork("Ada"), bob = bench_.fork("Bob");
  const std::string a_pause = "/api/v1/sessions/" + ada.id + "/sim/pause";
  EXPECT_EQ(call("POST", a_pause, "", ada.token).status, 200);
  const HttpResponse other = call("POST", a_pause, "", bob.token);
  EXPECT_EQ(other.status, 403);
  EXPECT_NE(other.body.find(bob.id), std::string::npos) << "names whose token it is";
  EXPECT_EQ(call("POST", "/api/v1/sim/pause", "", bob.token).status, 403) << "nor the main session";
  EXPECT_EQ(call("POST", "/api/v1/sessions/main/sim/pause", "", bob.token).status, 403) << "by any path";
  EXPECT_EQ(call("POST", a_pause, "", "").status, 401);
  EXPECT_EQ(call("POST", a_pause).status, 200) << "the teacher writes every session";
  EXPECT_EQ(call("GET", "/api/v1/sessions/" + ada.id + "/state", "", bob.token).status, 200) << "reads are open";
}

TEST_F(SessionRoutesTest, LockedGainsRefuseEveryControllerChangeOfAStudentAndNothingElse) {
  const classroom::Created ada = bench_.fork("Ada");
  const std::string prefix = "/api/v1/sessions/" + ada.id;
  bench_.room.lock_gains(classroom::Caller::teacher(), true);
  const std::string rules = R"([{"rules": []}, {"rules": []}, {"rules": []}])";
  for (const auto& [method, path, body] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"PATCH", "/controller", R"({"params": {"k1": 30}})"},
           {"PATCH", "/controller", R"({"kind": "pid"})"},
           {"PUT", "/controller/snapshot", rules},
           {"POST", "/actions", R"({"payload": 1, "controller_param": {"name": "k1", "value": 30}})"},
           {"POST", "/actions", R"({"rules": )" + rules + "}"},
           {"POST", "/session/scenario", R"({"trajectory": {"kind": "circle"}, "controller": {"kind": "pid"}})"},
       }) {
    const HttpResponse r = call(method, prefix + path, body, ada.token);
    EXPECT_EQ(r.status, 403) << method << " " << path << " " << body;
    EXPECT_EQ(error_of(r)["code"], "gains_locked") << method << " " << path;
  }
  for (const auto& [method, path, body] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"POST", "/sim/pause", ""},
           {"POST", "/actions", R"({"payload": 1})"},
           {"POST", "/disturbances", R"({"channel": "tool_force", "profile": "step", "force": [1, 0, 0]})"},
           {"POST", "/ghosts", R"({"controller": {"kind": "pid"}})"},
           {"DELETE", "/ghosts/1", ""},
       })
    EXPECT_EQ(call(method, prefix + path, body, ada.token).status, 200) << method << " " << path;
  EXPECT_EQ(call("PATCH", prefix + "/controller", R"({"params": {"k1": 30}})").status, 200) << "the teacher's";
  EXPECT_EQ(body_of(call("GET", prefix + "/controller"))["params"][0]["k1"], 30);
}

/// Routes over a started, paused session stepped by hand.
class SessionRoutesHistoryTest : public SessionRoutesTest {
 protected:
  SessionRoutesHistoryTest() : SessionRoutesTest(true) {}
};

TEST_F(SessionRoutesHistoryTest, JsonAndCsvHaveEveryFieldOfTheTableUnderItsName) {
  ASSERT_TRUE(bench_.main.call(live::StepN{5}).ok);
  const json samples = body_of(call("GET", "/api/v1/history?since=0")).at("samples");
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
  const json latest = body_of(call("GET", "/api/v1/state"))["robots"][0]["sample"];
  EXPECT_EQ(latest, samples.back()) << "GET /state's sample is the same object";
  EXPECT_EQ(body_of(call("GET", "/api/v1/sessions/main/history?since=0"))["samples"], samples) << "by either path";
}

TEST_F(SessionRoutesHistoryTest, AWindowIsReadFromTheHistoryInPartsThatNameTheirDecimation) {
  ASSERT_TRUE(bench_.main.call(live::StepN{800}).ok);
  bench_.recorder.poll_once();
  const HttpResponse r = call("GET", "/api/v1/history?window=0.5&decimation=10&fields=tool_error,theta_1");
  ASSERT_EQ(r.status, 200) << r.body;
  const json body = body_of(r);
  EXPECT_EQ(header_of(r, "X-Next-Step"), "800");
  ASSERT_EQ(body.at("parts").size(), 1u);
  EXPECT_EQ(body.at("parts")[0].at("decimation"), 10);
  EXPECT_EQ(body.at("parts")[0].at("from_step"), 300);
  EXPECT_EQ(body.at("fields"), json::parse(R"(["step", "tool_error", "theta_1", "robot"])"));
}

TEST_F(SessionRoutesHistoryTest, EveryWindowParameterIsCheckedNamingItsLimit) {
  ASSERT_TRUE(bench_.main.call(live::StepN{100}).ok);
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

TEST_F(SessionRoutesHistoryTest, MetricsNameTheBytesEverySessionsHistoryHolds) {
  ASSERT_TRUE(bench_.main.call(live::StepN{10}).ok);
  bench_.recorder.poll_once();
  const std::string text = call("GET", "/api/v1/metrics").body;
  const auto bytes = static_cast<double>(live::HistoryLayout::for_period(1e-3).robot_bytes());
  EXPECT_NE(text.find("psplab_history_bytes{session=\"main\"} " + prometheus_number(bytes) + "\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("psplab_history_budget_bytes " + prometheus_number(16e6) + "\n"), std::string::npos);
  EXPECT_NE(text.find("psplab_history_polls_total 1\n"), std::string::npos);
  EXPECT_NE(text.find("psplab_history_missed_samples_total{session=\"main\"} 0\n"), std::string::npos);
}

}  // namespace
}  // namespace psplab::net
