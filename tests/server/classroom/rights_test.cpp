// Who may do what, without HTTP: decide() on callers, acts and the class's switches, and act_of()
// on commands parsed from the REST API's bodies (live::parse_command), so that the acts are those of
// real requests.
#include "server/classroom/rights.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "tests/server/classroom/classroom_testing.hpp"

namespace psplab::classroom {
namespace {

using nlohmann::json;
using testing::test_session_config;

constexpr ClassSwitches kClosed{false, false};
constexpr ClassSwitches kLocked{false, true};
constexpr ClassSwitches kOpen{true, false};

const std::vector<Act> kEveryAct = {Act::read, Act::write, Act::change_controller, Act::branch, Act::teach};

json rules() {
  return json::parse(R"([{"rules": [{"centre": [0, 0], "width": [0.1, 1], "weight": 0.01}]}, {"rules": []},
                         {"rules": []}])");
}

/// Commands as the session's routes parse them, built for a session that never starts.
class RightsTest : public ::testing::Test {
 protected:
  live::Command parse(std::string_view op, const json& body = json::object()) const {
    return testing::command(session_, op, body);
  }
  live::Command load_scenario() const {
    return live::LoadScenario{
        session_.prepare_scenario(json::parse(R"({"trajectory": {"kind": "circle"}, "controller": {"kind": "pid"}})"))};
  }
  /// Every command that changes a controller, named.
  std::vector<std::pair<std::string, live::Command>> controller_changes() const {
    return {
        {"PATCH /controller params", parse("controller", {{"params", {{"k1", 30}}}})},
        {"PATCH /controller kind", parse("controller", {{"kind", "pid"}})},
        {"PATCH /controller preset", parse("controller", {{"kind", "dgfnc"}, {"preset", "paper"}})},
        {"PATCH /controller joint", parse("controller", {{"joint", 1}, {"params", {{"k1", 30}}}})},
        {"POST /actions controller", parse("apply", {{"controller", "pid"}})},
        {"POST /actions controller_param", parse("apply", {{"controller_param", {{"name", "k1"}, {"value", 30}}}})},
        {"POST /actions rules", parse("apply", {{"rules", rules()}})},
        {"PUT /controller/snapshot", parse("snapshot", {{"rules", rules()}})},
        {"POST /actions payload and controller", parse("apply", {{"payload", 1.0}, {"controller", "pid"}})},
        {"POST /actions noise and controller_param",
         parse("apply", {{"noise", {{"angle_std", 0.001}}}, {"controller_param", {{"name", "k1"}, {"value", 31}}}})},
        {"POST /session/scenario", load_scenario()},
    };
  }
  /// Commands that write a session without touching a controller, named.
  std::vector<std::pair<std::string, live::Command>> other_writes() const {
    return {
        {"POST /sim/pause", parse("pause")},
        {"POST /sim/resume", parse("resume")},
        {"POST /sim/reset", parse("reset")},
        {"POST /sim/step", parse("step", {{"steps", 2}})},
        {"PATCH /sim", parse("speed", {{"speed", 2}})},
        {"POST /disturbances",
         parse("disturbance", {{"channel", "tool_force"}, {"profile", "step"}, {"force", {1, 2, 3}}})},
        {"DELETE /disturbances/1", parse("remove_disturbance", {{"id", 1}})},
        {"DELETE /disturbances", parse("clear_disturbances")},
        {"PUT /trajectory",
         parse("trajectory", {{"kind", "circle"}, {"centre", {0, 0, 0.4}}, {"radius", 0.02}, {"period", 4}})},
        {"POST /actions payload", parse("apply", {{"payload", 2.0}})},
        {"POST /ghosts", parse("add_ghost", {{"controller", {{"kind", "pid"}}}})},
        {"DELETE /ghosts/1", parse("remove_ghost", {{"robot", 1}})},
    };
  }

