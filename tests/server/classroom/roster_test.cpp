// The classroom's roster without a transport: who a token makes, the sessions in their order, the
// gains lock, the one gate of writes (submit), removing a session and bringing one back.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/classroom/classroom.hpp"
#include "server/live/scenario_start.hpp"
#include "server/store/token_hash.hpp"
#include "tests/server/classroom/classroom_testing.hpp"

namespace psplab::classroom {
namespace {

using nlohmann::json;
using testing::ClassBench;
using testing::kTeacherToken;
using testing::refusal_of;

/// What the transport would attach: counts its watchers, records why it was closed.
struct FakeAttachment final : Attachment {
  std::size_t clients() override { return 2; }
  void close(const std::string& reason) override {
    const std::lock_guard lock(mutex);
    closed.push_back(reason);
  }
  std::mutex mutex;
  std::vector<std::string> closed;
};

class RosterTest : public ::testing::Test {
 protected:
  json controller_of(const std::string& session) {
    return bench_.submit(Caller::teacher(), session, "get_controller").body;
  }

  std::vector<std::string> removed_;
  ClassBench bench_{kTeacherToken, 3, [this](const std::string& id) { removed_.push_back(id); }};
  Classroom& room_ = bench_.room;
};

TEST_F(RosterTest, ATokenMakesTheTeacherAStudentOrNobody) {
  const Created ada = bench_.fork("Ada");
  EXPECT_EQ(room_.identify(kTeacherToken).kind, Caller::Kind::teacher);
  const Caller student = room_.identify(ada.token);
  EXPECT_EQ(student.kind, Caller::Kind::student);
  EXPECT_EQ(student.session, ada.id);
  EXPECT_EQ(room_.identify("not-a-token").kind, Caller::Kind::unknown_token);
  EXPECT_EQ(room_.identify(kTeacherToken + "x").kind, Caller::Kind::unknown_token);
  EXPECT_EQ(room_.identify(std::nullopt).kind, Caller::Kind::anonymous);
  EXPECT_EQ(room_.identify("").kind, Caller::Kind::anonymous);
  room_.remove(Caller::teacher(), ada.id);
  EXPECT_EQ(room_.identify(ada.token).kind, Caller::Kind::unknown_token) << "a removed session's token is no more";
}

TEST(Roster, WithoutTheTeachersTokenWritesAreOpenAndNoTokenIsTheTeachers) {
  ClassBench bench(std::nullopt);
  EXPECT_TRUE(bench.room.switches().writes_open);
  EXPECT_EQ(bench.room.identify("teacher-token").kind, Caller::Kind::unknown_token);
  EXPECT_NO_THROW(bench.room.require(Caller::anonymous(), Act::teach, ""));
}

TEST(Roster, ASessionsNameIsOneToSixtyCharactersWithoutControlCharacters) {
  EXPECT_EQ(session_name("Ada"), "Ada");
  std::string accents;
  for (int k = 0; k < 60; ++k) accents += "\u00e9";  // 60 characters, 120 bytes
  EXPECT_EQ(utf8_characters(accents), 60u);
  EXPECT_EQ(session_name(accents), accents);
  for (const json& bad : {json(std::string(61, 'x')), json(accents + "e"), json(""), json(3), json(nullptr)}) {
    const Refusal r = refusal_of([&] { session_name(bad); });
    EXPECT_EQ(r.reason, Reason::invalid) << bad;
    EXPECT_EQ(r.field, "name") << bad;
    EXPECT_EQ(r.message, "must be a string of 1 to 60 characters");
  }
  const Refusal forged = refusal_of([] { session_name("Ada\n12:00 psplab serve: forged", "from.name"); });
  EXPECT_EQ(forged.field, "from.name");
  EXPECT_NE(forged.message.find("control characters"), std::string::npos) << "no line breaks into the log";
  EXPECT_EQ(refusal_of([] { session_name("del\x7f"); }).reason, Reason::invalid);
}

TEST_F(RosterTest, EverySessionMainFirstThenTheStudentsInTheOrderTheyWereMade) {
  const Member main = room_.get("main");
  EXPECT_EQ(main.id, "main");
  EXPECT_EQ(main.name, "teacher");
  EXPECT_EQ(main.serial, 0u);
  EXPECT_EQ(main.session, &bench_.main);
  std::vector<std::string> ids;
  for (const char* name : {"c", "a", "b"}) ids.push_back(bench_.fork(name).id);
  EXPECT_EQ(room_.size(), 3u);
  const std::vector<Member> all = room_.all();
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].id, "main");
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(all[k + 1].id, ids[k]);
    EXPECT_EQ(all[k + 1].serial, k + 1);
    EXPECT_EQ(all[k + 1].token_hash, room_.get(ids[k]).token_hash);
    EXPECT_NE(all[k + 1].session, nullptr);
    EXPECT_NE(all[k + 1].history, nullptr);
  }
  EXPECT_EQ(room_.members().size(), 3u);
  EXPECT_EQ(room_.members()[0].name, "c");
  EXPECT_FALSE(room_.find("feedbeef"));
  const Refusal missing = refusal_of([&] { room_.get("feedbeef", "from.session"); });
  EXPECT_EQ(missing.reason, Reason::not_found);
  EXPECT_EQ(missing.field, "from.session");
  EXPECT_NE(missing.message.find("'feedbeef'"), std::string::npos);
}

