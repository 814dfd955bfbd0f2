// The library service without HTTP, on a store in a temporary folder: the teacher uploads, saves,
// renames and deletes; everyone lists and reads; loading a run or a rule set is a controller change of
// the session it goes into (so the gains lock holds), and a saved session becomes a new session.
#include "server/classroom/library.hpp"

#include <gtest/gtest.h>

#include <future>
#include <memory>
#include <string>
#include <variant>

#include "server/io/json_input.hpp"
#include "server/live/scenario_start.hpp"
#include "tests/server/classroom/classroom_testing.hpp"
#include "tests/server/store/store_testing.hpp"

namespace psplab::classroom {
namespace {

using nlohmann::json;
using store::LibraryKind;
using testing::ClassBench;
using testing::refusal_of;

json scenario(const std::string& kind = "pid") {
  return {{"trajectory", {{"kind", "circle"}}}, {"controller", {{"kind", kind}}}};
}

json rules() {
  return json::parse(R"([{"rules": [{"centre": [0, 0], "width": [0.1, 1], "weight": 0.01}]}, {"rules": []},
                         {"rules": []}])");
}

std::string refusal(const json& value) {
  try {
    library_entry_name(value, "name");
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "name");
    return e.reason();
  }
  return "";
}

class LibraryTest : public ::testing::Test {
 protected:
  LibraryTest() {
    bench_.room.set_saved_sessions([this](std::int64_t id) { return library_.restore(id); });
  }

  /// Library::save, waiting for the entry or the refusal.
  std::variant<json, Refusal> save(const Caller& caller, LibraryKind kind, const std::string& name,
                                   const std::string& session = "main") {
    auto answered = std::make_shared<std::promise<std::variant<json, Refusal>>>();
    auto future = answered->get_future();
    try {
      library_.save(caller, kind, name, session, live::kMainRobot,
                    [answered](std::variant<json, Refusal> r) { answered->set_value(std::move(r)); });
    } catch (const Refused& e) {
      return e.refusal();
    }
    EXPECT_EQ(future.wait_for(std::chrono::seconds(10)), std::future_status::ready);
    return future.get();
  }
  json saved(LibraryKind kind, const std::string& name, const std::string& session = "main") {
    auto r = save(Caller::teacher(), kind, name, session);
    if (const auto* refusal = std::get_if<Refusal>(&r)) {
      ADD_FAILURE() << refusal->field << ": " << refusal->message;
      return {};
    }
    return std::get<json>(r);
  }
  /// Library::load, waiting for the session's reply; throws the refusal.
  live::Reply load(const Caller& caller, LibraryKind kind, std::int64_t id, const std::string& session) {
    auto answered = std::make_shared<std::promise<live::Reply>>();
    auto future = answered->get_future();
    library_.load(caller, kind, id, session, json(), [answered](const live::Reply& r) { answered->set_value(r); });
    EXPECT_EQ(future.wait_for(std::chrono::seconds(10)), std::future_status::ready);
    return future.get();
  }
  static void quiet(const std::string&) {}

  store::testing::TempFolder folder_;
  store::Store store_{folder_.path()};
  store::StoreWriter writer_{store_, quiet};
  ClassBench bench_;
  Library library_{
      {writer_, bench_.room, live::parse_live_scenario(testing::test_session_config().scenario, {}).robot, quiet}};
};

TEST(LibraryEntryName, IsOneToEightyCharactersWithoutControlCharacters) {
  EXPECT_EQ(library_entry_name("lesson 1", "name"), "lesson 1");
  const std::string eighty_umlauts = [] {
    std::string s;
    for (int k = 0; k < 80; ++k) s += "\xC3\xBC";  // ü: two bytes, one character
    return s;
  }();
  EXPECT_EQ(library_entry_name(eighty_umlauts, "name"), eighty_umlauts);
  EXPECT_NE(refusal(eighty_umlauts + "u"), "");
  EXPECT_EQ(refusal(std::string(81, 'x')), "must be a string of 1 to 80 characters");
  EXPECT_EQ(refusal(""), "must be a string of 1 to 80 characters");
  EXPECT_EQ(refusal(3), "must be a string of 1 to 80 characters");
  EXPECT_EQ(refusal(nullptr), "must be a string of 1 to 80 characters");
  EXPECT_EQ(refusal("tab\there"), "must not hold control characters");
  EXPECT_EQ(refusal("del\x7f"), "must not hold control characters");
}