  live::LiveSession session_{test_session_config()};
};

TEST_F(RightsTest, ACommandsActComesFromItsType) {
  for (const auto& [name, c] : controller_changes()) EXPECT_EQ(act_of(c), Act::change_controller) << name;
  for (const auto& [name, c] : other_writes()) EXPECT_EQ(act_of(c), Act::write) << name;
  for (const char* op : {"get_controller", "get_rules", "export_snapshot", "export_scenario"})
    EXPECT_EQ(act_of(parse(op)), Act::read) << op;
  EXPECT_EQ(act_of(live::Fork{}), Act::write);
}

TEST(Rights, TheTeacherMayEverything) {
  for (const ClassSwitches s : {kClosed, kLocked, kOpen})
    for (const Act act : kEveryAct)
      for (const std::string_view session : {"", "main", "ab12cd34"})
        EXPECT_FALSE(decide(Caller::teacher(), act, session, s)) << static_cast<int>(act) << " " << session;
}

TEST(Rights, ReadsAreOpenToEveryone) {
  for (const Caller& caller : {Caller::teacher(), Caller::student("ab12cd34"), Caller::anonymous(), Caller::unknown()})
    for (const ClassSwitches s : {kClosed, kLocked, kOpen})
      for (const std::string_view session : {"", "main", "ab12cd34", "ef56ab78"})
        EXPECT_FALSE(decide(caller, Act::read, session, s)) << static_cast<int>(caller.kind) << " " << session;
}

TEST(Rights, AStudentWritesItsOwnSessionOnly) {
  const Caller ada = Caller::student("ab12cd34");
  for (const Act act : {Act::write, Act::change_controller, Act::branch})
    EXPECT_FALSE(decide(ada, act, "ab12cd34", kClosed)) << static_cast<int>(act);
  for (const std::string_view other : {"ef56ab78", "main", ""})
    for (const Act act : {Act::write, Act::change_controller, Act::branch}) {
      const auto refusal = decide(ada, act, other, kClosed);
      ASSERT_TRUE(refusal) << other;
      EXPECT_EQ(refusal->reason, Reason::forbidden);
      EXPECT_EQ(refusal->field, "authorization");
      EXPECT_NE(refusal->message.find("'ab12cd34'"), std::string::npos) << "names whose token it is";
      EXPECT_NE(refusal->message.find("that session only"), std::string::npos) << refusal->message;
    }
  EXPECT_TRUE(decide(ada, Act::write, "ef56ab78", kOpen)) << "open writes open nothing to a student's token";
}

TEST(Rights, AStudentNeverTeaches) {
  const Caller ada = Caller::student("ab12cd34");
  for (const ClassSwitches s : {kClosed, kLocked, kOpen})
    for (const std::string_view session : {"", "ab12cd34"}) {
      const auto refusal = decide(ada, Act::teach, session, s);
      ASSERT_TRUE(refusal);
      EXPECT_EQ(refusal->reason, Reason::forbidden);
      EXPECT_NE(refusal->message.find("creating and removing sessions needs the teacher's"), std::string::npos)
          << refusal->message;
    }
  EXPECT_NE(decide(ada, Act::teach, "", kClosed, "changing the library")->message.find("changing the library"),
            std::string::npos)
      << "names the act";
}

TEST_F(RightsTest, UnderTheGainsLockAStudentChangesNoControllerButWritesTheRest) {
  const Caller ada = Caller::student("ab12cd34");
  for (const auto& [name, c] : controller_changes()) {
    EXPECT_FALSE(decide(ada, act_of(c), "ab12cd34", kClosed)) << name << ": unlocked";
    const auto refusal = decide(ada, act_of(c), "ab12cd34", kLocked);
    ASSERT_TRUE(refusal) << name;
    EXPECT_EQ(refusal->reason, Reason::gains_locked) << name;
    EXPECT_EQ(refusal->field, "authorization");
    EXPECT_NE(refusal->message.find("locked the students' gains"), std::string::npos) << refusal->message;
    EXPECT_FALSE(decide(Caller::teacher(), act_of(c), "ab12cd34", kLocked)) << name << ": the teacher's";
    EXPECT_EQ(decide(ada, act_of(c), "ef56ab78", kLocked)->reason, Reason::forbidden) << name << ": not its session";
  }
  for (const auto& [name, c] : other_writes()) EXPECT_FALSE(decide(ada, act_of(c), "ab12cd34", kLocked)) << name;
  EXPECT_FALSE(decide(ada, Act::branch, "ab12cd34", kLocked)) << "a branch of its own session";
}

/// Every act but a read of `caller` on `session` is refused for `reason` while writes are closed,
/// and done while they are open.
void expect_refused_unless_writes_are_open(const Caller& caller, std::string_view session, Reason reason) {
  for (const Act act : {Act::write, Act::change_controller, Act::branch, Act::teach}) {
    const auto refusal = decide(caller, act, session, kClosed);
    ASSERT_TRUE(refusal) << static_cast<int>(act);
    EXPECT_EQ(refusal->reason, reason);
    EXPECT_EQ(refusal->field, "authorization");
    EXPECT_FALSE(decide(caller, act, session, kOpen)) << static_cast<int>(act);
  }
}

TEST(Rights, WithoutATokenWritesNeedOneUnlessTheyAreOpen) {
  expect_refused_unless_writes_are_open(Caller::anonymous(), "main", Reason::unauthorized);
  EXPECT_NE(decide(Caller::anonymous(), Act::write, "main", kClosed)->message.find("Authorization: Bearer <token>"),
            std::string::npos);
  EXPECT_NE(decide(Caller::anonymous(), Act::teach, "", kClosed)->message.find("the teacher's token"),
            std::string::npos);
  EXPECT_FALSE(decide(Caller::anonymous(), Act::change_controller, "main", {true, true}))
      << "the lock is the students'";
}

TEST(Rights, AnUnknownTokenIsForbiddenUnlessWritesAreOpen) {
  expect_refused_unless_writes_are_open(Caller::unknown(), "ab12cd34", Reason::forbidden);
  EXPECT_NE(decide(Caller::unknown(), Act::teach, "", kClosed)->message.find("not the teacher's"), std::string::npos);
  EXPECT_NE(decide(Caller::unknown(), Act::write, "main", kClosed)->message.find("not valid"), std::string::npos);
}

TEST(Rights, RequireThrowsTheRefusalDecideGives) {
  EXPECT_NO_THROW(require(Caller::teacher(), Act::teach, "", kClosed));
  const Refusal refusal =
      testing::refusal_of([] { require(Caller::student("ab12cd34"), Act::change_controller, "ab12cd34", kLocked); });
  EXPECT_EQ(refusal.reason, Reason::gains_locked);
  EXPECT_EQ(refusal.message, decide(Caller::student("ab12cd34"), Act::change_controller, "ab12cd34", kLocked)->message);
}

}  // namespace
}  // namespace psplab::classroom
