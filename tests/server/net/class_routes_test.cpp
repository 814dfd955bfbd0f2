// The class's routes through the site, without sockets: the HTTP translation of the classroom's
// calls — POST /sessions (its body: a name, the from variants, the class code), the list and one
// session, PATCH the lock, DELETE, the limit, and GET/POST /challenge (JSON and CSV).
#include "server/net/class_routes.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "tests/server/net/class_testing.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

class ClassRoutesTest : public ::testing::Test {
 protected:
  HttpResponse call(const std::string& method, const std::string& target, const json& body = nullptr,
                    const std::string& token = kTeacherToken) {
    return rig_.call(method, target, body, token);
  }
  static json body_of(const HttpResponse& r) { return json::parse(r.body); }
  json create(const json& body, const std::string& token = kTeacherToken) {
    const HttpResponse r = call("POST", "/api/v1/sessions", body, token);
    EXPECT_EQ(r.status, 201) << r.body;
    return body_of(r);
  }
  /// The field a refused POST /sessions names.
  json field(const json& body) { return error_of(call("POST", "/api/v1/sessions", body))["field"]; }

  ClassRig rig_{std::string(kTeacherToken), 3};
};

TEST_F(ClassRoutesTest, AForkRunsOnFromTheMainSessionsStepWithItsGains) {
  ASSERT_EQ(call("PATCH", "/api/v1/controller", {{"params", {{"k1", 33}}}}).status, 200);
  std::this_thread::sleep_for(100ms);
  const std::int64_t step = rig_.main.state().step;
  const json made = create({{"name", "Ada"}});
  EXPECT_EQ(made["name"], "Ada");
  const std::string id = made["id"], token = made["token"];
  EXPECT_EQ(made["url"], "/?session=" + id + "&token=" + token);
  EXPECT_EQ(rig_.room.identify(token).session, id);
  const json state = body_of(call("GET", "/api/v1/sessions/" + id + "/state"));
  EXPECT_GE(state["step"].get<std::int64_t>(), step);
  EXPECT_EQ(body_of(call("GET", "/api/v1/sessions/" + id + "/controller"))["params"][0]["k1"], 33);
  const json list = body_of(call("GET", "/api/v1/sessions"));
  EXPECT_EQ(list["gains_locked"], false);
  ASSERT_EQ(list["sessions"].size(), 2u);
  EXPECT_EQ(list["sessions"][0]["id"], "main");
  EXPECT_EQ(list["sessions"][1]["name"], "Ada");
  EXPECT_EQ(body_of(call("GET", "/api/v1/sessions/" + id, nullptr, ""))["name"], "Ada") << "open to everyone";
  EXPECT_EQ(call("GET", "/api/v1/sessions/feedbeef").status, 404);
  EXPECT_EQ(rig_.room.size(), 1u);
}

TEST_F(ClassRoutesTest, TheClassCodeLetsAStudentJoinWithoutTheTeachersToken) {
  const json ada = create({{"name", "Ada"}, {"class", "c0de42"}}, "");
  EXPECT_EQ(ada["name"], "Ada");
  EXPECT_EQ(rig_.room.identify(ada["token"].get<std::string>()).session, ada["id"]);
  const HttpResponse wrong = call("POST", "/api/v1/sessions", {{"name", "Eve"}, {"class", "000000"}}, "");
  EXPECT_EQ(wrong.status, 403);
  EXPECT_EQ(error_of(wrong)["field"], "class");
  EXPECT_EQ(error_of(call("POST", "/api/v1/sessions", {{"name", "Eve"}, {"class", 42}}, ""))["field"], "class");
  const HttpResponse none = call("POST", "/api/v1/sessions", {{"name", "Eve"}}, "");
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(header_of(none, "WWW-Authenticate"), "Bearer");
  const HttpResponse from =
      call("POST", "/api/v1/sessions", {{"name", "Eve"}, {"class", "c0de42"}, {"from", {{"session", "main"}}}}, "");
  EXPECT_EQ(from.status, 400);
  EXPECT_EQ(error_of(from)["field"], "from");
  EXPECT_EQ(call("POST", "/api/v1/sessions", {{"name", "Eve"}}, ada["token"]).status, 403) << "nor a student";
}