TEST_F(LibraryTest, ChangingTheLibraryNeedsTheTeacher) {
  const Created ada = bench_.fork("Ada");
  const json item = library_.upload(Caller::teacher(), LibraryKind::run, "lesson", scenario());
  const std::int64_t id = item["id"];
  for (const Caller& caller : {bench_.caller_of(ada), Caller::anonymous(), Caller::unknown()}) {
    const auto expected = caller.kind == Caller::Kind::anonymous ? Reason::unauthorized : Reason::forbidden;
    EXPECT_EQ(refusal_of([&] { library_.upload(caller, LibraryKind::run, "x", scenario()); }).reason, expected);
    EXPECT_EQ(refusal_of([&] { library_.rename(caller, LibraryKind::run, id, "x"); }).reason, expected);
    EXPECT_EQ(refusal_of([&] { library_.remove(caller, LibraryKind::run, id); }).reason, expected);
    EXPECT_EQ(std::get<Refusal>(save(caller, LibraryKind::rules, "x", ada.id)).reason, expected);
  }
  const Refusal student = refusal_of([&] { library_.remove(bench_.caller_of(ada), LibraryKind::run, id); });
  EXPECT_NE(student.message.find("changing the library"), std::string::npos) << student.message;
  EXPECT_EQ(library_.list(LibraryKind::run)["entries"].size(), 1u);
  EXPECT_EQ(library_.list(LibraryKind::rules)["entries"].size(), 0u);
}

TEST_F(LibraryTest, AnUploadIsCheckedAsTheSessionWouldLoadItAndReadsBack) {
  const Refusal bad = refusal_of([&] {
    library_.upload(Caller::teacher(), LibraryKind::run, "x", {{"trajectory", {{"kind", "no"}}}});
  });
  EXPECT_EQ(bad.reason, Reason::invalid);
  EXPECT_EQ(bad.field, "scenario.trajectory.kind");
  EXPECT_EQ(refusal_of([&] { library_.upload(Caller::teacher(), LibraryKind::run, "x", json::array()); }).field,
            "scenario");
  EXPECT_THROW(library_.upload(Caller::teacher(), LibraryKind::rules, "x", json::array({1})), InputError);

  const json run = library_.upload(Caller::teacher(), LibraryKind::run, "lesson 1/a", scenario());
  EXPECT_EQ(run["kind"], "runs");
  EXPECT_EQ(run["name"], "lesson 1/a");
  EXPECT_EQ(run["source"], "upload");
  const json entry = library_.entry(LibraryKind::run, run["id"]);
  EXPECT_EQ(entry["scenario"], scenario());
  const Library::File file = library_.file(LibraryKind::run, run["id"]);
  EXPECT_EQ(file.file_name, "lesson-1-a.scenario.json");
  EXPECT_EQ(file.content, scenario());
  const json set = library_.upload(Caller::teacher(), LibraryKind::rules, "warm", rules());
  EXPECT_EQ(library_.file(LibraryKind::rules, set["id"]).file_name, "warm.rules.json");
  EXPECT_EQ(library_.overview()["runs"].size(), 1u);
  EXPECT_EQ(library_.overview()["limits"]["name"], kMaxLibraryName);

  const Refusal taken =
      refusal_of([&] { library_.upload(Caller::teacher(), LibraryKind::run, "lesson 1/a", scenario()); });
  EXPECT_EQ(taken.reason, Reason::conflict);
  EXPECT_EQ(taken.field, "name");
  const Refusal missing = refusal_of([&] { library_.entry(LibraryKind::run, 99); });
  EXPECT_EQ(missing.reason, Reason::not_found);
  EXPECT_EQ(missing.field, "path.id");
}

TEST_F(LibraryTest, RenameAndRemove) {
  const std::int64_t a = library_.upload(Caller::teacher(), LibraryKind::run, "a", scenario())["id"];
  const std::int64_t b = library_.upload(Caller::teacher(), LibraryKind::run, "b", scenario())["id"];
  EXPECT_EQ(library_.rename(Caller::teacher(), LibraryKind::run, a, "c")["name"], "c");
  EXPECT_EQ(library_.rename(Caller::teacher(), LibraryKind::run, a, "c")["name"], "c") << "its own name again";
  EXPECT_EQ(refusal_of([&] { library_.rename(Caller::teacher(), LibraryKind::run, a, "b"); }).reason, Reason::conflict);
  EXPECT_EQ(refusal_of([&] { library_.rename(Caller::teacher(), LibraryKind::run, 99, "d"); }).reason,
            Reason::not_found);
  library_.remove(Caller::teacher(), LibraryKind::run, b);
  EXPECT_EQ(refusal_of([&] { library_.entry(LibraryKind::run, b); }).reason, Reason::not_found);
  EXPECT_EQ(refusal_of([&] { library_.remove(Caller::teacher(), LibraryKind::run, b); }).reason, Reason::not_found);
  EXPECT_EQ(library_.list(LibraryKind::run)["entries"][0]["name"], "c");
}

