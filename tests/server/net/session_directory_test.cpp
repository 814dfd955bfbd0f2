// The directory of the class's sessions without sockets: create (fork, scenario, class code),
// list, rights, one session's routes, lock, remove, the limit; the Site's routing to it.
#include "server/net/session_directory.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <optional>
#include <thread>

#include "tests/server/net/class_testing.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

class SessionDirectoryTest : public ::testing::Test {
 protected:

  HttpResponse call(const std::string& method, const std::string& target, const json& body = nullptr,
                    const std::string& token = "teacher-token") {
    return rig_.call(method, target, body, token);
  }
  static json body_of(const HttpResponse& r) { return json::parse(r.body); }
  json create(const json& body, const std::string& token = "teacher-token") {
    const HttpResponse r = call("POST", "/api/v1/sessions", body, token);
    EXPECT_EQ(r.status, 201) << r.body;
    return body_of(r);
  }

  ClassRig rig_{std::string("teacher-token"), 3};
  live::LiveSession& main_ = rig_.main;
  ApiRoutes& api_ = rig_.api;
  Site& site_ = rig_.site;
  StreamHub& hub_ = rig_.hub;
  SessionDirectory& directory_ = rig_.directory;
};

TEST_F(SessionDirectoryTest, AForkRunsOnFromTheMainSessionsStepWithItsGains) {
  ASSERT_EQ(call("PATCH", "/api/v1/controller", {{"params", {{"k1", 33}}}}).status, 200);
  std::this_thread::sleep_for(100ms);
  const std::int64_t step = main_.state().step;
  const json made = create({{"name", "Ada"}});
  EXPECT_EQ(made["name"], "Ada");
  const std::string id = made["id"];
  const json state = body_of(call("GET", "/api/v1/sessions/" + id + "/state"));
  EXPECT_GE(state["step"].get<std::int64_t>(), step);
  EXPECT_EQ(body_of(call("GET", "/api/v1/sessions/" + id + "/controller"))["params"][0]["k1"], 33);
  const json list = body_of(call("GET", "/api/v1/sessions"))["sessions"];
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["id"], "main");
  EXPECT_EQ(list[1]["name"], "Ada");
  EXPECT_EQ(directory_.size(), 1u);
}

TEST_F(SessionDirectoryTest, AStudentsTokenWritesItsOwnSessionOnly) {
  const json a = create({{"name", "Ada"}}), b = create({{"name", "Bob"}});
  const std::string at = a["token"], bt = b["token"];
  const std::string a_pause = "/api/v1/sessions/" + a["id"].get<std::string>() + "/sim/pause";
  EXPECT_EQ(call("POST", a_pause, nullptr, at).status, 200);
  const HttpResponse other = call("POST", a_pause, nullptr, bt);
  EXPECT_EQ(other.status, 403);
  EXPECT_NE(other.body.find(b["id"].get<std::string>()), std::string::npos) << "names whose token it is";
  EXPECT_EQ(call("POST", "/api/v1/sim/pause", nullptr, bt).status, 403) << "nor the main session";
  EXPECT_EQ(call("POST", "/api/v1/sessions", {{"name", "x"}}, bt).status, 403) << "nor create";
  EXPECT_EQ(call("DELETE", "/api/v1/sessions/" + a["id"].get<std::string>(), nullptr, bt).status, 403);
  EXPECT_EQ(call("POST", a_pause, nullptr, "").status, 401);
  EXPECT_EQ(call("POST", a_pause, nullptr, "teacher-token").status, 200) << "the teacher writes every session";
}

TEST_F(SessionDirectoryTest, LockedGainsRefuseTheStudentsControllerWritesOnly) {
  const json a = create({{"name", "Ada"}});
  const std::string prefix = "/api/v1/sessions/" + a["id"].get<std::string>();
  ASSERT_EQ(call("PATCH", "/api/v1/sessions", {{"gains_locked", true}}).status, 200);
  EXPECT_TRUE(directory_.locked());
  EXPECT_EQ(call("PATCH", prefix + "/controller", {{"params", {{"k1", 30}}}}, a["token"]).status, 403);
  EXPECT_EQ(call("POST", prefix + "/sim/pause", nullptr, a["token"]).status, 200) << "the rest stays open";
  EXPECT_EQ(call("PATCH", prefix + "/controller", {{"params", {{"k1", 30}}}}).status, 200) << "the teacher's too";
  EXPECT_EQ(call("PATCH", "/api/v1/sessions", {{"gains_locked", "yes"}}).status, 400);
  EXPECT_EQ(call("PATCH", "/api/v1/sessions", {{"gains_locked", false}}, a["token"]).status, 403);
}

