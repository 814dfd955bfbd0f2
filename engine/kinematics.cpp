#include "engine/kinematics.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace psplab {
namespace {

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Rotation that turns e_z onto unit n about the axis e_z × n (zero torsion): Rodrigues'
/// formula R = I + [k]× + [k]×² / (1 + n_z) with k = e_z × n, smooth through θ = 0.
Mat3 tilt_rotation(const Vec3& n) {
  const Mat3 k = skew(Vec3(-n.y(), n.x(), 0.0));
  return Mat3::Identity() + k + k * k / (1.0 + n.z());
}

}  // namespace

const char* to_string(Reach r) {
  switch (r) {
    case Reach::ok: return "ok";
    case Reach::stroke: return "actuator stroke exceeded";
    case Reach::slide: return "arm slide out of range";
    case Reach::tilt: return "platform tilt limit exceeded";
    case Reach::not_converged: return "inverse kinematics did not converge";
  }
  return "unknown";
}

PlatformPose forward_kinematics(const RobotModel& model, const Vec3& d) {
  const RobotParams& p = model.params();
  PlatformPose pose;
  for (int i = 0; i < 3; ++i) pose.joint[i] = model.base_point(i) + Vec3(0, 0, d[i]);

  // Platform normal: unit normal of the plane through the three joint centres.
  const Vec3 n = (pose.joint[1] - pose.joint[0]).cross(pose.joint[2] - pose.joint[0]).normalized();
  pose.normal = n;
  pose.tilt = std::atan2(std::hypot(n.x(), n.y()), n.z());
  pose.azimuth = (n.x() == 0.0 && n.y() == 0.0) ? 0.0 : std::atan2(n.y(), n.x());
  pose.rotation = tilt_rotation(n);

  // P: common point of the lines S_i + λ w_i (least squares over the three, exact when concurrent).
  Mat3 A = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    pose.arm[i] = pose.rotation * model.arm_dir(i);
    const Mat3 proj = Mat3::Identity() - pose.arm[i] * pose.arm[i].transpose();
    A += proj;
    b += proj * pose.joint[i];
  }
  pose.centre = A.llt().solve(b);
  for (int i = 0; i < 3; ++i) pose.slide[i] = pose.arm[i].dot(pose.joint[i] - pose.centre);
  pose.tool = pose.centre + p.tool_offset * n;
  return pose;
}

Vec3 platform_inverse_kinematics(const RobotModel& model, double z, double tilt, double azimuth) {
  const RobotParams& p = model.params();
  // Parasitic motion of P in the frame turned by φ; the 3φ terms are measured from leg 1.
  const double k = p.base_radius * (1.0 - std::cos(tilt)) / 2.0;
  const double three_phi = 3.0 * (azimuth - p.leg_angle_offset);
  const double xr = -k * std::cos(three_phi);
  const double yr = k * std::sin(three_phi) / std::cos(tilt);
  const double c = std::cos(azimuth), s = std::sin(azimuth);
  const double x = c * xr - s * yr;
  const double y = s * xr + c * yr;
  const double t = std::tan(tilt);
  Vec3 d;
  for (int i = 0; i < 3; ++i) {
    const Vec3& B = model.base_point(i);
    d[i] = z - t * (c * (B.x() - x) + s * (B.y() - y));
  }
  return d;
}

Reach check_workspace(const RobotModel& model, const Vec3& d, const PlatformPose& pose) {
  const RobotParams& p = model.params();
  for (int i = 0; i < 3; ++i)
    if (!(d[i] >= p.stroke_min && d[i] <= p.stroke_max)) return Reach::stroke;
  for (int i = 0; i < 3; ++i)
    if (!(pose.slide[i] >= p.slide_min && pose.slide[i] <= p.arm_length)) return Reach::slide;
  if (!(pose.tilt <= p.tilt_max)) return Reach::tilt;
  return Reach::ok;
}

Jacobians jacobians(const RobotModel& model, const PlatformPose& pose) {
  const Vec3& n = pose.normal;
  Mat6 K;
  Mat63 L = Mat63::Zero();
  for (int i = 0; i < 3; ++i) {
    const Vec3 rv = pose.rotation * model.arm_normal(i);
    const double s = pose.slide[i];
    K.row(i) << n.transpose(), -s * rv.transpose();
    K.row(3 + i) << rv.transpose(), s * n.transpose();
    L(i, i) = n.z();
    L(3 + i, i) = rv.z();
  }
  Jacobians jac{Mat3(), Mat3(), Mat3(), Eigen::PartialPivLU<Mat6>(K)};
  const Mat63 J = jac.constraint.solve(L);
  jac.centre = J.topRows<3>();
  jac.angular = J.bottomRows<3>();
  jac.tool = jac.centre - model.params().tool_offset * skew(n) * jac.angular;
  return jac;
}

AccelerationBias acceleration_bias(const RobotModel& model, const PlatformPose& pose,
                                   const Jacobians& jac, const Vec3& dd) {
  const Vec3& n = pose.normal;
  const Vec3 v = jac.centre * dd;
  const Vec3 w = jac.angular * dd;
  // Second derivative of S_i − P − s_i w_i = 0 with d̈ = 0, projected like K's rows:
  // c_i = −2 ṡ_i (ω × w_i) − s_i ω × (ω × w_i).
  Vec6 rhs;
  for (int i = 0; i < 3; ++i) {
    const Vec3& wi = pose.arm[i];
    const double slide_rate = wi.dot(Vec3(0, 0, dd[i]) - v);
    const Vec3 wxa = w.cross(wi);
    const Vec3 c = -2.0 * slide_rate * wxa - pose.slide[i] * w.cross(wxa);
    rhs[i] = n.dot(c);
    rhs[3 + i] = (pose.rotation * model.arm_normal(i)).dot(c);
  }
  const Vec6 acc = jac.constraint.solve(rhs);
  AccelerationBias bias;
  bias.centre = acc.head<3>();
  bias.angular = acc.tail<3>();
  bias.omega = w;
  const Vec3 r = model.params().tool_offset * n;
  bias.tool = bias.centre + bias.angular.cross(r) + w.cross(w.cross(r));
  return bias;
}

ToolIkResult tool_inverse_kinematics(const RobotModel& model, const Vec3& target, const Vec3& start,
                                     int max_iterations, double tolerance) {
  ToolIkResult result;
  result.d = start;
  PlatformPose pose = forward_kinematics(model, result.d);
  const double tilt_guard = 1.4;  // rad: beyond this the iterate has left any sensible basin
  for (;;) {
    const Vec3 residual = pose.tool - target;
    result.residual = residual.norm();
    if (!std::isfinite(result.residual) || pose.tilt > tilt_guard) {
      result.status = Reach::not_converged;
      return result;
    }
    if (result.residual <= tolerance || result.iterations >= max_iterations) break;
    const Vec3 step = jacobians(model, pose).tool.partialPivLu().solve(residual);
    result.d -= step;
    ++result.iterations;
    pose = forward_kinematics(model, result.d);
    if (step.norm() <= tolerance * 1e-3) break;  // converged to round-off
  }
  if (result.residual > 1e-9) {
    result.status = Reach::not_converged;
    return result;
  }
  result.status = check_workspace(model, result.d, pose);
  return result;
}

}  // namespace psplab
