#include "engine/kinematics.hpp"

#include <Eigen/LU>
#include <cmath>

namespace psplab {
namespace {

/// cos(1.4 rad): tool-IK iterates tilted beyond 1.4 rad have left any sensible basin.
constexpr double kCosTiltGuard = 0.16996714290024104;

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
  PlatformPose pose;
  forward_kinematics(model, d, pose);
  return pose;
}

void forward_kinematics(const RobotModel& model, const Vec3& d, PlatformPose& pose) {
  for (int i = 0; i < 3; ++i) pose.joint[i] = model.base_point(i) + Vec3(0, 0, d[i]);

  // Platform normal: unit normal of the plane through the three joint centres, m/|m| with
  // m = (S_2 − S_1) × (S_3 − S_1); m_z > 0 always (twice the base triangle's area).
  const Vec3 m = (pose.joint[1] - pose.joint[0]).cross(pose.joint[2] - pose.joint[0]);
  const double len = std::sqrt(m.squaredNorm());
  const double inv_len = 1.0 / len;
  // Rotation that turns e_z onto n about the axis e_z × n (zero torsion): Rodrigues'
  // R = I + [k]× + [k]×² / (1 + n_z), k = e_z × n, smooth through θ = 0. Written out, with
  // c = 1 / (1 + n_z) = |m| / (|m| + m_z):
  // R = [[1 − c n_x², −c n_x n_y, n_x], [−c n_x n_y, 1 − c n_y², n_y], [−n_x, −n_y, 1 − c (n_x² + n_y²)]].
  const double c = len / (len + m.z());
  const double nx = m.x() * inv_len, ny = m.y() * inv_len, nz = m.z() * inv_len;
  pose.normal = Vec3(nx, ny, nz);
  const double xx = c * nx * nx, yy = c * ny * ny, xy = c * nx * ny;
  const double r00 = 1.0 - xx, r11 = 1.0 - yy, r22 = 1.0 - (xx + yy);
  pose.rotation << r00, -xy, nx, -xy, r11, ny, -nx, -ny, r22;

  // P in closed form. With q_i = RᵀS_i and p' = RᵀP the legs say q_i − p' = s_i u_i, so
  // v_i·p' = v_i·q_i and p'_z = q_i,z. The three v_i are 120° apart, Σ v_i v_iᵀ = (3/2)·I₂ in the
  // platform plane, hence p'_xy = (2/3) Σ v_i (v_i·q_i); then s_i = u_i·(q_i − p').
  double qx[3], qy[3];
  double px = 0.0, py = 0.0, pz = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3& S = pose.joint[i];
    qx[i] = r00 * S.x() - xy * S.y() - nx * S.z();
    qy[i] = -xy * S.x() + r11 * S.y() - ny * S.z();
    const double qz = nx * S.x() + ny * S.y() + r22 * S.z();
    const Vec3& v = model.arm_normal(i);
    const double along = v.x() * qx[i] + v.y() * qy[i];
    px += v.x() * along;
    py += v.y() * along;
    pz += qz;
  }
  px *= 2.0 / 3.0;
  py *= 2.0 / 3.0;
  pz *= 1.0 / 3.0;
  pose.centre = Vec3(r00 * px - xy * py + nx * pz, -xy * px + r11 * py + ny * pz, -nx * px - ny * py + r22 * pz);
  for (int i = 0; i < 3; ++i) {
    const Vec3& u = model.arm_dir(i);
    pose.arm[i] = Vec3(r00 * u.x() - xy * u.y(), -xy * u.x() + r11 * u.y(), -nx * u.x() - ny * u.y());
    pose.slide[i] = u.x() * (qx[i] - px) + u.y() * (qy[i] - py);
  }
  pose.tool = pose.centre + model.params().tool_offset * pose.normal;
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
  if (!(pose.normal.z() >= model.cos_tilt_max())) return Reach::tilt;  // θ ≤ θ_max
  return Reach::ok;
}

