// The session's past: what it keeps of a run, the steps a branch may start from, and its refusals.
#include "server/live/session_past.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "tests/server/live/past_testing.hpp"

namespace psplab::live {
namespace {

using testing::measured_circle;
using testing::RecordedRun;

TEST(SessionPast, AStepOutsideThePastIsNotFoundAndARunAfterAResetStartsOver) {
  RecordedRun run;
  EXPECT_FALSE(run.past.range().any);
  run.steps(100);
  run.apply(TakeAnchor{});
  run.steps(200);
  const auto code_of = [&](std::int64_t at) {
    try {
      run.past.plan(at);
    } catch (const BranchError& e) {
      EXPECT_NE(std::string(e.what()).find("steps 100 to 300"), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::internal;
  };
  EXPECT_EQ(code_of(99), ErrorCode::not_found);
  EXPECT_EQ(code_of(301), ErrorCode::not_found);
  run.apply(Reset{});
  EXPECT_FALSE(run.past.range().any) << "the steps start over";
}

TEST(SessionPast, ComputeTimesTheRingsLostAreNotGuessed) {
  RecordedRun run(measured_circle(), 1u << 8);
  run.apply(TakeAnchor{});
  run.steps(100);
  run.steps(1000, 5000);  // the ring of 256 runs over unread samples
  try {
    run.past.plan(900);
    FAIL() << "planned across a gap";
  } catch (const BranchError& e) {
    EXPECT_EQ(e.code(), ErrorCode::not_found);
    EXPECT_NE(std::string(e.what()).find("nothing can be replayed yet"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(run.past.range().any) << "no anchor after the gap";
  run.apply(TakeAnchor{});  // at 1100, after the gap
  run.steps(100);
  EXPECT_EQ(run.past.range().first_step, 1100);
  EXPECT_EQ(run.past.plan(1150).anchor->step, 1100);
}

TEST(SessionPast, ComputeTicksGiveBackTheEnginesSecondsBitForBit) {
  for (int k = 0; k < 1000; ++k) {
    const auto begin = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    const auto ticks = compute_ticks(seconds);
    ASSERT_TRUE(ticks) << seconds;
    EXPECT_EQ(compute_seconds(*ticks), seconds);
  }
  EXPECT_FALSE(compute_ticks(1e-10)) << "not a whole tick";
  EXPECT_FALSE(compute_ticks(-1e-9));
  EXPECT_FALSE(compute_ticks(5.0)) << "beyond 32 bits of nanoseconds";
}

}  // namespace
}  // namespace psplab::live