TEST_F(SessionDirectoryTest, TheClassCodeLetsAStudentJoinWithoutTheTeachersToken) {
  EXPECT_EQ(create({{"name", "Ada"}, {"class", "c0de42"}}, "")["name"], "Ada");
  EXPECT_EQ(call("POST", "/api/v1/sessions", {{"name", "Eve"}, {"class", "000000"}}, "").status, 403);
  EXPECT_EQ(call("POST", "/api/v1/sessions", {{"name", "Eve"}}, "").status, 401);
  EXPECT_EQ(call("POST", "/api/v1/sessions", {{"name", "Eve"}, {"class", "c0de42"}, {"from", {{"session", "main"}}}},
                 "").status, 400);
}

TEST_F(SessionDirectoryTest, EachStudentSessionHasAHistoryOfItsOwnUntilItIsRemoved) {
  rig_.recorder.start();
  const std::string id = create({{"name", "Ada"}})["id"];
  const std::string history = "/api/v1/sessions/" + id + "/history?window=2&decimation=10";
  json parts;
  for (int k = 0; k < 200 && (parts.empty() || parts[0]["to_step"].get<std::int64_t>() -
                                                   parts[0]["from_step"].get<std::int64_t>() < 500); ++k) {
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
  call("GET", "/api/v1/sessions");  // frees the removed session, ending its registration first
  ASSERT_EQ(rig_.recorder.figures().size(), 1u);
  EXPECT_EQ(rig_.recorder.figures()[0].name, "main");
}

TEST_F(SessionDirectoryTest, RemovesStopsAndHoldsTheLimit) {
  std::vector<std::string> ids;
  for (const char* name : {"a", "b", "c"}) ids.push_back(create({{"name", name}})["id"]);
  const json listed = body_of(call("GET", "/api/v1/sessions"))["sessions"];
  ASSERT_EQ(listed.size(), 4u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(listed[k + 1]["id"], ids[k]) << "in the order of creation";
  const HttpResponse over = call("POST", "/api/v1/sessions", {{"name", "d"}});
  EXPECT_EQ(over.status, 409);
  EXPECT_EQ(body_of(over)["error"]["field"], "sessions");
  EXPECT_EQ(call("DELETE", "/api/v1/sessions/" + ids[0]).status, 200);
  EXPECT_EQ(call("GET", "/api/v1/sessions/" + ids[0] + "/state").status, 404);
  EXPECT_EQ(call("DELETE", "/api/v1/sessions/main").status, 409);
  EXPECT_EQ(directory_.size(), 2u);
  EXPECT_EQ(create({{"name", "d"}})["name"], "d") << "room again";
  EXPECT_EQ(directory_.stream("feedbeef").hub, nullptr);
  EXPECT_EQ(directory_.stream("main").hub, &hub_);
  EXPECT_EQ(directory_.hubs().size(), 4u);
}

TEST_F(SessionDirectoryTest, BadBodiesNameTheirField) {
  const auto field = [&](const json& body) {
    return body_of(call("POST", "/api/v1/sessions", body))["error"]["field"];
  };
  EXPECT_EQ(field(json::object()), "name");
  EXPECT_EQ(field({{"name", std::string(61, 'x')}}), "name");
  std::string accents;
  for (int k = 0; k < 60; ++k) accents += "\u00e9";  // 60 characters, 120 bytes
  EXPECT_EQ(call("POST", "/api/v1/sessions", {{"name", accents}}).status, 201);
  EXPECT_EQ(field({{"name", "Ada\n12:00 psplab serve: forged"}}), "name") << "no line breaks into the log";
  EXPECT_EQ(field({{"name", "x"}, {"from", 3}}), "from");
  EXPECT_EQ(field({{"name", "x"}, {"from", {{"session", 3}}}}), "from.session");
  EXPECT_EQ(field({{"name", "x"}, {"from", {{"scenario", {{"trajectory", {{"kind", "spiral"}}}}}}}}),
            "from.scenario.trajectory.kind");
  EXPECT_EQ(call("PUT", "/api/v1/sessions", json::object()).status, 405);
  EXPECT_EQ(SessionDirectory::allowed_methods("/api/v1/sessions/ab12cd34", api_), "GET, HEAD, DELETE");
  EXPECT_EQ(SessionDirectory::allowed_methods("/api/v1/sessions/ab12cd34/sim/pause", api_),
            api_.allowed_methods("/sim/pause"));
}

}  // namespace
}  // namespace psplab::net
