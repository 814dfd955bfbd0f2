#include "engine/kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

namespace psplab {
namespace {

constexpr double kDeg = kPi / 180.0;

/// Random platform poses (z, tilt ≤ 25°, azimuth) whose actuator positions are reachable.
struct PoseSampler {
  const RobotModel& model;
  std::mt19937_64 rng{42};
  struct Sample {
    double z, tilt, azimuth;
    Vec3 d;
  };
  Sample next() {
    std::uniform_real_distribution<double> z(0.15, 0.35), tilt(0.0, 25.0 * kDeg), az(-kPi, kPi);
    for (;;) {
      Sample s{z(rng), tilt(rng), az(rng), {}};
      s.d = platform_inverse_kinematics(model, s.z, s.tilt, s.azimuth);
      if (check_workspace(model, s.d, forward_kinematics(model, s.d)) == Reach::ok) return s;
    }
  }
};

Vec3 vee(const Mat3& m) { return Vec3(m(2, 1), m(0, 2), m(1, 0)); }

/// Angular velocity from two nearby rotations: R(+h)·R(−h)ᵀ ≈ I + 2h[ω]×.
Vec3 angular_rate(const Mat3& plus, const Mat3& minus, double h) {
  const Mat3 dr = plus * minus.transpose();
  return vee(dr - dr.transpose()) / (4.0 * h);
}

void expect_close(const Vec3& a, const Vec3& b, double rel, const char* what) {
  const double scale = std::max(1.0, b.norm());
  EXPECT_LE((a - b).norm(), rel * scale) << what << "\n a = " << a.transpose() << "\n b = " << b.transpose();
}

TEST(Kinematics, HomePoseIsLevelAndCentred) {
  const RobotModel model;
  const PlatformPose pose = forward_kinematics(model, Vec3::Constant(0.25));
  EXPECT_NEAR(pose.tilt(), 0.0, 1e-15);
  EXPECT_LE((pose.centre - Vec3(0, 0, 0.25)).norm(), 1e-15);
  EXPECT_LE((pose.tool - Vec3(0, 0, 0.40)).norm(), 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(pose.slide[i], 0.20, 1e-15);
}

TEST(Kinematics, ForwardInverseRoundTripOver1000Poses) {
  const RobotModel model;
  PoseSampler sampler{model};
  for (int k = 0; k < 1000; ++k) {
    const auto s = sampler.next();
    const PlatformPose pose = forward_kinematics(model, s.d);
    ASSERT_NEAR(pose.centre.z(), s.z, 1e-12) << "pose " << k;
    ASSERT_NEAR(pose.tilt(), s.tilt, 1e-12) << "pose " << k;
    const Vec3 n_expected(std::sin(s.tilt) * std::cos(s.azimuth), std::sin(s.tilt) * std::sin(s.azimuth),
                          std::cos(s.tilt));
    ASSERT_LE((pose.normal - n_expected).norm(), 1e-12) << "pose " << k;
    // and back: the platform IK of the FK pose gives the same d.
    const Vec3 d_back = platform_inverse_kinematics(model, pose.centre.z(), pose.tilt(), pose.azimuth());
    ASSERT_LE((d_back - s.d).norm(), 1e-12) << "pose " << k;
  }
}

TEST(Kinematics, ToolIkInvertsForwardKinematicsOver1000Poses) {
  const RobotModel model;
  PoseSampler sampler{model};
  for (int k = 0; k < 1000; ++k) {
    const auto s = sampler.next();
    const Vec3 tool = forward_kinematics(model, s.d).tool;
    const ToolIkResult r = tool_inverse_kinematics(model, tool, Vec3::Constant(model.params().home));
    ASSERT_EQ(r.status, Reach::ok) << "pose " << k << ": " << to_string(r.status);
    ASSERT_LE((r.d - s.d).norm(), 1e-12) << "pose " << k;
    ASSERT_LE((forward_kinematics(model, r.d).tool - tool).norm(), 1e-12);
  }
}

TEST(Kinematics, ToolIkConvergesInFewIterationsFromANearStart) {
  const RobotModel model;
  const Vec3 d(0.25, 0.27, 0.22);
  const Vec3 tool = forward_kinematics(model, d).tool;
  const ToolIkResult r = tool_inverse_kinematics(model, tool, d + Vec3(1e-4, -2e-4, 1e-4));
  EXPECT_EQ(r.status, Reach::ok);
  EXPECT_LE(r.iterations, 4);
}

TEST(Kinematics, LegConstraintsHoldAndTorsionIsZero) {
  const RobotModel model;
  PoseSampler sampler{model};
  for (int k = 0; k < 200; ++k) {
    const PlatformPose pose = forward_kinematics(model, sampler.next().d);
    for (int i = 0; i < 3; ++i) {
      const Vec3 on_arm = pose.centre + pose.slide[i] * pose.rotation * model.arm_dir(i);
      ASSERT_LE((on_arm - pose.joint[i]).norm(), 1e-12) << "leg " << i << " pose " << k;
    }
    const Mat3& R = pose.rotation;
    EXPECT_LE((R.transpose() * R - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    // R = Rz(a)Ry(θ)Rz(b): torsion a + b = atan2(R10 − R01, R00 + R11).
    EXPECT_NEAR(std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1)), 0.0, 1e-12);
  }
}

TEST(Kinematics, ParasiticMotionDoesNotDependOnHeightOrArmLength) {
  RobotParams longer;
  longer.arm_length = 0.4;
  const RobotModel a, b(longer);
  for (double z : {0.2, 0.3}) {
    const Vec3 da = platform_inverse_kinematics(a, z, 20 * kDeg, 0.7);
    const Vec3 db = platform_inverse_kinematics(b, 0.25, 20 * kDeg, 0.7);
    const Vec3 pa = forward_kinematics(a, da).centre, pb = forward_kinematics(b, db).centre;
    EXPECT_NEAR(pa.x(), pb.x(), 1e-13);
    EXPECT_NEAR(pa.y(), pb.y(), 1e-13);
  }
}

TEST(Kinematics, RotatedLegLayoutRoundTrips) {
  RobotParams p;
  p.leg_angle_offset = 0.4;
  const RobotModel model(p);
  const Vec3 d = platform_inverse_kinematics(model, 0.27, 18 * kDeg, -2.1);
  const PlatformPose pose = forward_kinematics(model, d);
  EXPECT_NEAR(pose.tilt(), 18 * kDeg, 1e-12);
  EXPECT_NEAR(pose.azimuth(), -2.1, 1e-12);
  EXPECT_NEAR(pose.centre.z(), 0.27, 1e-12);
}

class JacobianTest : public ::testing::Test {
 protected:
  const RobotModel model;
  const double h = 1e-6;
};

TEST_F(JacobianTest, JacobiansMatchCentralDifferences) {
  PoseSampler sampler{model};
  for (int k = 0; k < 50; ++k) {
    const Vec3 d = sampler.next().d;
    const Jacobians jac = jacobians(model, forward_kinematics(model, d));
    for (int j = 0; j < 3; ++j) {
      const Vec3 step = h * Vec3::Unit(j);
      const PlatformPose plus = forward_kinematics(model, d + step), minus = forward_kinematics(model, d - step);
      expect_close(jac.centre.col(j), (plus.centre - minus.centre) / (2 * h), 1e-6, "J_P");
      expect_close(jac.tool.col(j), (plus.tool - minus.tool) / (2 * h), 1e-6, "J_t");
      expect_close(jac.angular.col(j), angular_rate(plus.rotation, minus.rotation, h), 1e-6, "J_w");
    }
  }
}

TEST_F(JacobianTest, VelocityProductMatchesCentralDifferences) {
  PoseSampler sampler{model};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> rate(-0.2, 0.2);
  for (int k = 0; k < 50; ++k) {
    const Vec3 d = sampler.next().d;
    const Vec3 dd(rate(rng), rate(rng), rate(rng));
    const PlatformPose pose = forward_kinematics(model, d);
    const Jacobians jac = jacobians(model, pose);
    const AccelerationBias bias = acceleration_bias(model, pose, jac, dd);
    const Jacobians plus = jacobians(model, forward_kinematics(model, d + h * dd));
    const Jacobians minus = jacobians(model, forward_kinematics(model, d - h * dd));
    expect_close(bias.centre, (plus.centre - minus.centre) * dd / (2 * h), 1e-6, "J̇_P ḋ");
    expect_close(bias.angular, (plus.angular - minus.angular) * dd / (2 * h), 1e-6, "J̇_ω ḋ");
    expect_close(bias.tool, (plus.tool - minus.tool) * dd / (2 * h), 1e-6, "J̇_t ḋ");
    expect_close(bias.omega, jac.angular * dd, 1e-15, "ω");
  }
}

TEST(Kinematics, UnreachableTargetsAreReportedNotSolved) {
  const RobotModel model;
  const Vec3 home = Vec3::Constant(0.25);
  EXPECT_EQ(tool_inverse_kinematics(model, Vec3(0, 0, 0.70), home).status, Reach::stroke);
  // Far sideways: needs a tilt beyond 30°.
  const ToolIkResult side = tool_inverse_kinematics(model, Vec3(0.12, 0.0, 0.38), home);
  EXPECT_NE(side.status, Reach::ok);
  // Far sideways Newton alone loses its basin; the walk names the limit it runs into.
  EXPECT_EQ(tool_inverse_kinematics(model, Vec3(0.15, 0.0, 0.40), home).status, Reach::tilt);
  const ToolIkResult nan = tool_inverse_kinematics(model, Vec3(std::nan(""), 0, 0.4), home);
  EXPECT_EQ(nan.status, Reach::not_converged);
}

TEST(Kinematics, WorkspaceCheckNamesTheFirstLimit) {
  const RobotModel model;
  const Vec3 low(0.04, 0.25, 0.25);
  EXPECT_EQ(check_workspace(model, low, forward_kinematics(model, low)), Reach::stroke);
  const Vec3 steep = platform_inverse_kinematics(model, 0.25, 32 * kDeg, 0.3);
  EXPECT_EQ(check_workspace(model, steep, forward_kinematics(model, steep)), Reach::tilt);
  EXPECT_STREQ(to_string(Reach::slide), "arm slide out of range");
}

}  // namespace
}  // namespace psplab
