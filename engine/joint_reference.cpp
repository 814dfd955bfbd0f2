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
  const PlatformPose pose = forward_kinematics(*model_, d);
  last_.position = d;
  last_.angle = model_->screw_ratio() * d;
  last_.tool = {pose.tool, Vec3::Zero(), Vec3::Zero()};  // at rest
  start_from(pose);
}

void ReferenceGenerator::restore(const JointReference& last, bool ok) {
  last_ = last;
  ok_ = ok;
  start_from(forward_kinematics(*model_, last_.position));  // what update() kept: the same bits
}

void ReferenceGenerator::start_from(const PlatformPose& pose) {
  keep(pose, platform_jacobians(*model_, pose).tool.inverse());
}

void ReferenceGenerator::keep(const PlatformPose& pose, const Mat3& inverse_local_tool_jacobian) {
  tool_at_last_ = pose.tool;
  inverse_tool_jacobian_.noalias() = inverse_local_tool_jacobian * pose.rotation.transpose();
}

const JointReference& ReferenceGenerator::update(const ToolSample& tool) {
  // Newton's first step from the last solution needs no kinematics: its tool point and Jacobian are kept.
  const Vec3 start = last_.position - inverse_tool_jacobian_ * (tool_at_last_ - tool.position);
  ToolIkResult ik = tool_inverse_kinematics(*model_, tool.position, start);
  if (ik.status != Reach::ok) ik = tool_inverse_kinematics(*model_, tool.position, last_.position);  // as before
  if (ik.status != Reach::ok) {
    ok_ = false;
    last_.velocity.setZero();
    last_.acceleration.setZero();
    last_.rate.setZero();
    last_.angular_acceleration.setZero();
    return last_;
  }
  // In the platform frame: J_t = R·J_t' and J̇_t·ḋ = R·(J̇_t·ḋ)', so ḋ = J_t'⁻¹·Rᵀ·v and
  // d̈ = J_t'⁻¹·(Rᵀ·a − (J̇_t·ḋ)').
  const PlatformPose& pose = ik.pose;
  const PlatformJacobians jac = platform_jacobians(*model_, pose);
  const Mat3 inverse_local = jac.tool.inverse();
  const Mat3 rt = pose.rotation.transpose();
  const double k = model_->screw_ratio();
  last_.tool = tool;
  last_.position = ik.d;
  last_.velocity = inverse_local * (rt * tool.velocity);
  const Vec3 bias = platform_acceleration_bias(*model_, pose, jac, last_.velocity).tool;
  last_.acceleration = inverse_local * (rt * tool.acceleration - bias);
  last_.angle = k * last_.position;
  last_.rate = k * last_.velocity;
  last_.angular_acceleration = k * last_.acceleration;
  keep(pose, inverse_local);
  return last_;
}

}  // namespace psplab