void platform_jacobians(const RobotModel& model, const PlatformPose& pose, PlatformJacobians& jac) {
  // Both blocks invert in closed form because the v_i are 120° apart: Σ v_i = 0, Σ v_i v_iᵀ = (3/2)·I₂.
  // With σ = Σ s_i, g = Σ s_i v_i, H = Σ s_i v_i v_iᵀ (2×2) and V = [v_1 v_2 v_3] (2×3):
  //  in-plane  [v_iᵀ, s_i]·x = l:      x_z = Σ l_i / σ,            x_xy = (2/3)(V l − g x_z);
  //  normal    [1, −s_i v_iᵀ]·x = r:   x_yz = −H⁻¹ V r,            x_x = (Σ r_i + g·x_yz) / 3
  // (sum the rows, and sum them weighted by v_i).
  const Vec3& n = pose.normal;
  double vx[3], vy[3];
  double sigma = 0.0, gx = 0.0, gy = 0.0, h00 = 0.0, h01 = 0.0, h11 = 0.0;
  Vec3 inplane_rate;  // (R v_i)_z: what ḋ_i contributes to the in-plane rows
  for (int i = 0; i < 3; ++i) {
    const Vec3& v = model.arm_normal(i);
    const double s = pose.slide[i];
    vx[i] = v.x();
    vy[i] = v.y();
    sigma += s;
    gx += s * vx[i];
    gy += s * vy[i];
    h00 += s * vx[i] * vx[i];
    h01 += s * vx[i] * vy[i];
    h11 += s * vy[i] * vy[i];
    inplane_rate[i] = -(n.x() * vx[i] + n.y() * vy[i]);
  }
  const double inv_sigma = 1.0 / sigma;
  const double inv_det = 1.0 / (h00 * h11 - h01 * h01);
  Mat3& ai = jac.normal_inverse;
  Mat3& bi = jac.inplane_inverse;
  const double gxs = gx * inv_sigma, gys = gy * inv_sigma;
  for (int i = 0; i < 3; ++i) {
    // −H⁻¹ v_i, H⁻¹ = [[h11, −h01], [−h01, h00]] / det.
    const double y1 = (h01 * vy[i] - h11 * vx[i]) * inv_det;
    const double y2 = (h01 * vx[i] - h00 * vy[i]) * inv_det;
    ai(0, i) = (1.0 + gx * y1 + gy * y2) * (1.0 / 3.0);
    ai(1, i) = y1;
    ai(2, i) = y2;
    bi(0, i) = (2.0 / 3.0) * (vx[i] - gxs);
    bi(1, i) = (2.0 / 3.0) * (vy[i] - gys);
    bi(2, i) = inv_sigma;
  }
  // Normal block: (Ṗ'_z, ω'_x, ω'_y) = n_z·A⁻¹·ḋ; in-plane block: (Ṗ'_x, Ṗ'_y, ω'_z) = B⁻¹·diag(L_b)·ḋ.
  const double t = model.params().tool_offset;
  for (int i = 0; i < 3; ++i) {
    const double a0 = n.z() * ai(0, i), a1 = n.z() * ai(1, i), a2 = n.z() * ai(2, i);
    const double l = inplane_rate[i];
    const double b0 = bi(0, i) * l, b1 = bi(1, i) * l, b2 = bi(2, i) * l;
    jac.centre.col(i) << b0, b1, a0;
    jac.angular.col(i) << a1, a2, b2;
    // Tool tip at r' = t·e_z: v_t' = Ṗ' + ω' × r' = Ṗ' + t·(ω'_y, −ω'_x, 0).
    jac.tool.col(i) << b0 + t * a2, b1 - t * a1, a0;
  }
}

PlatformJacobians platform_jacobians(const RobotModel& model, const PlatformPose& pose) {
  PlatformJacobians jac;
  platform_jacobians(model, pose, jac);
  return jac;
}

Jacobians jacobians(const RobotModel& model, const PlatformPose& pose) {
  Jacobians jac;
  platform_jacobians(model, pose, jac.local);
  const Mat3& R = pose.rotation;
  jac.centre.noalias() = R * jac.local.centre;
  jac.angular.noalias() = R * jac.local.angular;
  jac.tool.noalias() = R * jac.local.tool;
  return jac;
}

