// The keeper against a real store in a temporary folder: every session checkpointed, the final
// checkpoint at the step the sessions stand at, checkpoints due on the interval or on a change, a
// removed session's row gone for good, the class's meta kept.
#include "server/classroom/session_keeper.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "server/live/scenario_start.hpp"
#include "server/live/session_checkpoint.hpp"
#include "server/store/token_hash.hpp"
#include "tests/server/classroom/classroom_testing.hpp"
#include "tests/server/store/store_testing.hpp"

namespace psplab::classroom {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using testing::ClassBench;

class SessionKeeperTest : public ::testing::Test {
 protected:
  SessionKeeper& keeper(double interval_s) {
    keeper_ = std::make_unique<SessionKeeper>(KeeperContext{bench_.room, writer_, interval_s, quiet});
    return *keeper_;
  }
  void teacher(std::string_view session, std::string_view op, const json& body = json::object()) {
    const live::Reply r = bench_.submit(Caller::teacher(), session, op, body);
    EXPECT_TRUE(r.ok) << op << ": " << r.error.message;
  }
  static void quiet(const std::string&) {}

  store::testing::TempFolder folder_;
  store::Store store_{folder_.path()};
  store::StoreWriter writer_{store_, quiet};
  ClassBench bench_{testing::kTeacherToken, 3, [this](const std::string& id) { keeper_->forget(id); }};
  std::unique_ptr<SessionKeeper> keeper_;  ///< stopped before the bench's classroom goes
};

TEST_F(SessionKeeperTest, TheFinalCheckpointHoldsEverySessionAtItsStepAndReadsBack) {
  const Created ada = bench_.fork("Ada");
  teacher("main", "pause");
  teacher(ada.id, "pause");
  EXPECT_EQ(keeper(1.0).checkpoint_all(), 2u);
  const auto rows = store_.sessions();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].id, "main");
  EXPECT_EQ(rows[0].step, bench_.main.state().step);
  EXPECT_EQ(rows[1].id, ada.id);
  EXPECT_EQ(rows[1].serial, 1);
  EXPECT_EQ(rows[1].name, "Ada");
  EXPECT_EQ(rows[1].token_hash, store::token_hash(ada.token));
  EXPECT_EQ(rows[1].checkpoint.find(ada.token), std::string::npos) << "never the token";
  const auto model = live::parse_live_scenario(testing::test_session_config().scenario, {}).robot;
  const live::RestoredStart back = live::restore_session(json::parse(rows[0].checkpoint), model);
  EXPECT_TRUE(back.paused);
  EXPECT_EQ(back.step, bench_.main.state().step);
  EXPECT_EQ(back.start.main->steps(), bench_.main.state().step);
  EXPECT_TRUE(json::parse(rows[0].export_scenario).contains("trajectory"));
  EXPECT_EQ(json::parse(*store_.meta("class")), (json{{"class_code", "c0de42"}, {"gains_locked", false}}));
  bench_.room.lock_gains(Caller::teacher(), true);
  keeper_->checkpoint_all();
  EXPECT_EQ(json::parse(*store_.meta("class"))["gains_locked"], true) << "the lock is kept";
}

TEST_F(SessionKeeperTest, ARunningSessionIsCheckpointedEveryIntervalAndAPausedOneOnAChange) {
  teacher("main", "pause");
  SessionKeeper& k = keeper(0.2);
  std::this_thread::sleep_for(400ms);
  const std::uint64_t paused_writes = k.written();
  EXPECT_GE(paused_writes, 1u) << "its first checkpoint";
  std::this_thread::sleep_for(400ms);
  EXPECT_EQ(k.written(), paused_writes) << "nothing changed: nothing written";
  teacher("main", "controller", {{"params", {{"k1", 31}}}});
  std::this_thread::sleep_for(400ms);
  EXPECT_EQ(k.written(), paused_writes + 1) << "a change while paused";
  teacher("main", "resume");
  std::this_thread::sleep_for(1500ms);
  EXPECT_GE(k.written(), paused_writes + 4) << "about every 0.2 s of simulated time while it runs";
}

TEST_F(SessionKeeperTest, ARemovedSessionsRowGoesAndACheckpointUnderWayDoesNotBringItBack) {
  const Created ada = bench_.fork("Ada");
  SessionKeeper& k = keeper(0.1);
  k.checkpoint_all();
  ASSERT_EQ(store_.sessions().size(), 2u);
  bench_.room.remove(Caller::teacher(), ada.id);
  std::this_thread::sleep_for(300ms);  // scans and checkpoints of the main session go on meanwhile
  k.checkpoint_all();
  const auto rows = store_.sessions();
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].id, "main");
}

}  // namespace
}  // namespace psplab::classroom
