#include "engine/disturbance.hpp"

#include <cmath>

namespace psplab {

std::string_view to_string(DisturbanceChannel c) {
  switch (c) {
    case DisturbanceChannel::platform_wrench: return "platform_wrench";
    case DisturbanceChannel::tool_force: return "tool_force";
    case DisturbanceChannel::motor_torque: return "motor_torque";
  }
  return "unknown";
}

std::string_view to_string(DisturbanceProfile p) {
  switch (p) {
    case DisturbanceProfile::impulse: return "impulse";
    case DisturbanceProfile::step: return "step";
    case DisturbanceProfile::sine: return "sine";
  }
  return "unknown";
}

double Disturbance::factor(double t) const {
  if (!active(t)) return 0.0;
  if (profile == DisturbanceProfile::sine) return std::sin(2.0 * kPi * frequency * (t - start));
  return 1.0;
}

PlantConditions nominal_conditions(const RobotModel& model) {
  PlantConditions c;
  c.payload_mass = model.params().payload_mass;
  c.friction = default_friction(model);
  return c;
}

double GaussianNoise::uniform() {
  // splitmix64 step, top 53 bits → (0, 1)
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
}

double GaussianNoise::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  const double a = 2.0 * kPi * uniform();
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

}  // namespace psplab