PlatformAccelerationBias platform_acceleration_bias(const RobotModel& model, const PlatformPose& pose,
                                                    const PlatformJacobians& jac, const Vec3& dd) {
  const Vec3 v = jac.centre * dd;
  const Vec3 w = jac.angular * dd;
  // Second derivative of S_i − P − s_i w_i = 0 with d̈ = 0, projected like K's rows:
  // c_i = −2 ṡ_i (ω × w_i) − s_i ω × (ω × w_i). In {T} (w_i → u_i, n → e_z, R v_i → v_i), with
  // a_i = ω'_xy·u_i and b_i = ω'_xy·v_i: ω × u_i = ω_z v_i − b_i e_z and
  // ω × (ω × u_i) = ω_z (a_i e_z − ω_z u_i) − b_i (ω_y, −ω_x, 0), so
  //   e_z·c_i = 2 ṡ_i b_i − s_i ω_z a_i,   v_i·c_i = −2 ṡ_i ω_z − s_i a_i b_i.
  Vec3 rhs_normal, rhs_inplane;
  for (int i = 0; i < 3; ++i) {
    const Vec3& u = model.arm_dir(i);
    const double a = w.x() * u.x() + w.y() * u.y();
    const double b = w.y() * u.x() - w.x() * u.y();  // v_i = (−u_y, u_x)
    const double slide_rate = dd[i] * pose.arm[i].z() - (u.x() * v.x() + u.y() * v.y());
    const double s = pose.slide[i];
    rhs_normal[i] = 2.0 * slide_rate * b - s * w.z() * a;
    rhs_inplane[i] = -2.0 * slide_rate * w.z() - s * a * b;
  }
  const Vec3 xa = jac.normal_inverse * rhs_normal;    // (P̈'_z, α'_x, α'_y)
  const Vec3 xb = jac.inplane_inverse * rhs_inplane;  // (P̈'_x, P̈'_y, α'_z)
  PlatformAccelerationBias bias;
  bias.centre = Vec3(xb.x(), xb.y(), xa.x());
  bias.angular = Vec3(xa.y(), xa.z(), xb.z());
  bias.omega = w;
  // Tool tip at r' = t·e_z: a_t = a_P + α × r' + ω × (ω × r').
  const double t = model.params().tool_offset;
  bias.tool = bias.centre + Vec3(t * xa.z(), -t * xa.y(), 0.0) + w.cross(Vec3(t * w.y(), -t * w.x(), 0.0));
  return bias;
}

AccelerationBias acceleration_bias(const RobotModel& model, const PlatformPose& pose, const Jacobians& jac,
                                   const Vec3& dd) {
  AccelerationBias bias;
  bias.local = platform_acceleration_bias(model, pose, jac.local, dd);
  const Mat3& R = pose.rotation;
  bias.centre.noalias() = R * bias.local.centre;
  bias.angular.noalias() = R * bias.local.angular;
  bias.tool.noalias() = R * bias.local.tool;
  bias.omega.noalias() = jac.angular * dd;
  return bias;
}

namespace {

/// Plain Newton on tool(d) = target from `start`, then the workspace check.
ToolIkResult newton_tool_ik(const RobotModel& model, const Vec3& target, const Vec3& start, int max_iterations,
                            double tolerance) {
  ToolIkResult result;
  result.d = start;
  PlatformPose& pose = result.pose;  // forward kinematics of result.d, kept in place
  forward_kinematics(model, result.d, pose);
  PlatformJacobians jac;
  for (;;) {
    const Vec3 residual = pose.tool - target;
    result.residual = residual.norm();
    if (!std::isfinite(result.residual) || pose.normal.z() < kCosTiltGuard) {  // θ > guard
      result.status = Reach::not_converged;
      return result;
    }
    if (result.residual <= tolerance || result.iterations >= max_iterations) break;
    // J_t = R·J_t' so J_t⁻¹·r = J_t'⁻¹·(Rᵀ r): only the platform-frame tool Jacobian is needed.
    platform_jacobians(model, pose, jac);
    const Vec3 step = jac.tool.inverse() * (pose.rotation.transpose() * residual);
    result.d -= step;
    ++result.iterations;
    forward_kinematics(model, result.d, pose);
    if (step.norm() <= tolerance * 1e-3) break;  // converged to round-off
  }
  if (result.residual > 1e-9) {
    result.status = Reach::not_converged;
    return result;
  }
  result.status = check_workspace(model, result.d, pose);
  return result;
}

}  // namespace

ToolIkResult tool_inverse_kinematics(const RobotModel& model, const Vec3& target, const Vec3& start, int max_iterations,
                                     double tolerance) {
  ToolIkResult result = newton_tool_ik(model, target, start, max_iterations, tolerance);
  if (result.status != Reach::not_converged) return result;
  // Far from the start Newton can leave its basin. Walk the tool tip there in small steps
  // instead; if the walk cannot finish, the first limit it crossed says why the target is out.
  constexpr int kSteps = 16;
  const Vec3 from = forward_kinematics(model, start).tool;
  Vec3 d = start;
  int iterations = result.iterations;
  Reach first_limit = Reach::ok;
  for (int k = 1; k <= kSteps; ++k) {
    const Vec3 waypoint = from + (target - from) * (static_cast<double>(k) / kSteps);
    ToolIkResult leg = newton_tool_ik(model, waypoint, d, max_iterations, tolerance);
    iterations += leg.iterations;
    if (leg.status == Reach::not_converged) {
      result.status = first_limit == Reach::ok ? Reach::not_converged : first_limit;
      result.iterations = iterations;
      return result;
    }
    if (first_limit == Reach::ok) first_limit = leg.status;
    d = leg.d;
    if (k == kSteps) {
      result = leg;
      result.iterations = iterations;
    }
  }
  return result;
}

}  // namespace psplab