TEST_F(RosterTest, OnlyTheTeacherLocksTheGains) {
  const Created ada = bench_.fork("Ada");
  EXPECT_FALSE(room_.locked());
  room_.lock_gains(Caller::teacher(), true);
  EXPECT_TRUE(room_.locked());
  EXPECT_TRUE(room_.switches().gains_locked);
  const Refusal student = refusal_of([&] { room_.lock_gains(bench_.caller_of(ada), false); });
  EXPECT_EQ(student.reason, Reason::forbidden);
  EXPECT_NE(student.message.find("locking the students' gains"), std::string::npos) << student.message;
  EXPECT_EQ(refusal_of([&] { room_.lock_gains(Caller::anonymous(), false); }).reason, Reason::unauthorized);
  EXPECT_EQ(refusal_of([&] { room_.lock_gains(Caller::unknown(), false); }).reason, Reason::forbidden);
  EXPECT_TRUE(room_.locked()) << "still";
  room_.lock_gains(Caller::teacher(), false);
  EXPECT_FALSE(room_.locked());
  room_.restore_lock(true);  // as the store kept it: no caller
  EXPECT_TRUE(room_.locked());
  const auto lines = bench_.lines();
  EXPECT_NE(std::find(lines.begin(), lines.end(), "students' gains locked"), lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "students' gains unlocked"), lines.end());
}

TEST_F(RosterTest, UnderTheLockAStudentsControllerChangeIsRefusedBeforeItReachesTheSession) {
  const Created ada = bench_.fork("Ada");
  const Caller student = bench_.caller_of(ada);
  ASSERT_TRUE(bench_.submit(student, ada.id, "controller", {{"params", {{"k1", 31}}}}).ok) << "unlocked";
  room_.lock_gains(Caller::teacher(), true);
  for (const auto& change : std::vector<std::pair<std::string, json>>{
           {"controller", {{"params", {{"k1", 30}}}}},
           {"apply", {{"payload", 1.0}, {"controller_param", {{"name", "k1"}, {"value", 30}}}}},
           {"controller", {{"kind", "pid"}}}}) {
    const Refusal r = refusal_of([&] { bench_.submit(student, ada.id, change.first, change.second); });
    EXPECT_EQ(r.reason, Reason::gains_locked) << change.first << " " << change.second;
  }
  EXPECT_EQ(controller_of(ada.id)["params"][0]["k1"], 31) << "nothing reached the session";
  const live::Reply paused = bench_.submit(student, ada.id, "pause");
  EXPECT_TRUE(paused.ok) << "the rest stays open";
  EXPECT_TRUE(room_.get(ada.id).session->state().paused);
  ASSERT_TRUE(bench_.submit(Caller::teacher(), ada.id, "controller", {{"params", {{"k1", 30}}}}).ok)
      << "the teacher's change goes through";
  EXPECT_EQ(controller_of(ada.id)["params"][0]["k1"], 30);
}

