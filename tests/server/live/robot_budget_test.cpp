#include "server/live/robot_budget.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "server/batch/scenario_run.hpp"
#include "server/io/scenario.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

TEST(RobotBudget, RobotsFitHalfThePeriod) {
  EXPECT_EQ(robots_within(1e-3, 4e-6), 125u);
  EXPECT_EQ(robots_within(1e-3, 1e-6), 500u);
  EXPECT_EQ(robots_within(1e-3, 2e-3), 1u) << "at least the main robot";
  EXPECT_EQ(robots_within(1e-3, 0), 1u) << "no measurement: nothing to promise";
  EXPECT_EQ(robots_within(1e-3, std::nan("")), 1u);
}

TEST(RobotBudget, TheMeasuredCostIsAPeriodsCpuTimeAndLeavesTheSimulationAlone) {
  const Scenario scenario = parse_scenario(
      nlohmann::json::parse(R"({"duration": 1, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"}})"),
      ".");
  const Simulation sim = make_simulation(scenario);
  const double cost = measure_step_cost(sim, 3, 200, 100);
  EXPECT_GT(cost, 1e-8);
  // a sanitized step takes many times as long (about 1.4 ms under ASan), the optimised one a few µs
  EXPECT_LT(cost, testing::kSanitized ? 1e-2 : 1e-3);
  EXPECT_EQ(sim.steps(), 0) << "a copy was stepped";
}

TEST(SessionBudget, AHundredStudentsPerCoreWithinHalfTheMemoryAndTheRobots) {
  constexpr std::uint64_t kGiB = 1ull << 30;
  EXPECT_EQ(sessions_within(2, 24 * kGiB, 250), 200u) << "this machine: the cores decide";
  EXPECT_EQ(sessions_within(8, 24 * kGiB, 250), 249u) << "the robots decide: one is the teacher's";
  EXPECT_EQ(sessions_within(4, 2 * kGiB, 10'000), 64u) << "half of a 2 GiB container at 16 MiB";
  EXPECT_EQ(sessions_within(0, 24 * kGiB, 250), 100u) << "an unknown core count counts as one";
  EXPECT_EQ(sessions_within(2, 0, 250), 1u);
  EXPECT_EQ(sessions_within(2, 24 * kGiB, 1), 1u);
}

}  // namespace
}  // namespace psplab::live