TEST_F(ClassRoutesTest, BadBodiesNameTheirField) {
  EXPECT_EQ(field(json::object()), "name");
  EXPECT_EQ(field({{"name", std::string(61, 'x')}}), "name");
  std::string accents;
  for (int k = 0; k < 60; ++k) accents += "\u00e9";  // 60 characters, 120 bytes
  EXPECT_EQ(call("POST", "/api/v1/sessions", {{"name", accents}}).status, 201);
  EXPECT_EQ(field({{"name", "Ada\n12:00 psplab serve: forged"}}), "name") << "no line breaks into the log";
  EXPECT_EQ(field({{"name", "x"}, {"colour", "red"}}), "colour");
  EXPECT_EQ(field({{"name", "x"}, {"from", 3}}), "from");
  EXPECT_EQ(field({{"name", "x"}, {"from", json::object()}}), "from");
  EXPECT_EQ(field({{"name", "x"}, {"from", {{"session", "main"}, {"scenario", json::object()}}}}), "from");
  EXPECT_EQ(field({{"name", "x"}, {"from", {{"session", 3}}}}), "from.session");
  EXPECT_EQ(field({{"name", "x"}, {"from", {{"session", "feedbeef"}}}}), "from.session");
  EXPECT_EQ(field({{"name", "x"}, {"from", {{"scenario", {{"trajectory", {{"kind", "spiral"}}}}}}}}),
            "from.scenario.trajectory.kind");
  for (const json& at : {json(-1), json(1.5), json("100"), json(nullptr)})
    EXPECT_EQ(field({{"name", "x"}, {"from", {{"session", "main"}, {"at_step", at}}}}), "from.at_step") << at;
  EXPECT_EQ(field({{"name", "x"}, {"from", {{"session", "main"}, {"at_step", 5}, {"x", 1}}}}), "from");
  for (const json& saved : {json(0), json("3"), json(1.5)})
    EXPECT_EQ(field({{"name", "x"}, {"from", {{"saved", saved}}}}), "from.saved") << saved;
  const HttpResponse no_library = call("POST", "/api/v1/sessions", {{"name", "x"}, {"from", {{"saved", 3}}}});
  EXPECT_EQ(no_library.status, 404);
  EXPECT_EQ(error_of(no_library)["field"], "from.saved");
  EXPECT_EQ(call("POST", "/api/v1/sessions", "[1]").status, 400) << "an object";
  EXPECT_EQ(call("PUT", "/api/v1/sessions", json::object()).status, 405);
  EXPECT_EQ(rig_.router.allowed("/api/v1/sessions"), "GET, HEAD, POST, PATCH");
  EXPECT_EQ(rig_.router.allowed("/api/v1/sessions/ab12cd34"), "GET, HEAD, DELETE");
  EXPECT_EQ(rig_.router.allowed("/api/v1/challenge"), "GET, HEAD, POST");
}

TEST_F(ClassRoutesTest, ScenarioAndBranchBodiesMakeTheirSessions) {
  const json pid =
      create({{"name", "pid"},
              {"from", {{"scenario", {{"trajectory", {{"kind", "circle"}}}, {"controller", {{"kind", "pid"}}}}}}}});
  EXPECT_EQ(body_of(call("GET", "/api/v1/sessions/" + pid["id"].get<std::string>() + "/controller"))["kind"], "pid");
  const json fork = create({{"name", "fork"}, {"from", {{"session", pid["id"]}}}});
  EXPECT_EQ(body_of(call("GET", "/api/v1/sessions/" + fork["id"].get<std::string>() + "/controller"))["kind"], "pid");
  const HttpResponse late =
      call("POST", "/api/v1/sessions", {{"name", "b"}, {"from", {{"session", "main"}, {"at_step", 100000000}}}});
  EXPECT_EQ(late.status, 404);
  EXPECT_EQ(error_of(late)["field"], "from.at_step");
}

