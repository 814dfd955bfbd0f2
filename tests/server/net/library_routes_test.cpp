// /api/v1/library/… on the router over the library service and a store in a temporary folder: each
// path's methods, the bodies of an upload, a save and a load translated into Library calls, the
// files' downloads, and the refusals as statuses.
#include "server/net/library_routes.hpp"

#include <gtest/gtest.h>

#include <string>

#include "server/live/scenario_start.hpp"
#include "tests/server/net/session_testing.hpp"
#include "tests/server/store/store_testing.hpp"

namespace psplab::net {
namespace {

using classroom::testing::ClassBench;
using nlohmann::json;

json scenario() { return {{"trajectory", {{"kind", "circle"}}}, {"controller", {{"kind", "pid"}}}}; }

class LibraryRoutesTest : public ::testing::Test {
 protected:
  LibraryRoutesTest() {
    add_library_routes(router_, library_);
    bench_.room.set_saved_sessions([this](std::int64_t id) { return library_.restore(id); });
  }

  HttpResponse call(const std::string& method, const std::string& target, const json& body = nullptr,
                    const std::string& token = kTeacherToken) {
    return answer(router_, request(method, target, body.is_null() ? "" : body.dump(), token));
  }
  static json body_of(const HttpResponse& r) { return json::parse(r.body); }
  /// The id of a run uploaded as `name`.
  std::int64_t upload(const std::string& name) {
    const HttpResponse r = call("POST", "/api/v1/library/runs", {{"name", name}, {"scenario", scenario()}});
    EXPECT_EQ(r.status, 201) << r.body;
    return body_of(r).value("id", std::int64_t{0});
  }
  static void quiet(const std::string&) {}

