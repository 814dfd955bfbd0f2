#include "server/live/loop_group.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "server/live/live_session.hpp"
#include "server/live/loop_clock.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using testing::ok;

/// A session of `group` (paused, speed 1 once resumed).
LiveConfig member_config(LoopGroup& group) {
  LiveConfig c = testing::paused_config();
  c.speed = 1.0;
  c.group = &group;
  return c;
}

std::vector<std::int64_t> stamps(const LiveSession& s) {
  std::vector<StampedSample> out;
  s.copy_since(kMainRobot, 0, out);
  std::vector<std::int64_t> wall;
  for (const StampedSample& x : out) wall.push_back(x.wall_ns);
  return wall;
}

TEST(LoopGroup, SessionsThatStartApartStepInTheSamePasses) {
  LoopGroup group({false, 0, -1, 4});
  LiveSession a(member_config(group)), b(member_config(group));
  a.start();
  ok(a, Resume{});
  std::this_thread::sleep_for(std::chrono::microseconds(2300));  // b's clock starts 2.3 periods later
  b.start();
  ok(b, Resume{});
  ASSERT_TRUE(testing::reaches_step(b, 200));
  ok(a, Pause{});
  ok(b, Pause{});
  EXPECT_EQ(group.member_count(), 2u);
  if (testing::kSanitized) GTEST_SKIP() << "a sanitized step outlasts the merge window";
  const std::vector<std::int64_t> ta = stamps(a), tb = stamps(b);
  // Separate clocks would step b anywhere within a's period; one set of deadlines steps b in the
  // pass that steps a, a few µs after it.
  std::size_t shared = 0;
  for (const std::int64_t t : tb) {
    const auto next_a = std::lower_bound(ta.begin(), ta.end(), t - kMergeWindowNs);
    if (next_a != ta.end() && *next_a <= t) ++shared;
  }
  EXPECT_GE(shared, tb.size() * 9 / 10) << shared << " of " << tb.size() << " steps of b in a pass that stepped a";
}

TEST(LoopGroup, APausedMemberAnswersACommandWhileTheOthersRunOrWhenAllWait) {
  LoopGroup group({false, 0, -1, 2});
  LiveSession running(member_config(group)), paused(member_config(group));
  running.start();
  paused.start();
  EXPECT_EQ(ok(paused, StepN{5}).step, 5) << "every member paused: the group waits for this command";
  ok(running, Resume{});
  EXPECT_EQ(ok(paused, StepN{5}).step, 10) << "answered at the running member's next deadline";
  EXPECT_TRUE(paused.state().paused);
}

TEST(LoopGroup, AnUnlimitedMemberSharesTheThreadWithARealTimeOne) {
  LoopGroup group({false, 0, -1, 2});
  LiveConfig fast = member_config(group);
  fast.speed = kUnlimitedSpeed;
  LiveSession realtime(member_config(group)), unlimited(fast);
  realtime.start();
  unlimited.start();
  const std::int64_t begin = now_ns();
  ok(realtime, Resume{});
  ok(unlimited, Resume{});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ok(unlimited, Pause{});
  ok(realtime, Pause{});
  const double elapsed_periods = static_cast<double>(now_ns() - begin) / 1e6;
  const auto rt_steps = static_cast<double>(realtime.state().step);
  EXPECT_LE(rt_steps, elapsed_periods + 1) << "the real-time member never steps faster than its deadlines";
  if (testing::kSanitized) GTEST_SKIP() << "sanitized steps are too slow for the shares of the thread";
  EXPECT_GT(rt_steps, 0.5 * elapsed_periods) << "the real-time member keeps stepping";
  EXPECT_GT(static_cast<double>(unlimited.state().step), rt_steps) << "the unlimited one steps in every pass's slice";
}