TEST_F(ClassRoutesTest, PatchLocksTheGainsForTheTeacherOnly) {
  const json a = create({{"name", "Ada"}});
  const HttpResponse locked = call("PATCH", "/api/v1/sessions", {{"gains_locked", true}});
  ASSERT_EQ(locked.status, 200);
  EXPECT_EQ(body_of(locked), (json{{"gains_locked", true}}));
  EXPECT_TRUE(rig_.room.locked());
  EXPECT_EQ(body_of(call("GET", "/api/v1/sessions"))["gains_locked"], true);
  const std::string prefix = "/api/v1/sessions/" + a["id"].get<std::string>();
  const HttpResponse refused = call("PATCH", prefix + "/controller", {{"params", {{"k1", 30}}}}, a["token"]);
  EXPECT_EQ(refused.status, 403);
  EXPECT_EQ(error_of(refused)["code"], "gains_locked");
  EXPECT_EQ(call("POST", prefix + "/sim/pause", nullptr, a["token"]).status, 200) << "the rest stays open";
  EXPECT_EQ(call("PATCH", prefix + "/controller", {{"params", {{"k1", 30}}}}).status, 200) << "the teacher's too";
  EXPECT_EQ(error_of(call("PATCH", "/api/v1/sessions", {{"gains_locked", "yes"}}))["field"], "gains_locked");
  EXPECT_EQ(error_of(call("PATCH", "/api/v1/sessions", json::object()))["field"], "gains_locked");
  EXPECT_EQ(error_of(call("PATCH", "/api/v1/sessions", {{"gains_locked", true}, {"x", 1}}))["field"], "x");
  const HttpResponse student = call("PATCH", "/api/v1/sessions", {{"gains_locked", false}}, a["token"]);
  EXPECT_EQ(student.status, 403);
  EXPECT_NE(error_of(student)["message"].get<std::string>().find("locking the students' gains"), std::string::npos);
  EXPECT_EQ(call("PATCH", "/api/v1/sessions", {{"gains_locked", false}}, "").status, 401);
  EXPECT_TRUE(rig_.room.locked()) << "still";
  EXPECT_EQ(body_of(call("PATCH", "/api/v1/sessions", {{"gains_locked", false}}))["gains_locked"], false);
}

TEST_F(ClassRoutesTest, EachStudentSessionHasAHistoryOfItsOwnUntilItIsRemoved) {
  rig_.recorder.start();
  const std::string id = create({{"name", "Ada"}})["id"];
  const std::string history = "/api/v1/sessions/" + id + "/history?window=2&decimation=10";
  json parts;
  for (int k = 0;
       k < 200 &&
       (parts.empty() || parts[0]["to_step"].get<std::int64_t>() - parts[0]["from_step"].get<std::int64_t>() < 500);
       ++k) {
    std::this_thread::sleep_for(20ms);
    const HttpResponse r = call("GET", history);
    ASSERT_EQ(r.status, 200) << r.body;
    parts = body_of(r)["parts"];
  }
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0]["decimation"], 10);
  std::vector<std::string> names;
  for (const live::HistoryFigures& f : rig_.recorder.figures()) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"main", id}));
  EXPECT_EQ(call("DELETE", "/api/v1/sessions/" + id).status, 200);  // while the recorder polls
  // the next creation frees the removed session, ending its registration first (this one refused)
  EXPECT_EQ(call("POST", "/api/v1/sessions", {{"name", "x"}}, "").status, 401);
  ASSERT_EQ(rig_.recorder.figures().size(), 1u);
  EXPECT_EQ(rig_.recorder.figures()[0].name, "main");
}

