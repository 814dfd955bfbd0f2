#include "engine/joint_reference.hpp"

#include <algorithm>
#include <cmath>

namespace psplab {

std::optional<Unreachable> find_unreachable(const RobotModel& model, const Trajectory& trajectory, double step) {
  const double end = trajectory.coverage_time();
  // Long trajectories (a helix of 1000 slow turns covers 2·10⁶ h) are sampled more coarsely, so
  // that one check (a scenario, a PUT /trajectory) stays bounded: kMaxReachSamples IK solves.
  step = std::max(step, end / static_cast<double>(kMaxReachSamples));
  const auto count = static_cast<long>(std::ceil(end / step));
  Vec3 start = Vec3::Constant(model.params().home);
  for (long k = 0; k <= count; ++k) {
    const double t = std::min(end, static_cast<double>(k) * step);
    const Vec3 p = trajectory.sample(t).position;
    const ToolIkResult ik = tool_inverse_kinematics(model, p, start);
    if (ik.status != Reach::ok) return Unreachable{t, p, ik.status};
    start = ik.d;
  }
  return std::nullopt;
}

ReferenceGenerator::ReferenceGenerator(const RobotModel& model) : model_(&model) {
  seed(Vec3::Constant(model.params().home));
}

void ReferenceGenerator::seed(const Vec3& d) {
  last_.position = d;
  last_.angle = model_->screw_ratio() * d;
  last_.tool = {forward_kinematics(*model_, d).tool, Vec3::Zero(), Vec3::Zero()};  // at rest
}

const JointReference& ReferenceGenerator::update(const ToolSample& tool) {
  const ToolIkResult ik = tool_inverse_kinematics(*model_, tool.position, last_.position);
  if (ik.status != Reach::ok) {
    ok_ = false;
    last_.velocity.setZero();
    last_.acceleration.setZero();
    last_.rate.setZero();
    last_.angular_acceleration.setZero();
    return last_;
  }
  const PlatformPose& pose = ik.pose;
  const Jacobians jac = jacobians(*model_, pose);
  const auto lu = jac.tool.partialPivLu();
  const double k = model_->screw_ratio();
  last_.tool = tool;
  last_.position = ik.d;
  last_.velocity = lu.solve(tool.velocity);
  const Vec3 bias = acceleration_bias(*model_, pose, jac, last_.velocity).tool;
  last_.acceleration = lu.solve(tool.acceleration - bias);
  last_.angle = k * last_.position;
  last_.rate = k * last_.velocity;
  last_.angular_acceleration = k * last_.acceleration;
  return last_;
}

}  // namespace psplab