TEST(LoopGroup, SpinsAtMostAQuarterOfThePeriod) {
  static_assert(spin_within(100'000, 1'000'000) == 100'000, "1 kHz: the whole window");
  static_assert(spin_within(100'000, 100'000) == 25'000, "10 kHz: a quarter of the period");
  static_assert(spin_within(100'000, -5) == 0, "a deadline already past: no spin");
  // A member at 10x speed (100 µs periods) with a 100 µs window: without the cap the thread would
  // poll the clock nearly all the time, and a real-time thread beside it on its CPU would not run.
  LoopGroup group({false, 100'000, -1, 1});
  LiveConfig fast = member_config(group);
  fast.speed = 10.0;
  LiveSession session(fast);
  session.start();
  const std::int64_t begin = now_ns();
  ok(session, Resume{});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ok(session, Pause{});
  const double elapsed_s = static_cast<double>(now_ns() - begin) / 1e9;
  EXPECT_GT(session.state().step, 0);
  EXPECT_LT(session.metrics().spin_s, 0.3 * elapsed_s) << "spun " << session.metrics().spin_s << " s of " << elapsed_s;
}

/// A member whose pass outlasts its period: the group's thread is always behind and never sleeps.
class OverloadedMember final : public LoopMember {
 public:
  NextPass pass(std::int64_t, std::int64_t woke_ns, std::int64_t) override {
    while (now_ns() < woke_ns + 200'000) {
    }
    return {NextPass::Kind::at_deadline, woke_ns + 100'000};
  }
  LoopCounters& loop_counters() override { return counters_; }

 private:
  LoopCounters counters_;
};

TEST(LoopGroup, ABehindThreadLetsAnotherRealTimeThreadOnItsCpuRun) {
  const std::vector<int> cpus = allowed_cpus();
  if (cpus.size() < 2) GTEST_SKIP() << "needs a CPU for the test's own thread";
  const int cpu = cpus.back();
  LoopGroup group({true, 100'000, cpu, 1});
  if (!group.realtime_granted()) GTEST_SKIP() << group.setup_message();
  OverloadedMember member;
  group.join(member);
  std::atomic<bool> ran{false};
  std::thread neighbour([&] {  // SCHED_FIFO at the loop's priority first, then onto its CPU
    sched_param param{};
    param.sched_priority = std::max(1, sched_get_priority_max(SCHED_FIFO) / 2);
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    EXPECT_EQ(pin_thread({cpu}), "");
    ran.store(true);  // pin_thread returns once the thread runs on that CPU
  });
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!ran.load() && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const bool ran_beside = ran.load();
  group.leave(member);
  neighbour.join();
  EXPECT_TRUE(ran_beside) << "the neighbour waited 2 s for the loop's CPU";
}

TEST(LoopGroup, MembersLeaveAndJoinWhileOthersRun) {
  LoopGroup group({false, 0, -1, 3});
  LiveSession steady(member_config(group));
  steady.start();
  ok(steady, Resume{});
  for (int k = 0; k < 20; ++k) {
    auto s = std::make_unique<LiveSession>(member_config(group));
    s->start();
    ok(*s, Resume{});
    ASSERT_TRUE(testing::reaches_step(*s, 3)) << "member " << k << " never stepped";
    EXPECT_EQ(group.member_count(), 2u);
    s.reset();  // leaves the group and is freed while the group's thread goes on
  }
  EXPECT_EQ(group.member_count(), 1u);
  const std::int64_t before = steady.state().step;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GT(steady.state().step, before);
}

TEST(LoopGroup, AFullGroupRefusesAnotherSession) {
  LoopGroup group({false, 0, -1, 1});
  LiveSession first(member_config(group)), second(member_config(group));
  first.start();
  EXPECT_THROW(second.start(), std::length_error);
  EXPECT_EQ(second.call(StepN{1}).error.code, ErrorCode::stopped);
  EXPECT_EQ(ok(first, StepN{2}).step, 2);
}

TEST(LoopGroup, ItsThreadsPrioritySpinAndCpuTimeReachEveryMember) {
  LoopGroup group({true, 200'000, -1, 2});
  EXPECT_NE(group.setup_message().find("steps up to 2 sessions"), std::string::npos) << group.setup_message();
  LiveSession a(member_config(group)), b(member_config(group));
  a.start();
  b.start();
  EXPECT_EQ(a.metrics().realtime_priority, group.realtime_granted());
  ok(a, Resume{});
  ok(b, Resume{});
  // A pass that runs late steps several times and spins not at all, so the test waits for the
  // figures rather than for a step count. A sanitized step of two sessions outlasts the period: the
  // loop is never early, so it never spins, and only the CPU time can be checked there.
  const bool spins = !testing::kSanitized;
  const auto reported = [&](const LiveSession& s) {
    return (!spins || s.metrics().spin_s > 0) && s.metrics().cpu_s > 0;
  };
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!(reported(a) && reported(b)) && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ok(a, Pause{});
  ok(b, Pause{});
  for (const LiveSession* s : {&a, &b}) {
    if (spins) {
      EXPECT_GT(s->metrics().spin_s, 0);
    }
    EXPECT_GT(s->metrics().cpu_s, 0) << "set every 1024 passes";
  }
}

}  // namespace
}  // namespace psplab::live
