#include "engine/joint_reference.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

namespace psplab {
namespace {

TEST(JointReference, PositionsRatesAndAccelerationsAreConsistent) {
  const RobotModel model;
  const FigureEight eight;
  ReferenceGenerator gen(model);
  const double h = 1e-5;
  for (double t = 0.1; t < 6.0; t += 0.37) {
    ReferenceGenerator at_minus(model), at_plus(model);
    const JointReference& ref = gen.update(eight.sample(t));
    ASSERT_TRUE(gen.ok());
    EXPECT_LE((forward_kinematics(model, ref.position).tool - eight.sample(t).position).norm(), 1e-12);
    at_minus.seed(ref.position);
    at_plus.seed(ref.position);
    const JointReference minus = at_minus.update(eight.sample(t - h));
    const JointReference plus = at_plus.update(eight.sample(t + h));
    EXPECT_LE((ref.velocity - (plus.position - minus.position) / (2 * h)).norm(), 1e-6);
    EXPECT_LE((ref.acceleration - (plus.velocity - minus.velocity) / (2 * h)).norm(), 1e-5);
    EXPECT_LE((ref.angle - model.screw_ratio() * ref.position).norm(), 1e-12);
  }
}

TEST(JointReference, AGeneratorThatHasNotUpdatedHoldsTheHomePoseAtRest) {
  // a checkpoint of a session that has not stepped writes this reference: every number finite
  const RobotModel model;
  const ReferenceGenerator generator(model);
  const JointReference& r = generator.last();
  EXPECT_TRUE(r.tool.position.allFinite());
  EXPECT_EQ(r.tool.velocity, Vec3::Zero());
  EXPECT_EQ(r.tool.acceleration, Vec3::Zero());
  EXPECT_EQ(r.velocity, Vec3::Zero());
  EXPECT_EQ(r.acceleration, Vec3::Zero());
}

TEST(JointReference, ARestoredGeneratorContinuesFromTheSameNewtonStart) {
  const RobotModel model;
  const Circle circle;
  ReferenceGenerator original(model), restored(model);
  for (int k = 0; k < 10; ++k) original.update(circle.sample(0.01 * k));
  restored.restore(original.last(), original.ok());
  for (int k = 10; k < 20; ++k) {
    const JointReference a = original.update(circle.sample(0.01 * k));
    const JointReference b = restored.update(circle.sample(0.01 * k));
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.position[i]), std::bit_cast<std::uint64_t>(b.position[i]));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.acceleration[i]), std::bit_cast<std::uint64_t>(b.acceleration[i]));
    }
  }
}

TEST(JointReference, NewtonStartedWithTheKeptJacobianFindsTheSameReference) {
  // Each update's first Newton step uses the Jacobian kept from the last solution; the result is the
  // IK solution from the last one, and the rates follow from the Jacobian at the new solution.
  const RobotModel model;
  const FigureEight eight;
  ReferenceGenerator gen(model);
  Vec3 last = gen.last().position;
  for (int k = 0; k < 2000; ++k) {
    const ToolSample target = eight.sample(1e-3 * k);
    const JointReference& ref = gen.update(target);
    ASSERT_TRUE(gen.ok());
    const ToolIkResult ik = tool_inverse_kinematics(model, target.position, last);
    ASSERT_EQ(ik.status, Reach::ok);
    ASSERT_LE((ref.position - ik.d).lpNorm<Eigen::Infinity>(), 1e-14) << "step " << k;
    const Jacobians jac = jacobians(model, ik.pose);
    ASSERT_LE((jac.tool * ref.velocity - target.velocity).norm(), 1e-12 * (1.0 + target.velocity.norm()));
    const Vec3 bias = acceleration_bias(model, ik.pose, jac, ref.velocity).tool;
    ASSERT_LE((jac.tool * ref.acceleration + bias - target.acceleration).norm(),
              1e-11 * (1.0 + target.acceleration.norm()));
    last = ref.position;
  }
}

TEST(JointReference, FindsTheFirstUnreachableSample) {
  const RobotModel model;
  EXPECT_FALSE(find_unreachable(model, Circle{}).has_value());
  WaypointsParams p;
  p.start = Vec3(0, 0, 0.40);
  p.points = {{Vec3(0, 0, 0.70), 1.0, 0.0}};  // rises above the stroke on the way
  const auto bad = find_unreachable(model, Waypoints(p));
  ASSERT_TRUE(bad.has_value());
  EXPECT_GT(bad->time, 0.0);
  EXPECT_LT(bad->time, 1.0);
  EXPECT_EQ(bad->reason, Reach::stroke);
  EXPECT_GT(bad->point.z(), 0.5);
}

/// The circle, counting how often it is sampled, with a coverage time of `cover` seconds.
class CountedCircle final : public Trajectory {
 public:
  explicit CountedCircle(double cover) : cover_(cover) {}
  std::string_view kind() const override { return "circle"; }
  ToolSample sample(double t) const override {
    ++samples;
    return circle_.sample(t);
  }
  double coverage_time() const override { return cover_; }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<CountedCircle>(cover_); }
  mutable long samples = 0;

 private:
  Circle circle_;
  double cover_;
};

TEST(JointReference, ReachabilityOfAVeryLongTrajectoryTakesBoundedSamples) {
  // Found by the fuzz target: a helix of 1000 turns of 3600 s had 7.2e9 samples to check, which
  // hung `psplab run` and a server's PUT /trajectory.
  const RobotModel model;
  CountedCircle long_one(7.2e6), short_one(4.0);
  EXPECT_FALSE(find_unreachable(model, long_one).has_value());
  EXPECT_LE(long_one.samples, kMaxReachSamples + 1);
  EXPECT_FALSE(find_unreachable(model, short_one).has_value());
  EXPECT_EQ(short_one.samples, 4001);  // short trajectories keep the 1 ms step
}

}  // namespace
}  // namespace psplab
