#include "server/io/robot_json.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

TEST(RobotJson, OverridesApplyAndRoundTrip) {
  const RobotModel m = robot_from_json({{"payload_mass", 1.25}, {"platform_inertia", {0.03, 0.03, 0.05}}}, "robot");
  EXPECT_EQ(m.params().payload_mass, 1.25);
  EXPECT_EQ(m.params().platform_inertia, Vec3(0.03, 0.03, 0.05));
  const json all = robot_to_json(m.params());
  EXPECT_EQ(all["payload_mass"], 1.25);
  EXPECT_EQ(all.size(), 22u);  // every RobotParams field
  const RobotParams back = apply_robot_overrides(RobotParams{}, all, "robot");
  EXPECT_EQ(back.payload_mass, 1.25);
  EXPECT_EQ(back.screw_lead, m.params().screw_lead);
}

TEST(RobotJson, ErrorsNameTheFieldUnderThePath) {
  auto field_of = [](const json& j) {
    try {
      robot_from_json(j, "robot");
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(field_of({{"carriage_mass", -1}}), "robot.carriage_mass");
  EXPECT_EQ(field_of({{"stroke_min", 0.5}}), "robot.stroke_min");
  EXPECT_EQ(field_of({{"wheels", 4}}), "robot.wheels");
  EXPECT_EQ(field_of({{"gravity", "down"}}), "robot.gravity");
  EXPECT_EQ(field_of(json::array()), "robot");
}

}  // namespace
}  // namespace psplab