TEST_F(ClassRoutesTest, RemovesStopsAndHoldsTheLimit) {
  std::vector<std::string> ids;
  for (const char* name : {"a", "b", "c"}) ids.push_back(create({{"name", name}})["id"]);
  const json listed = body_of(call("GET", "/api/v1/sessions"))["sessions"];
  ASSERT_EQ(listed.size(), 4u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(listed[k + 1]["id"], ids[k]) << "in the order of creation";
  const HttpResponse over = call("POST", "/api/v1/sessions", {{"name", "d"}});
  EXPECT_EQ(over.status, 409);
  EXPECT_EQ(error_of(over)["field"], "sessions");
  EXPECT_EQ(call("DELETE", "/api/v1/sessions/" + ids[1], nullptr, "").status, 401);
  const HttpResponse removed = call("DELETE", "/api/v1/sessions/" + ids[0]);
  EXPECT_EQ(removed.status, 200);
  EXPECT_EQ(body_of(removed), (json{{"id", ids[0]}, {"removed", true}}));
  EXPECT_EQ(call("GET", "/api/v1/sessions/" + ids[0] + "/state").status, 404);
  EXPECT_EQ(call("DELETE", "/api/v1/sessions/" + ids[0]).status, 404);
  EXPECT_EQ(call("DELETE", "/api/v1/sessions/main").status, 409);
  EXPECT_EQ(rig_.room.size(), 2u);
  EXPECT_EQ(create({{"name", "d"}})["name"], "d") << "room again";
}

TEST_F(ClassRoutesTest, TheChallengeIsReadAsJsonOrCsvAndStartedByTheTeacher) {
  EXPECT_EQ(body_of(call("GET", "/api/v1/challenge", nullptr, ""))["state"], "none");
  EXPECT_EQ(body_of(call("GET", "/api/v1/challenge?format=json"))["state"], "none");
  const HttpResponse csv = call("GET", "/api/v1/challenge?format=csv");
  EXPECT_EQ(csv.status, 200);
  EXPECT_EQ(csv.content_type, "text/csv; charset=utf-8");
  EXPECT_EQ(header_of(csv, "Content-Disposition"), "attachment; filename=\"challenge.csv\"");
  EXPECT_EQ(csv.body.rfind("rank,session,name,tool_error_rms_mm", 0), 0u) << csv.body;
  EXPECT_EQ(error_of(call("GET", "/api/v1/challenge?format=xml"))["field"], "query.format");

  const json a = create({{"name", "Ada"}});
  const json scenario = {{"name", "tiny"}, {"duration", 0.3}, {"trajectory", {{"kind", "circle"}}}};
  EXPECT_EQ(call("POST", "/api/v1/challenge", {{"scenario", scenario}}, a["token"]).status, 403);
  EXPECT_EQ(call("POST", "/api/v1/challenge", {{"scenario", scenario}}, "").status, 401);
  EXPECT_EQ(error_of(call("POST", "/api/v1/challenge", {{"scenario", 3}}))["field"], "scenario");
  EXPECT_EQ(error_of(call("POST", "/api/v1/challenge", json::object()))["field"], "scenario");
  EXPECT_EQ(error_of(call("POST", "/api/v1/challenge", {{"scenario", scenario}, {"x", 1}}))["field"], "x");
  json endless = scenario;
  endless.erase("duration");
  EXPECT_EQ(error_of(call("POST", "/api/v1/challenge", {{"scenario", endless}}))["field"], "scenario.duration");
  const HttpResponse started = call("POST", "/api/v1/challenge", {{"scenario", scenario}});
  ASSERT_EQ(started.status, 202) << started.body;
  EXPECT_EQ(body_of(started)["contestants"], 2);
  json results = json::object();
  for (int k = 0; k < 500 && results.value("state", "") != "done"; ++k) {
    std::this_thread::sleep_for(10ms);
    results = body_of(call("GET", "/api/v1/challenge"));
  }
  ASSERT_EQ(results["state"], "done");
  EXPECT_EQ(results["results"].size(), 2u);
  const std::string scored = call("GET", "/api/v1/challenge?format=csv").body;
  EXPECT_NE(scored.find(",\"Ada\","), std::string::npos) << scored;
}

}  // namespace
}  // namespace psplab::net
