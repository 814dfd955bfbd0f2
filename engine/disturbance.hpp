#pragma once
// Disturbances of docs/model.md §3 as data the simulation step consumes. Force-like disturbances have a
// time profile (impulse, step, sine); plant changes (payload, friction, fault, sensor noise) are
// persistent conditions set at a defined step.
#include <cstdint>
#include <string_view>

#include "engine/drive.hpp"

namespace psplab {

/// Where a force-like disturbance acts.
enum class DisturbanceChannel : std::uint8_t {
  platform_wrench,  ///< force [N] at P and moment [N·m] on the platform, {B}
  tool_force,       ///< force [N] at the tool tip, {B}
  motor_torque,     ///< additive torque [N·m] at each motor
};
inline constexpr int kDisturbanceChannels = 3;

/// How its magnitude varies in time from `start`.
enum class DisturbanceProfile : std::uint8_t {
  impulse,  ///< constant for `duration` (a short rectangular pulse), then zero
  step,     ///< constant from start for `duration` (infinite by default)
  sine,     ///< amplitude·sin(2π·frequency·(t − start)) for `duration`
};

std::string_view to_string(DisturbanceChannel c);
std::string_view to_string(DisturbanceProfile p);

/// One force-like disturbance.
struct Disturbance {
  DisturbanceChannel channel = DisturbanceChannel::tool_force;
  DisturbanceProfile profile = DisturbanceProfile::impulse;
  double start = 0;            ///< simulated time it begins [s].
  double duration = 0.05;      ///< how long it lasts [s] (> 0; +inf allowed for step and sine).
  Vec3 force = Vec3::Zero();   ///< force [N] (platform_wrench, tool_force) or motor torques [N·m] (motor_torque).
  Vec3 moment = Vec3::Zero();  ///< moment [N·m] on the platform (platform_wrench only).
  double frequency = 1.0;      ///< [Hz], sine only.
  /// Given by the Simulation when it is added: 1, 2, … in order of addition since the start or
  /// the last reset (so a replay of the same changes gives the same ids). 0 = not added yet.
  std::uint64_t id = 0;
  /// Set by the Simulation at the first step the disturbance is active (for its start/end events).
  bool started = false;

  /// Profile factor at time t: 0 outside [start, start + duration).
  double factor(double t) const;
  bool active(double t) const { return t >= start && t < start + duration; }
};

/// Noise on the measured motor angles and rates (zero-mean Gaussian, seeded).
struct SensorNoise {
  double angle_std = 0;  ///< [rad]
  double rate_std = 0;   ///< [rad/s]
};

/// Persistent plant conditions the simulation applies (parameter variation, faults, sensors).
struct PlantConditions {
  double payload_mass = 0.5;         ///< m_t [kg]
  MotorFriction friction;            ///< friction at each motor (the same for all three)
  Vec3 fault_factor = Vec3::Ones();  ///< actuator health in [0, 1]
  SensorNoise noise;                 ///< measurement noise
};

/// The model's nominal conditions.
PlantConditions nominal_conditions(const RobotModel& model);

/// Where a GaussianNoise is in its sequence: a generator built from it continues bit for bit.
struct GaussianNoiseState {
  std::uint64_t counter = 1;  ///< the splitmix64 state word (the seed before the first draw)
  double spare = 0;           ///< the second sample of the last Box–Muller pair [-]
  bool has_spare = false;     ///< next() returns `spare` before it draws again
};

/// Deterministic Gaussian source (splitmix64 + Box–Muller): the same seed gives the same
/// sequence on every platform and library, so noisy runs are reproducible bit for bit.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 1) : state_(seed) {}
  /// Continues from `state` (of another generator's state()).
  explicit GaussianNoise(const GaussianNoiseState& state)
      : state_(state.counter), spare_(state.spare), has_spare_(state.has_spare) {}
  void reseed(std::uint64_t seed) {
    state_ = seed;
    has_spare_ = false;
  }
  /// One standard normal sample.
  double next();
  GaussianNoiseState state() const { return {state_, spare_, has_spare_}; }

 private:
  double uniform();  ///< in (0, 1)
  std::uint64_t state_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace psplab
