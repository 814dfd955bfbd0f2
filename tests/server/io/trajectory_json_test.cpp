#include "server/io/trajectory_json.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <stdexcept>

#include "engine/trajectory_blend.hpp"
#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

/// Every kind with none of its parameters at the default, bare and in a ramp-in.
std::vector<std::shared_ptr<const Trajectory>> every_kind() {
  CircleParams circle{
      .centre = Vec3(0.01, -0.005, 0.39), .radius = 0.025, .period = 3.3, .phase = 0.4, .clockwise = true};
  HelixParams helix{.centre_xy = {0.002, -0.001},
                    .radius = 0.02,
                    .period = 2.5,
                    .phase = -1.0,
                    .clockwise = true,
                    .z_start = 0.37,
                    .rise = 0.03,
                    .turns = 2.0,
                    .after = HelixEnd::kHold,
                    .turn_time = 0.7};
  WaypointsParams waypoints{.start = Vec3(0, 0, 0.39),
                            .points = {{Vec3(0.01, 0, 0.39), 0.7, 0.1}, {Vec3(0.01, 0.02, 0.4), 1.3, 0.0}}};
  FigureEightParams eight{.centre = Vec3(0, 0.01, 0.41), .x_amplitude = 0.02, .y_amplitude = 0.01, .period = 5.0};
  std::vector<std::shared_ptr<const Trajectory>> kinds{
      std::make_shared<const Circle>(circle), std::make_shared<const Helix>(helix),
      std::make_shared<const Point>(PointParams{Vec3(0.01, 0.0, 0.38)}), std::make_shared<const Waypoints>(waypoints),
      std::make_shared<const FigureEight>(eight)};
  for (std::size_t k = 0, bare = kinds.size(); k < bare; ++k)
    kinds.push_back(std::make_shared<const RampIn>(kinds[k]->clone(), 0.3 + 0.1 * static_cast<double>(k)));
  return kinds;
}

void expect_same_bits(const Vec3& a, const Vec3& b) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i]));
}

TEST(TrajectoryJson, EveryKindIsWrittenAsWhatParsesBackToTheSameTrajectory) {
  for (const auto& trajectory : every_kind()) {
    const json written = trajectory_to_json(*trajectory);
    SCOPED_TRACE(written.dump());
    const auto back = parse_trajectory(json::parse(written.dump()), "trajectory");
    EXPECT_EQ(trajectory_to_json(*back), written);
    EXPECT_EQ(back->kind(), trajectory->kind());
    for (const double t : {0.0, 0.137, 1.0, 2.71, 9.5}) {
      const ToolSample a = trajectory->sample(t), b = back->sample(t);
      expect_same_bits(a.position, b.position);
      expect_same_bits(a.velocity, b.velocity);
      expect_same_bits(a.acceleration, b.acceleration);
    }
  }
}

TEST(TrajectoryJson, ABlendIsNoTrajectoryObject) {
  const Transition blend(std::make_shared<const Circle>(), 1.0, std::make_shared<const Point>(), 0.5);
  EXPECT_THROW(trajectory_to_json(blend), std::invalid_argument);
  const RampIn ramped_blend(blend.clone(), 0.5);
  EXPECT_THROW(trajectory_to_json(ramped_blend), std::invalid_argument);
}

}  // namespace
}  // namespace psplab
