#include "server/crosscheck/mujoco_model.hpp"

#include <gtest/gtest.h>

namespace psplab {
namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(MujocoModel, TheMjcfFollowsTheRobotParameters) {
  RobotParams p;
  p.carriage_mass = 0.7;
  p.rotor_inertia = 2e-5;
  const RobotModel model(p);
  MjcfOptions o;
  o.constraint_time = 3e-4;
  const std::string xml = robot_mjcf(model, Vec3(0.25, 0.27, 0.22), o);
  EXPECT_EQ(count(xml, "<connect "), 3);
  EXPECT_EQ(count(xml, "type=\"slide\""), 6);  // three carriages, three arm sliders
  EXPECT_EQ(count(xml, "<freejoint"), 1);
  EXPECT_EQ(count(xml, "<motor "), 3);
  EXPECT_NE(xml.find("mass=\"0.69999999999999996\""), std::string::npos) << "carriage mass from the parameters";
  const double k = model.screw_ratio();
  std::ostringstream armature;
  armature.precision(17);
  armature << "armature=\"" << 2e-5 * k * k << "\"";
  EXPECT_NE(xml.find(armature.str()), std::string::npos) << "the rotor reflected onto the carriage";
  EXPECT_NE(xml.find("solref=\"0.00029999999999999997 1\""), std::string::npos);
  EXPECT_NE(xml.find("gravity=\"0 0 -9.8100000000000005\""), std::string::npos);
}

TEST(MujocoModel, AStartOutsideTheWorkspaceIsRefused) {
  EXPECT_THROW(robot_mjcf(RobotModel{}, Vec3(0.05, 0.45, 0.05)), ModelError);
}

}  // namespace
}  // namespace psplab
