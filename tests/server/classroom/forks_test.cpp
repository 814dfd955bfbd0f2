// New sessions without a transport: a student joining with the class code, the teacher's forks, a
// scenario and a saved session, a student's branch of its own session, and the --max-sessions limit.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "server/classroom/classroom.hpp"
#include "server/live/session_past.hpp"
#include "tests/server/classroom/classroom_testing.hpp"

namespace psplab::classroom {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using testing::ClassBench;
using testing::kClassCode;
using testing::new_session;

/// The refusal of a create() that must be refused.
Refusal refused(const std::variant<Created, Refusal>& made) {
  if (const auto* r = std::get_if<Refusal>(&made)) return *r;
  ADD_FAILURE() << "made " << std::get<Created>(made).id;
  return {};
}

/// What a create() that must succeed made.
Created made(const std::variant<Created, Refusal>& result) {
  if (const auto* c = std::get_if<Created>(&result)) return *c;
  ADD_FAILURE() << std::get<Refusal>(result).field << ": " << std::get<Refusal>(result).message;
  return {};
}

/// The past of `session` once it holds at least `steps` steps (its worker follows the steps a while
/// after they ran), waiting up to 5 s.
live::PastRange past_of(const live::LiveSession& session, std::int64_t steps) {
  live::PastRange past = session.past();
  for (int k = 0; k < 500 && !(past.any && past.last_step >= past.first_step + steps); ++k) {
    std::this_thread::sleep_for(10ms);
    past = session.past();
  }
  EXPECT_TRUE(past.any);
  EXPECT_GE(past.last_step, past.first_step + steps);
  return past;
}

class ForksTest : public ::testing::Test {
 protected:
  NewSession joining(const std::string& name, std::string code = kClassCode) {
    return new_session(name, FromSession{"main"}, std::move(code));
  }
  NewSession branch(const std::string& name, const std::string& of, std::int64_t at) {
    return new_session(name, FromPast{of, at});
  }

