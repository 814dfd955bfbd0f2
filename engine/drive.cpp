#include "engine/drive.hpp"

#include <algorithm>
#include <cmath>

namespace psplab {

MotorFriction default_friction(const RobotModel& model) {
  const RobotParams& p = model.params();
  return {p.viscous_friction, p.coulomb_friction, p.coulomb_smoothing};
}

double friction_torque(const MotorFriction& friction, double motor_rate) {
  return friction.viscous * motor_rate + friction.coulomb * std::tanh(motor_rate / friction.smoothing);
}

double saturate_torque(const RobotModel& model, double torque) {
  const double limit = model.params().torque_max;
  return std::clamp(torque, -limit, limit);
}

}  // namespace psplab
