#include "server/io/disturbance_json.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

TEST(DisturbanceJson, IsWrittenAsWhatParsesBackToTheSameDisturbance) {
  Disturbance wrench{.channel = DisturbanceChannel::platform_wrench,
                     .profile = DisturbanceProfile::step,
                     .duration = std::numeric_limits<double>::infinity(),
                     .force = Vec3(1, -2, 3),
                     .moment = Vec3(0.1, 0, -0.2)};
  Disturbance torque{.channel = DisturbanceChannel::motor_torque,
                     .profile = DisturbanceProfile::sine,
                     .duration = 2.5,
                     .force = Vec3(0.01, 0, 0),
                     .frequency = 3.5};
  Disturbance push{.channel = DisturbanceChannel::tool_force,
                   .profile = DisturbanceProfile::impulse,
                   .duration = 0.02,
                   .force = Vec3(0, 5, 0)};
  for (const Disturbance& d : {wrench, torque, push}) {
    const json written = disturbance_to_json(d);
    SCOPED_TRACE(written.dump());
    const Disturbance back = parse_disturbance(json::parse(written.dump()), "disturbance", 0.0);
    EXPECT_EQ(disturbance_to_json(back), written);
    EXPECT_EQ(back.duration, d.duration);
  }
  EXPECT_FALSE(disturbance_to_json(wrench).contains("duration")) << "endless: the parser's default";
  EXPECT_TRUE(disturbance_to_json(torque).contains("torque"));
  EXPECT_FALSE(disturbance_to_json(push).contains("moment"));
}

}  // namespace
}  // namespace psplab