  store::testing::TempFolder folder_;
  store::Store store_{folder_.path()};
  store::StoreWriter writer_{store_, quiet};
  ClassBench bench_;
  classroom::Library library_{
      {writer_, bench_.room, live::parse_live_scenario(test_session_config().scenario, {}).robot, quiet}};
  RateLimiter limiter_{0, 1};
  Router router_{bench_.room, limiter_};
};

TEST_F(LibraryRoutesTest, EachPathAnswersItsMethods) {
  EXPECT_EQ(router_.allowed("/api/v1/library"), "GET, HEAD");
  for (const std::string kind : {"runs", "rules", "sessions"}) {
    const std::string base = "/api/v1/library/" + kind;
    EXPECT_EQ(router_.allowed(base), "GET, HEAD, POST");
    EXPECT_EQ(router_.allowed(base + "/7"), "GET, HEAD, PATCH, DELETE");
    EXPECT_EQ(router_.allowed(base + "/7/file"), "GET, HEAD");
    EXPECT_EQ(router_.allowed(base + "/7/load"), "POST");
    EXPECT_EQ(router_.allowed(base + "/7/other"), "");
    EXPECT_EQ(router_.allowed(base + "/7/file/more"), "");
  }
  EXPECT_EQ(router_.allowed("/api/v1/library/challenges"), "");
  EXPECT_FALSE(router_.owns("/api/v1/libraryx"));
}

TEST_F(LibraryRoutesTest, AnUploadIsListedReadDownloadedRenamedAndDeleted) {
  const std::int64_t id = upload("lesson 1");
  const json overview = body_of(call("GET", "/api/v1/library", nullptr, ""));
  ASSERT_EQ(overview["runs"].size(), 1u);
  EXPECT_EQ(overview["runs"][0]["name"], "lesson 1");
  EXPECT_EQ(overview["limits"]["entries"], classroom::kMaxLibraryEntries);
  const std::string item = "/api/v1/library/runs/" + std::to_string(id);
  EXPECT_EQ(body_of(call("GET", item, nullptr, ""))["scenario"], scenario());
  const HttpResponse file = call("GET", item + "/file", nullptr, "");
  EXPECT_EQ(body_of(file), scenario());
  EXPECT_EQ(header_of(file, "Content-Disposition"), "attachment; filename=\"lesson-1.scenario.json\"");
  EXPECT_EQ(body_of(call("PATCH", item, {{"name", "lesson 2"}}))["name"], "lesson 2");
  EXPECT_EQ(body_of(call("GET", "/api/v1/library/runs"))["entries"][0]["name"], "lesson 2");
  EXPECT_EQ(body_of(call("DELETE", item)), (json{{"kind", "runs"}, {"id", id}, {"removed", true}}));
  const HttpResponse gone = call("GET", item);
  EXPECT_EQ(gone.status, 404);
  EXPECT_EQ(error_of(gone)["field"], "path.id");
  EXPECT_EQ(error_of(call("GET", "/api/v1/library/runs/x"))["field"], "path.id");
  EXPECT_EQ(error_of(call("GET", "/api/v1/library/runs/0"))["field"], "path.id");
}

TEST_F(LibraryRoutesTest, BodiesNameTheirField) {
  const auto field = [&](const std::string& method, const std::string& path, const json& body) {
    const HttpResponse r = call(method, path, body);
    EXPECT_EQ(r.status, 400) << path << " " << body << ": " << r.body;
    return error_of(r)["field"];
  };
  EXPECT_EQ(field("POST", "/api/v1/library/runs", {{"scenario", scenario()}}), "name");
  EXPECT_EQ(field("POST", "/api/v1/library/runs", {{"name", "x"}, {"robot", 1}}), "robot");
  EXPECT_EQ(field("POST", "/api/v1/library/sessions", {{"name", "x"}, {"scenario", scenario()}}), "scenario");
  EXPECT_EQ(field("POST", "/api/v1/library/runs", {{"name", "x"}, {"scenario", scenario()}, {"session", "main"}}),
            "session");
  EXPECT_EQ(field("POST", "/api/v1/library/rules", {{"name", "x"}, {"robot", -1}}), "robot");
  EXPECT_EQ(field("POST", "/api/v1/library/rules", {{"name", "x"}, {"robot", "main"}}), "robot");
  EXPECT_EQ(field("POST", "/api/v1/library/runs", {{"name", "x"}, {"session", 3}}), "session");
  EXPECT_EQ(field("POST", "/api/v1/library/runs", {{"name", "x"}, {"scenario", {{"trajectory", {{"kind", "no"}}}}}}),
            "scenario.trajectory.kind");
  const std::int64_t id = upload("a");
  EXPECT_EQ(field("PATCH", "/api/v1/library/runs/" + std::to_string(id), {{"name", "b"}, {"x", 1}}), "x");
  EXPECT_EQ(field("POST", "/api/v1/library/runs/" + std::to_string(id) + "/load", {{"robot", 1}}), "robot");
  EXPECT_EQ(field("POST", "/api/v1/library/sessions/1/load", {{"session", "main"}}), "session");
  EXPECT_EQ(call("POST", "/api/v1/library/runs", "[1]").status, 400) << "an object";
}

TEST_F(LibraryRoutesTest, ChangingTheLibraryIsTheTeachersLoadingIsTheSessionsWriter) {
  const classroom::Created ada = bench_.fork("Ada");
  const HttpResponse student =
      call("POST", "/api/v1/library/runs", {{"name", "x"}, {"scenario", scenario()}}, ada.token);
  EXPECT_EQ(student.status, 403);
  EXPECT_NE(error_of(student)["message"].get<std::string>().find("changing the library"), std::string::npos);
  const HttpResponse none = call("POST", "/api/v1/library/runs", {{"name", "x"}, {"scenario", scenario()}}, "");
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(header_of(none, "WWW-Authenticate"), "Bearer");
  const std::int64_t id = upload("pid");
  const std::string load = "/api/v1/library/runs/" + std::to_string(id) + "/load";
  EXPECT_EQ(call("DELETE", "/api/v1/library/runs/" + std::to_string(id), nullptr, ada.token).status, 403);
  EXPECT_EQ(call("POST", load, {{"session", ada.id}}, "").status, 401) << "a write";

  bench_.room.lock_gains(classroom::Caller::teacher(), true);
  const HttpResponse locked = call("POST", load, {{"session", ada.id}}, ada.token);
  EXPECT_EQ(locked.status, 403);
  EXPECT_EQ(error_of(locked)["code"], "gains_locked");
  EXPECT_EQ(call("POST", load, json::object(), ada.token).status, 403) << "the main session is not its own";
  bench_.room.lock_gains(classroom::Caller::teacher(), false);
  const HttpResponse loaded = call("POST", load, {{"session", ada.id}}, ada.token);
  ASSERT_EQ(loaded.status, 200) << loaded.body;
  EXPECT_TRUE(body_of(loaded).contains("event_seq"));
  EXPECT_EQ(bench_.room.get(ada.id).session->view()->robots[0].controller.kind, "pid");
}

TEST_F(LibraryRoutesTest, ASessionIsSavedFromALiveOneAndLoadedAsANewSession) {
  const HttpResponse rules = call("POST", "/api/v1/library/rules", {{"name", "now"}});
  ASSERT_EQ(rules.status, 201) << rules.body;
  EXPECT_EQ(body_of(rules)["source"], "session main");
  const HttpResponse nowhere = call("POST", "/api/v1/library/runs", {{"name", "x"}, {"session", "feedbeef"}});
  EXPECT_EQ(nowhere.status, 404);
  const HttpResponse saved = call("POST", "/api/v1/library/sessions", {{"name", "kept"}});
  ASSERT_EQ(saved.status, 201) << saved.body;
  const std::string load = "/api/v1/library/sessions/" + body_of(saved)["id"].dump() + "/load";
  const HttpResponse made = call("POST", load, {{"name", "from the shelf"}});
  ASSERT_EQ(made.status, 201) << made.body;
  const json created = body_of(made);
  EXPECT_EQ(created["name"], "from the shelf");
  EXPECT_EQ(created["url"],
            "/?session=" + created["id"].get<std::string>() + "&token=" + created["token"].get<std::string>());
  EXPECT_TRUE(bench_.room.find(created["id"].get<std::string>()));
  EXPECT_EQ(call("POST", "/api/v1/library/sessions/99/load", {{"name", "x"}}).status, 404);
}

}  // namespace
}  // namespace psplab::net