TEST_F(LibraryTest, TheTeacherSavesASessionsRunRulesAndStateAndASavedSessionBecomesANewSession) {
  const json run = saved(LibraryKind::run, "now");
  EXPECT_EQ(run["source"].get<std::string>().rfind("session main at step ", 0), 0u) << run;
  EXPECT_TRUE(library_.entry(LibraryKind::run, run["id"])["scenario"].contains("trajectory"));
  const json set = saved(LibraryKind::rules, "its rules");
  EXPECT_EQ(set["source"], "session main");
  EXPECT_EQ(library_.entry(LibraryKind::rules, set["id"])["rules"].size(), 3u);
  ASSERT_TRUE(bench_.submit(Caller::teacher(), "main", "pause").ok);
  const json state = saved(LibraryKind::session, "paused");
  const Refusal nowhere = std::get<Refusal>(save(Caller::teacher(), LibraryKind::run, "x", "feedbeef"));
  EXPECT_EQ(nowhere.reason, Reason::not_found);

  const std::int64_t id = state["id"];
  EXPECT_TRUE(library_.restore(id).paused);
  const Created ada = [&] {
    auto answered = std::make_shared<std::promise<std::variant<Created, Refusal>>>();
    library_.load_session(Caller::teacher(), id, "from the shelf",
                          [answered](std::variant<Created, Refusal> r) { answered->set_value(std::move(r)); });
    return std::get<Created>(answered->get_future().get());
  }();
  const live::SessionState s = bench_.room.get(ada.id).session->state();
  EXPECT_TRUE(s.paused) << "as saved";
  EXPECT_EQ(s.step, library_.entry(LibraryKind::session, id)["step"]);
  EXPECT_EQ(refusal_of([&] { library_.load_session(bench_.caller_of(ada), id, "x", {}); }).reason, Reason::forbidden);
  const Refusal missing = refusal_of([&] { library_.restore(99); });
  EXPECT_EQ(missing.reason, Reason::not_found);
  EXPECT_EQ(missing.field, "from.saved");
}

TEST_F(LibraryTest, LoadingARunOrARuleSetIsAControllerChangeOfItsSession) {
  const Created ada = bench_.fork("Ada"), bob = bench_.fork("Bob");
  const Caller student = bench_.caller_of(ada);
  const std::int64_t run = library_.upload(Caller::teacher(), LibraryKind::run, "pid", scenario())["id"];
  const std::int64_t set = library_.upload(Caller::teacher(), LibraryKind::rules, "warm", rules())["id"];
  EXPECT_TRUE(load(student, LibraryKind::rules, set, ada.id).ok) << "into its own session, unlocked";

  bench_.room.lock_gains(Caller::teacher(), true);
  for (const auto& entry : {std::pair{LibraryKind::run, run}, std::pair{LibraryKind::rules, set}}) {
    const LibraryKind kind = entry.first;
    const std::int64_t id = entry.second;
    const Refusal locked = refusal_of([&] { load(student, kind, id, ada.id); });
    EXPECT_EQ(locked.reason, Reason::gains_locked) << store::library_kind_name(kind);
    EXPECT_EQ(refusal_of([&] { load(student, kind, id, bob.id); }).reason, Reason::forbidden)
        << "nor into another's session";
    EXPECT_EQ(refusal_of([&] { load(student, kind, 99, ada.id); }).reason, Reason::not_found);
  }
  EXPECT_EQ(bench_.room.get(ada.id).session->view()->robots[0].controller.kind, "dgfnc") << "nothing loaded";
  ASSERT_TRUE(load(Caller::teacher(), LibraryKind::run, run, ada.id).ok) << "the teacher's goes through";
  EXPECT_EQ(bench_.room.get(ada.id).session->view()->robots[0].controller.kind, "pid");
  EXPECT_EQ(refusal_of([&] { load(Caller::teacher(), LibraryKind::run, run, "feedbeef"); }).reason, Reason::not_found);
}

}  // namespace
}  // namespace psplab::classroom