TEST_F(RosterTest, SubmitDecidesTheRightOnTheSessionItNames) {
  const Created ada = bench_.fork("Ada"), bob = bench_.fork("Bob");
  const Refusal other = refusal_of([&] { bench_.submit(bench_.caller_of(bob), ada.id, "pause"); });
  EXPECT_EQ(other.reason, Reason::forbidden);
  EXPECT_NE(other.message.find(bob.id), std::string::npos) << "names whose token it is";
  EXPECT_EQ(refusal_of([&] { bench_.submit(bench_.caller_of(bob), "main", "pause"); }).reason, Reason::forbidden)
      << "nor the main session";
  EXPECT_EQ(refusal_of([&] { bench_.submit(Caller::anonymous(), ada.id, "pause"); }).reason, Reason::unauthorized);
  EXPECT_EQ(refusal_of([&] { bench_.submit(Caller::unknown(), ada.id, "pause"); }).reason, Reason::forbidden);
  EXPECT_TRUE(bench_.submit(Caller::anonymous(), ada.id, "get_controller").ok) << "a read";
  EXPECT_TRUE(bench_.submit(Caller::teacher(), ada.id, "pause").ok) << "the teacher writes every session";
  const Refusal missing = refusal_of([&] { room_.submit(Caller::teacher(), "feedbeef", live::Pause{}, {}); });
  EXPECT_EQ(missing.reason, Reason::not_found);
  EXPECT_EQ(missing.field, "session");
  bench_.main.stop();
  EXPECT_EQ(refusal_of([&] { room_.submit(Caller::teacher(), "main", live::Pause{}, {}); }).reason, Reason::stopped);
}

TEST_F(RosterTest, OnlyTheTeacherRemovesAStudentsSessionAndItsWatchersAreLetGo) {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<FakeAttachment>> attached;
  const auto main_attachment = std::make_shared<FakeAttachment>();
  room_.set_attach(
      [&](const std::string& id, live::LiveSession&) {
        auto a = std::make_shared<FakeAttachment>();
        const std::lock_guard lock(mutex);
        attached[id] = a;
        return a;
      },
      main_attachment);
  EXPECT_EQ(room_.get("main").attachment, main_attachment.get());
  const Created ada = bench_.fork("Ada");
  ASSERT_TRUE(attached.contains(ada.id));
  EXPECT_EQ(room_.get(ada.id).attachment, attached[ada.id].get());
  EXPECT_EQ(room_.describe(room_.get(ada.id))["clients"], 2) << "the attachment's watchers";
  const std::vector<Classroom::Attached> walked = room_.attachments();
  ASSERT_EQ(walked.size(), 2u);
  EXPECT_EQ(walked[0].attachment, main_attachment.get()) << "the main session's first";
  EXPECT_EQ(walked[1].attachment, attached[ada.id].get());
  EXPECT_TRUE(walked[1].keep) << "keeps the session alive while the timer uses it";

  EXPECT_EQ(refusal_of([&] { room_.remove(bench_.caller_of(ada), ada.id); }).reason, Reason::forbidden);
  EXPECT_EQ(refusal_of([&] { room_.remove(Caller::anonymous(), ada.id); }).reason, Reason::unauthorized);
  const Refusal main = refusal_of([&] { room_.remove(Caller::teacher(), "main"); });
  EXPECT_EQ(main.reason, Reason::conflict);
  EXPECT_EQ(main.field, "session");
  EXPECT_EQ(refusal_of([&] { room_.remove(Caller::teacher(), "feedbeef"); }).reason, Reason::not_found);
  EXPECT_TRUE(removed_.empty());

  const Member kept = room_.get(ada.id);  // a use of the session under way
  room_.remove(Caller::teacher(), ada.id);
  EXPECT_FALSE(room_.find(ada.id));
  EXPECT_EQ(room_.size(), 0u);
  EXPECT_EQ(removed_, std::vector<std::string>{ada.id});
  EXPECT_EQ(attached[ada.id]->closed, std::vector<std::string>{"the session was removed"});
  EXPECT_TRUE(main_attachment->closed.empty());
  EXPECT_EQ(room_.attachments().size(), 1u);
  EXPECT_EQ(kept.session->submit(live::Pause{}, {}), live::SubmitStatus::stopped) << "stopped, still there";
  const auto lines = bench_.lines();
  EXPECT_NE(std::find(lines.begin(), lines.end(), "session " + ada.id + " 'Ada' removed"), lines.end());
}

