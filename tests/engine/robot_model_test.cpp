#include "engine/robot_model.hpp"

#include <gtest/gtest.h>

namespace psplab {
namespace {

TEST(RobotModel, DefaultsAreValid) {
  const RobotModel model;
  EXPECT_DOUBLE_EQ(model.params().base_radius, 0.20);
  EXPECT_NEAR(model.screw_ratio(), 2.0 * kPi / 0.01, 1e-12);
  EXPECT_NEAR(model.base_point(1).x(), 0.20 * std::cos(2.0 * kPi / 3.0), 1e-15);
}

TEST(RobotModel, ParamsCompareEveryField) {
  RobotParams other;
  EXPECT_EQ(other, RobotParams{});
  other.platform_inertia.z() = 0.05;
  EXPECT_NE(other, RobotParams{});
}

TEST(RobotModel, RejectsBadParametersNamingTheField) {
  RobotParams p;
  p.platform_mass = -1.0;
  try {
    RobotModel m(p);
    FAIL() << "negative mass accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "platform_mass");
    EXPECT_NE(std::string(e.what()).find("> 0"), std::string::npos);
  }
  p = {};
  p.stroke_min = 0.5;
  EXPECT_THROW(RobotModel{p}, ModelError);
  p = {};
  p.screw_lead = std::nan("");
  EXPECT_THROW(RobotModel{p}, ModelError);
  p = {};
  p.home = 0.9;
  EXPECT_THROW(RobotModel{p}, ModelError);
}

}  // namespace
}  // namespace psplab