  ClassBench bench_;
  Classroom& room_ = bench_.room;
};

TEST_F(ForksTest, AStudentJoinsWithTheClassCodeAndGetsATokenOfItsOwn) {
  const Created ada = made(bench_.create(Caller::anonymous(), joining("Ada")));
  EXPECT_EQ(ada.name, "Ada");
  EXPECT_EQ(ada.id.size(), 8u);
  EXPECT_EQ(ada.token.size(), 32u);
  const Caller caller = room_.identify(ada.token);
  EXPECT_EQ(caller.kind, Caller::Kind::student);
  EXPECT_EQ(caller.session, ada.id);
  EXPECT_EQ(room_.get(ada.id).token_hash.find(ada.token), std::string::npos) << "the roster keeps its hash only";
  for (const std::string& line : bench_.lines()) EXPECT_EQ(line.find(ada.token), std::string::npos) << line;
  EXPECT_NE(made(bench_.create(bench_.caller_of(ada), joining("Ada again"))).id, ada.id)
      << "the code is enough, whoever calls";
}

TEST_F(ForksTest, AWrongClassCodeIsForbiddenNamingClass) {
  for (const std::string code : {"000000", "", "c0de4", "c0de421"}) {
    const Refusal r = refused(bench_.create(Caller::anonymous(), joining("Eve", code)));
    EXPECT_EQ(r.reason, Reason::forbidden) << code;
    EXPECT_EQ(r.field, "class") << code;
  }
  const Refusal other_start =
      refused(bench_.create(Caller::anonymous(), new_session("Eve", FromScenario{json::object()}, kClassCode)));
  EXPECT_EQ(other_start.reason, Reason::invalid);
  EXPECT_EQ(other_start.field, "from");
  EXPECT_EQ(room_.size(), 0u);
}

TEST_F(ForksTest, WithoutTheCodeOnlyTheTeacherMakesSessions) {
  const Refusal anonymous = refused(bench_.create(Caller::anonymous(), new_session("Eve", FromSession{"main"})));
  EXPECT_EQ(anonymous.reason, Reason::unauthorized);
  EXPECT_EQ(refused(bench_.create(Caller::unknown(), new_session("Eve"))).reason, Reason::forbidden);
  const Created ada = bench_.fork("Ada");
  const Refusal student = refused(bench_.create(bench_.caller_of(ada), new_session("Eve", FromSession{ada.id})));
  EXPECT_EQ(student.reason, Reason::forbidden) << "not even a fork of its own session";
  EXPECT_NE(student.message.find("creating and removing sessions"), std::string::npos) << student.message;
  EXPECT_EQ(room_.size(), 1u);
}

TEST_F(ForksTest, AForkRunsOnFromItsSessionsStepWithItsGains) {
  ASSERT_TRUE(bench_.submit(Caller::teacher(), "main", "controller", {{"params", {{"k1", 33}}}}).ok);
  std::this_thread::sleep_for(100ms);
  const std::int64_t step = bench_.main.state().step;
  const Created ada = bench_.fork("Ada");
  const Member member = room_.get(ada.id);
  EXPECT_EQ(member.name, "Ada");
  EXPECT_GE(member.session->state().step, step);
  EXPECT_NE(member.session->id(), bench_.main.id()) << "a session of its own";
  EXPECT_EQ(bench_.submit(Caller::teacher(), ada.id, "get_controller").body["params"][0]["k1"], 33);
  const Created bob = bench_.fork("Bob", ada.id);  // a fork of a student's session
  EXPECT_GE(room_.get(bob.id).session->state().step, step);
  const Refusal missing = refused(bench_.create(Caller::teacher(), new_session("Eve", FromSession{"feedbeef"})));
  EXPECT_EQ(missing.reason, Reason::not_found);
  EXPECT_EQ(missing.field, "from.session");
}

TEST_F(ForksTest, TheLimitCountsEverySessionAndRemovingOneMakesRoom) {
  std::vector<std::string> ids;
  for (const char* name : {"a", "b", "c"}) ids.push_back(bench_.fork(name).id);
  for (const NewSession& request : {new_session("d"), joining("d")}) {
    const Refusal over = refused(bench_.create(request.class_code ? Caller::anonymous() : Caller::teacher(), request));
    EXPECT_EQ(over.reason, Reason::conflict);
    EXPECT_EQ(over.field, "sessions");
    EXPECT_NE(over.message.find("at most 3 student sessions (--max-sessions)"), std::string::npos) << over.message;
  }
  room_.remove(Caller::teacher(), ids[0]);
  EXPECT_EQ(bench_.fork("d").name, "d") << "room again";
  EXPECT_EQ(room_.size(), 3u);
}

TEST(Forks, NoStudentSessionsAtAllWithALimitOfZero) {
  ClassBench bench(testing::kTeacherToken, 0);
  EXPECT_EQ(refused(bench.create(Caller::teacher(), new_session("a"))).reason, Reason::conflict);
}

TEST_F(ForksTest, AStudentBranchesItsOwnSessionAndNoOther) {
  const Created ada = bench_.fork("Ada"), bob = bench_.fork("Bob");
  const Caller student = bench_.caller_of(ada);
  ASSERT_TRUE(bench_.submit(student, ada.id, "pause").ok);
  ASSERT_TRUE(bench_.submit(student, ada.id, "step", {{"steps", 300}}).ok);
  const std::int64_t at = past_of(*room_.get(ada.id).session, 200).first_step +
                          100;  // its past starts where it was forked from the main session

  const Created own = made(bench_.create(student, branch("Ada's branch", ada.id, at)));
  const live::SessionState state = room_.get(own.id).session->state();
  EXPECT_EQ(state.step, at);
  EXPECT_TRUE(state.paused) << "a branch waits at its step";
  EXPECT_EQ(room_.identify(own.token).session, own.id) << "a token of its own";
  for (const std::string& of : {std::string("main"), bob.id}) {
    const Refusal other = refused(bench_.create(student, branch("not hers", of, at)));
    EXPECT_EQ(other.reason, Reason::forbidden) << of;
    EXPECT_EQ(other.field, "authorization");
  }
  EXPECT_EQ(refused(bench_.create(Caller::anonymous(), branch("b", ada.id, at))).reason, Reason::unauthorized);
  room_.remove(Caller::teacher(), bob.id);  // room under --max-sessions
  EXPECT_EQ(made(bench_.create(Caller::teacher(), branch("the teacher's", ada.id, at))).name, "the teacher's");
}

TEST(Forks, AStudentKeepsAtMostThreeBranchesCountingTheBranchesOfItsBranches) {
  ClassBench bench(testing::kTeacherToken, 10);
  const Created ada = bench.fork("Ada");
  const Caller student = bench.caller_of(ada);
  ASSERT_TRUE(bench.submit(student, ada.id, "pause").ok);
  ASSERT_TRUE(bench.submit(student, ada.id, "step", {{"steps", 300}}).ok);
  const std::int64_t at = past_of(*bench.room.get(ada.id).session, 200).first_step + 100;
  std::vector<Created> branches;
  for (int k = 0; k < 3; ++k) branches.push_back(made(bench.create(student, new_session("b", FromPast{ada.id, at}))));
  const Refusal fourth = refused(bench.create(student, new_session("b", FromPast{ada.id, at})));
  EXPECT_EQ(fourth.reason, Reason::conflict);
  EXPECT_EQ(fourth.field, "from.session");
  EXPECT_NE(fourth.message.find("--max-branches-per-student"), std::string::npos) << fourth.message;
  const Refusal of_a_branch =
      refused(bench.create(bench.caller_of(branches[0]), new_session("bb", FromPast{branches[0].id, at})));
  EXPECT_EQ(of_a_branch.reason, Reason::conflict) << "a branch's branch counts against Ada's quota";
  EXPECT_EQ(made(bench.create(Caller::teacher(), new_session("t", FromPast{ada.id, at}))).name, "t")
      << "the teacher's branches are no student's";
  bench.room.remove(Caller::teacher(), branches[1].id);
  EXPECT_EQ(made(bench.create(student, new_session("again", FromPast{ada.id, at}))).name, "again") << "room again";
}

TEST_F(ForksTest, WrongCodesFromOneAddressBackOffThatAddressOnly) {
  const auto from = [&](std::string address, std::string code) {
    NewSession request = joining("Eve", std::move(code));
    request.address = std::move(address);
    return bench_.create(Caller::anonymous(), std::move(request));
  };
  for (int k = 0; k < kFreeWrongCodes; ++k) EXPECT_EQ(refused(from("10.0.0.9", "WRONG")).reason, Reason::forbidden);
  const Refusal locked = refused(from("10.0.0.9", "WRONG"));
  EXPECT_EQ(locked.reason, Reason::rate_limited);
  EXPECT_EQ(locked.field, "class");
  EXPECT_EQ(locked.retry_after_s, 1);
  EXPECT_EQ(refused(from("10.0.0.9", kClassCode)).reason, Reason::rate_limited) << "the right code too, for now";
  EXPECT_EQ(made(from("10.0.0.10", kClassCode)).name, "Eve") << "another address";
  EXPECT_EQ(room_.code_figures().wrong, 6u);
  EXPECT_EQ(room_.code_figures().backed_off, 1u);
}

TEST_F(ForksTest, ABranchOutsideThePastIsRefusedNamingFromAtStep) {
  const std::int64_t step = bench_.main.state().step;
  const Refusal late = refused(bench_.create(Caller::teacher(), branch("b", "main", step + 100000)));
  EXPECT_EQ(late.reason, Reason::not_found);
  EXPECT_EQ(late.field, "from.at_step");
  EXPECT_NE(late.message.find("is not in the session's past"), std::string::npos) << late.message;
  EXPECT_EQ(room_.size(), 0u);
  EXPECT_EQ(bench_.fork("after").name, "after") << "the refused one holds no place";
}

TEST_F(ForksTest, AScenarioIsHeldToWhatTheMainSessionMayLoad) {
  const Refusal kind =
      refused(bench_.create(Caller::teacher(), new_session("x", FromScenario{{{"trajectory", {{"kind", "spiral"}}}}})));
  EXPECT_EQ(kind.reason, Reason::invalid);
  EXPECT_EQ(kind.field, "from.scenario.trajectory.kind");
  const Refusal file = refused(bench_.create(
      Caller::teacher(), new_session("x", FromScenario{{{"trajectory", {{"kind", "circle"}}},
                                                        {"warm_start", {{"rules_file", "../../etc/passwd"}}}}})));
  EXPECT_EQ(file.field, "from.scenario.warm_start.rules_file");
  const Created pid = made(bench_.create(
      Caller::teacher(),
      new_session("pid", FromScenario{{{"trajectory", {{"kind", "circle"}}}, {"controller", {{"kind", "pid"}}}}})));
  EXPECT_EQ(room_.get(pid.id).session->view()->robots[0].controller.kind, "pid") << "the scenario's controller";
}

TEST_F(ForksTest, ASavedSessionNeedsALibrary) {
  const Refusal none = refused(bench_.create(Caller::teacher(), new_session("x", FromSaved{3})));
  EXPECT_EQ(none.reason, Reason::not_found);
  EXPECT_EQ(none.field, "from.saved");
  std::int64_t asked = 0;
  room_.set_saved_sessions([&](std::int64_t id) -> live::RestoredStart {
    asked = id;
    throw Refused(Reason::conflict, "from.saved", "does not read back");
  });
  const Refusal conflict = refused(bench_.create(Caller::teacher(), new_session("x", FromSaved{5})));
  EXPECT_EQ(asked, 5);
  EXPECT_EQ(conflict.reason, Reason::conflict);
  EXPECT_EQ(refused(bench_.create(bench_.caller_of(bench_.fork("Ada")), new_session("x", FromSaved{5}))).reason,
            Reason::forbidden)
      << "the teacher's right";
  EXPECT_EQ(room_.size(), 1u);
  EXPECT_EQ(bench_.fork("b").name, "b") << "the refused ones hold no place";
}

TEST_F(ForksTest, ASessionTheStoreCannotKeepIsRefusedAndGone) {
  std::vector<std::string> kept;
  room_.set_persist([&](const Member& member, Kept then) {
    if (member.name == "Ada") return then(std::nullopt);
    kept.push_back(member.id);  // the session is in the roster while the store writes it
    then(store_refusal(store::StoreError("/data/psplab.db", "database or disk is full", true)));
  });
  const Refusal full = refused(bench_.create(Caller::anonymous(), joining("Bob")));
  EXPECT_EQ(full.reason, Reason::insufficient_storage);
  EXPECT_EQ(full.field, "store");
  EXPECT_NE(full.message.find("/data/psplab.db"), std::string::npos) << full.message;
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_THROW(room_.get(kept[0]), Refused) << "removed again: no session the store does not hold";
  EXPECT_EQ(room_.size(), 0u);
  EXPECT_EQ(made(bench_.create(Caller::anonymous(), joining("Ada"))).name, "Ada");
  EXPECT_EQ(room_.size(), 1u);
}

}  // namespace
}  // namespace psplab::classroom
