#include "engine/robot_model.hpp"

#include <cmath>
#include <sstream>

namespace psplab {
namespace {

void require_positive(const char* field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream os;
    os << "must be a finite number > 0, got " << value;
    throw ModelError(field, os.str());
  }
}

void require_non_negative(const char* field, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    std::ostringstream os;
    os << "must be a finite number >= 0, got " << value;
    throw ModelError(field, os.str());
  }
}

void require_range(const char* field, double value, double lo, double hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi)) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "], got " << value;
    throw ModelError(field, os.str());
  }
}

void validate(const RobotParams& p) {
  require_positive("base_radius", p.base_radius);
  require_range("leg_angle_offset", p.leg_angle_offset, -kPi, kPi);
  require_non_negative("stroke_min", p.stroke_min);
  require_positive("stroke_max", p.stroke_max);
  if (!(p.stroke_min < p.stroke_max)) throw ModelError("stroke_min", "must be < stroke_max");
  require_range("home", p.home, p.stroke_min, p.stroke_max);
  require_positive("arm_length", p.arm_length);
  require_positive("slide_min", p.slide_min);
  if (!(p.slide_min < p.arm_length)) throw ModelError("slide_min", "must be < arm_length");
  if (!(p.base_radius > p.slide_min && p.base_radius < p.arm_length))
    throw ModelError("base_radius", "must lie strictly inside [slide_min, arm_length] so home is reachable");
  require_non_negative("tool_offset", p.tool_offset);
  require_range("tilt_max", p.tilt_max, 1e-3, 60.0 * kPi / 180.0);
  require_positive("screw_lead", p.screw_lead);
  require_non_negative("rotor_inertia", p.rotor_inertia);
  require_non_negative("viscous_friction", p.viscous_friction);
  require_non_negative("coulomb_friction", p.coulomb_friction);
  require_positive("coulomb_smoothing", p.coulomb_smoothing);
  require_positive("torque_max", p.torque_max);
  require_positive("platform_mass", p.platform_mass);
  for (int i = 0; i < 3; ++i) require_positive("platform_inertia", p.platform_inertia[i]);
  const Vec3& I = p.platform_inertia;
  if (I[0] + I[1] < I[2] || I[1] + I[2] < I[0] || I[0] + I[2] < I[1])
    throw ModelError("platform_inertia", "principal moments must satisfy the triangle inequality");
  require_non_negative("payload_mass", p.payload_mass);
  require_positive("carriage_mass", p.carriage_mass);
  require_non_negative("gravity", p.gravity);
  require_positive("stop_stiffness", p.stop_stiffness);
  require_non_negative("stop_damping", p.stop_damping);
}

}  // namespace

RobotModel::RobotModel(const RobotParams& params) : params_(params) {
  validate(params_);
  for (int i = 0; i < 3; ++i) {
    const double a = params_.leg_angle_offset + i * 2.0 * kPi / 3.0;
    const double c = std::cos(a), s = std::sin(a);
    base_points_[i] = Vec3(params_.base_radius * c, params_.base_radius * s, 0.0);
    arm_dirs_[i] = Vec3(c, s, 0.0);
    arm_normals_[i] = Vec3(-s, c, 0.0);
  }
  screw_ratio_ = 2.0 * kPi / params_.screw_lead;
  actuator_mass_ = params_.carriage_mass + params_.rotor_inertia * screw_ratio_ * screw_ratio_;
  cos_tilt_max_ = std::cos(params_.tilt_max);
}

}  // namespace psplab