TEST_F(RosterTest, ARestoredSessionComesBackWithItsIdNameTokenAndPlace) {
  auto start = std::make_shared<live::ScenarioStart>();
  ASSERT_TRUE(bench_.main.call(live::Fork{start}).ok);
  live::LiveConfig config = testing::test_session_config(true);
  room_.restore({"0a1b2c3d", "Ada", store::token_hash("ada-token"), 7, config, start});
  const Caller ada = room_.identify("ada-token");
  EXPECT_EQ(ada.kind, Caller::Kind::student);
  EXPECT_EQ(ada.session, "0a1b2c3d");
  const Member member = room_.get("0a1b2c3d");
  EXPECT_EQ(member.name, "Ada");
  EXPECT_EQ(member.serial, 7u);
  EXPECT_TRUE(member.session->state().paused) << "as stored";
  const Created next = bench_.fork("Bob");
  EXPECT_EQ(room_.get(next.id).serial, 8u) << "after the restored one";
  EXPECT_EQ(room_.members().back().id, next.id);
}

TEST(Roster, GhostsScenariosAndSessionsBeyondTheRobotLimitAreRefusedNamingIt) {
  ClassBench bench(kTeacherToken, 3, {}, testing::test_session_config(), 3);
  Classroom& room = bench.room;
  EXPECT_EQ(room.robots(), 1u) << "the main session's robot";
  ASSERT_TRUE(bench.submit(Caller::teacher(), "main", "add_ghost", {{"controller", {{"kind", "pid"}}}}).ok);
  EXPECT_EQ(room.robots(), 2u);
  // a fork copies main's robot and its ghost: 4 robots would be too many
  const auto ada = bench.create(Caller::teacher(), testing::new_session("Ada", FromSession{"main"}));
  ASSERT_TRUE(std::holds_alternative<Refusal>(ada));
  EXPECT_EQ(std::get<Refusal>(ada).field, "sessions");
  ASSERT_TRUE(bench.submit(Caller::teacher(), "main", "remove_ghost", {{"robot", 1}}).ok);
  const Created grace = bench.fork("Grace");
  ASSERT_FALSE(grace.id.empty());
  EXPECT_EQ(room.robots(), 2u);
  ASSERT_TRUE(bench.submit(Caller::teacher(), grace.id, "add_ghost", {{"controller", {{"kind", "smc"}}}}).ok);
  const Refusal ghost = refusal_of([&] {
    bench.submit(Caller::teacher(), "main", "add_ghost", {{"controller", {{"kind", "pid"}}}});
  });
  EXPECT_EQ(ghost.reason, Reason::conflict);
  EXPECT_EQ(ghost.field, "controller");
  EXPECT_NE(ghost.message.find("at most 3 robots in real time (--max-robots"), std::string::npos) << ghost.message;
  const auto refused = bench.create(Caller::teacher(), testing::new_session("Eve", FromSession{"main"}));
  ASSERT_TRUE(std::holds_alternative<Refusal>(refused));
  EXPECT_EQ(std::get<Refusal>(refused).field, "sessions");
  EXPECT_EQ(room.robots(), 3u) << "nothing refused is counted";
  room.remove(Caller::teacher(), grace.id);
  EXPECT_EQ(room.robots(), 1u);
}

}  // namespace
}  // namespace psplab::classroom
