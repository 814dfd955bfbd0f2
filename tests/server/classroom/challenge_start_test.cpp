// The teacher starts the class's challenge, without a transport: the teacher's right, the
// scenario checked before any session changes, every session a contestant and loading it live.
#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <string>
#include <thread>

#include "server/classroom/classroom.hpp"
#include "tests/server/classroom/classroom_testing.hpp"

namespace psplab::classroom {
namespace {

using nlohmann::json;
using testing::refusal_of;

json challenge(double duration = 0.3) {
  return {{"name", "tiny"},
          {"title", "A tiny one"},
          {"duration", duration},
          {"trajectory", {{"kind", "circle"}}},
          {"controller", {{"kind", "dgfnc"}}}};
}

class ChallengeStartTest : public ::testing::Test {
 protected:
  json finished() {
    for (int k = 0; k < 500; ++k) {
      const json r = room_.challenge().results();
      if (r["state"] == "done") return r;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return room_.challenge().results();
  }

  testing::ClassBench bench_;
  Classroom& room_ = bench_.room;
};

TEST_F(ChallengeStartTest, OnlyTheTeacherStartsAChallenge) {
  const Created ada = bench_.fork("Ada");
  const Refusal student = refusal_of([&] { room_.start_challenge(bench_.caller_of(ada), challenge()); });
  EXPECT_EQ(student.reason, Reason::forbidden);
  EXPECT_NE(student.message.find("starting a challenge"), std::string::npos) << student.message;
  EXPECT_EQ(refusal_of([&] { room_.start_challenge(Caller::anonymous(), challenge()); }).reason, Reason::unauthorized);
  EXPECT_EQ(room_.challenge().results()["state"], "none");
}

TEST_F(ChallengeStartTest, TheScenarioIsCheckedBeforeAnySessionChanges) {
  for (const double duration : {0.0, -1.0, 301.0}) {
    const Refusal r = refusal_of([&] { room_.start_challenge(Caller::teacher(), challenge(duration)); });
    EXPECT_EQ(r.reason, Reason::invalid) << duration;
    EXPECT_EQ(r.field, "scenario.duration") << duration;
  }
  json no_duration = challenge();
  no_duration.erase("duration");
  EXPECT_EQ(refusal_of([&] { room_.start_challenge(Caller::teacher(), no_duration); }).field, "scenario.duration");
  json spiral = challenge();
  spiral["trajectory"]["kind"] = "spiral";
  const Refusal kind = refusal_of([&] { room_.start_challenge(Caller::teacher(), spiral); });
  EXPECT_EQ(kind.reason, Reason::invalid);
  EXPECT_EQ(kind.field, "scenario.trajectory.kind");
  EXPECT_EQ(room_.challenge().results()["state"], "none");
  EXPECT_EQ(room_.get("main").session->view()->scenario.name, "") << "nothing loaded";
}

TEST_F(ChallengeStartTest, EverySessionIsAContestantAndLoadsTheChallengeLive) {
  const Created ada = bench_.fork("Ada");
  ASSERT_TRUE(bench_.submit(Caller::teacher(), ada.id, "controller", {{"kind", "pid"}}).ok);
  const json started = room_.start_challenge(Caller::teacher(), challenge());
  EXPECT_EQ(started["contestants"], 2);
  const json done = finished();
  ASSERT_EQ(done["state"], "done");
  ASSERT_EQ(done["results"].size(), 2u);
  std::set<std::string> sessions;
  for (const json& r : done["results"]) sessions.insert(r["session"].get<std::string>());
  EXPECT_EQ(sessions, (std::set<std::string>{"main", ada.id}));
  const auto loaded = [&](const std::string& id) {
    for (int k = 0; k < 200 && room_.get(id).session->view()->scenario.name != "tiny"; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return room_.get(id).session->view()->scenario.name;
  };
  EXPECT_EQ(loaded("main"), "tiny");
  EXPECT_EQ(loaded(ada.id), "tiny");
  EXPECT_EQ(room_.get(ada.id).session->view()->robots[0].controller.kind, "pid") << "with its own controller";
  const Refusal again = refusal_of([&] {
    room_.start_challenge(Caller::teacher(), challenge(60));
    room_.start_challenge(Caller::teacher(), challenge());
  });
  EXPECT_EQ(again.reason, Reason::conflict) << "one at a time";
}

}  // namespace
}  // namespace psplab::classroom
