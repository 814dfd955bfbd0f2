#include "server/live/history_row.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "server/live/half_float.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using testing::ok;

/// The main robot's samples of a circle with a 40 N push after 0.5 s (torques, rules and errors move).
std::vector<StampedSample> pushed_run(LiveSession& s) {
  s.start();
  ok(s, StepN{500});
  ok(s, testing::command(s, R"({"op": "disturbance", "channel": "tool_force", "profile": "impulse",
                               "force": [40, 0, 0], "duration": 0.02})"));
  ok(s, StepN{1500});
  std::vector<StampedSample> out;
  s.copy_since(kMainRobot, 0, out);
  return out;
}

void expect_half(double back, double x, const char* what, std::int64_t step) {
  EXPECT_LE(std::fabs(back - x), std::max(std::fabs(x) * 0x1p-11, 0x1p-25)) << what << " at step " << step;
}

TEST(HistoryRow, ReadsBackWhatThePlotsAndTheViewDrawWithinItsPrecision) {
  LiveSession s(testing::paused_config());
  const std::vector<StampedSample> run = pushed_run(s);
  ASSERT_EQ(run.size(), 2000u);
  const RobotModel& model = s.robot();
  double largest_error = 0;
  for (const StampedSample& in : run) {
    const Sample& a = in.sample;
    const StampedSample out = decode_row(encode_row(a), a.step, kMainRobot, model, 1e-3);
    const Sample& b = out.sample;
    ASSERT_EQ(b.step, a.step);
    ASSERT_EQ(b.time, a.time) << "step · control period, bit for bit, at step " << a.step;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(b.angle_desired[j], a.angle_desired[j], 2e-5) << "float32 Θ_ref at step " << a.step;
      EXPECT_NEAR(b.angle_actual[j], a.angle_actual[j], 2e-5) << "Θ at step " << a.step;
      EXPECT_NEAR(b.angle_error[j], a.angle_error[j], 1e-7 * std::fabs(a.angle_error[j]) + 1e-30);
      expect_half(b.torque[j], a.torque[j], "τ", a.step);
      expect_half(b.u_fnn[j], a.u_fnn[j], "u_fnn", a.step);
      expect_half(b.u_smc[j], a.u_smc[j], "u_smc", a.step);
      expect_half(b.surface[j], a.surface[j], "s", a.step);
    }
    EXPECT_LT((b.tool_desired - a.tool_desired).norm(), 1e-7) << "by FK of Θ_ref, at step " << a.step;
    EXPECT_LT((b.tool_actual - a.tool_actual).norm(), 1e-7) << "by FK of Θ, at step " << a.step;
    const Vec3 offset = a.tool_actual - a.tool_desired, back = b.tool_actual - b.tool_desired;
    EXPECT_LT((back - offset).norm(), 1e-3 * offset.norm() + 1e-10) << "the error vector keeps its µm, step " << a.step;
    EXPECT_NEAR(b.tool_error, a.tool_error, 1e-7 * a.tool_error);
    EXPECT_EQ(b.rules, a.rules);
    EXPECT_EQ(b.saturated, a.saturated);
    EXPECT_EQ(b.at_stop, a.at_stop);
    EXPECT_EQ(out.robot, kMainRobot);
    largest_error = std::max(largest_error, a.tool_error);
  }
  EXPECT_GT(largest_error, 1e-5) << "the push moved the tool by more than 10 µm";
  EXPECT_GT(run.back().sample.rules[0], 0);
}

TEST(HistoryRow, FlagsAndRulesFitTheirBits) {
  Sample a;
  a.saturated = {true, false, true};
  a.at_stop = {false, true, true};
  a.rules = {0, 200, 300};
  const HistoryRow row = encode_row(a);
  EXPECT_EQ(row.flags, kRowHeld | 0b101 | 0b110 << 3);
  EXPECT_EQ(row.rules[2], 255) << "clamped (r_max is at most 200)";
  const Sample b = decode_row(row, 7, 2, RobotModel(), 1e-3).sample;
  EXPECT_EQ(b.saturated, a.saturated);
  EXPECT_EQ(b.at_stop, a.at_stop);
  EXPECT_EQ(b.rules[1], 200);
  EXPECT_EQ(b.loop_time, 0) << "what the row does not keep reads as 0";
  EXPECT_EQ(b.rate_error, Vec3::Zero());
}

TEST(HistoryRow, ItsFieldsAreTheSampleTablesInItsOrderLessTheUnkept) {
  std::size_t at = 0;
  for (std::string_view f : kHistoryFields) {
    const std::size_t i = sample_field_index(f);
    ASSERT_LT(i, kSampleFieldCount) << f;
    EXPECT_GE(i, at) << f << " in the table's order";
    at = i;
  }
  for (std::string_view unkept : {"edot_1", "edot_2", "edot_3", "disturbances", "loop_time", "compute_time", "wall_ns"})
    EXPECT_EQ(std::find(kHistoryFields.begin(), kHistoryFields.end(), unkept), kHistoryFields.end()) << unkept;
  EXPECT_EQ(kHistoryFields.size() + 7, kSampleFieldCount);
}

}  // namespace
}  // namespace psplab::live
