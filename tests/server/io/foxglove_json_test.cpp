#include "server/io/foxglove_json.hpp"

#include <gtest/gtest.h>

#include "engine/kinematics.hpp"
#include "tests/server/io/sample_testing.hpp"

namespace psplab {
namespace {

using nlohmann::json;

/// A sample at actuator positions `d` [m].
Sample at(const RobotModel& model, const Vec3& d, double time) {
  Sample s;
  s.time = time;
  s.angle_actual = model.screw_ratio() * d;
  s.torque = Vec3(0.1, 0.2, 0.3);
  return s;
}

TEST(FoxgloveJson, TransformsArePlatformToolAndCarriagesByForwardKinematics) {
  const RobotModel model;
  const Vec3 d(0.25, 0.27, 0.22);
  const json tf = tf_message(model, at(model, d, 1.25), "ghost_2/").at("transforms");
  ASSERT_EQ(tf.size(), 5u);
  const PlatformPose pose = forward_kinematics(model, d);
  EXPECT_EQ(tf[0]["parent_frame_id"], "base");
  EXPECT_EQ(tf[0]["child_frame_id"], "ghost_2/platform");
  EXPECT_NEAR(tf[0]["translation"]["z"].get<double>(), pose.centre.z(), 1e-12);
  const Eigen::Quaterniond q(pose.rotation);
  EXPECT_NEAR(tf[0]["rotation"]["w"].get<double>(), q.w(), 1e-12);
  EXPECT_EQ(tf[1]["parent_frame_id"], "ghost_2/platform");
  EXPECT_EQ(tf[1]["translation"]["z"], model.params().tool_offset);
  EXPECT_EQ(tf[3]["child_frame_id"], "ghost_2/carriage_2");
  EXPECT_NEAR(tf[3]["translation"]["z"].get<double>(), 0.27, 1e-12);
  EXPECT_EQ(tf[2]["timestamp"], (json{{"sec", 1}, {"nsec", 250000000}}));
}

TEST(FoxgloveJson, JointsAreTheMotors) {
  const RobotModel model;
  const json j = joints_message(at(model, Vec3(0.25, 0.25, 0.25), 0), Vec3(1, 2, 3));
  EXPECT_EQ(j["name"], (json{"motor_1", "motor_2", "motor_3"}));
  EXPECT_NEAR(j["position"][1].get<double>(), 0.25 * model.screw_ratio(), 1e-12);
  EXPECT_EQ(j["velocity"], (json{1.0, 2.0, 3.0}));
  EXPECT_EQ(j["effort"], (json{0.1, 0.2, 0.3}));
}

TEST(FoxgloveJson, TheSceneHasTheBaseForTheMainRobotOnlyAndThePath) {
  const RobotModel model;
  const std::vector<Vec3> path{Vec3(0, 0, 0.5), Vec3(0.01, 0, 0.5)};
  const json scene = scene_message(model, 0, "", path);
  std::vector<std::string> ids;
  for (const json& e : scene["entities"]) ids.push_back(e["id"]);
  EXPECT_EQ(ids,
            (std::vector<std::string>{"base", "carriage_1", "carriage_2", "carriage_3", "platform", "desired_path"}));
  const json ghost = scene_message(model, 0, "ghost_1/", {})["entities"];
  ASSERT_EQ(ghost.size(), 4u);
  EXPECT_EQ(ghost[3]["frame_id"], "ghost_1/platform");
  EXPECT_TRUE(ghost[3]["frame_locked"]);
  const json& rail = scene["entities"][0]["cylinders"][0];
  EXPECT_NEAR(rail["size"]["z"].get<double>(), model.params().stroke_max - model.params().stroke_min, 1e-12);
}

TEST(FoxgloveJson, TheSampleSchemaAndMessageFollowTheTable) {
  const std::vector<std::string_view> fields{"step", "tau_2", "saturated"};
  const json schema = sample_schema(fields);
  EXPECT_EQ(schema["title"], "psplab.Sample");
  EXPECT_EQ(schema["properties"]["tau_2"]["type"], "number");
  EXPECT_EQ(schema["properties"]["tau_2"]["description"], "commanded motor torque (saturated), joint 2 [N·m]");
  EXPECT_EQ(schema["properties"]["saturated"]["type"], "integer");
  const json m = sample_message(testing::distinct_sample(), fields);
  EXPECT_EQ(m.size(), 3u);
  EXPECT_EQ(m["step"], 7);
  EXPECT_EQ(m["saturated"], 5);
  EXPECT_TRUE(m["saturated"].is_number_integer());
}

TEST(FoxgloveJson, LogTimesAreSimulatedNanoseconds) {
  EXPECT_EQ(log_time_ns(1.5), 1'500'000'000u);
  EXPECT_EQ(log_time_ns(-1), 0u);
  const json log = log_message(2.000000001, 4, "fault", "stopped");
  EXPECT_EQ(log["timestamp"], (json{{"sec", 2}, {"nsec", 1}}));
  EXPECT_EQ(log["level"], 4);
  EXPECT_EQ(log["message"], "stopped");
}

}  // namespace
}  // namespace psplab
