#pragma once
// Cross-validation of psplab's dynamics against MuJoCo (an engine no one here wrote): the same
// robot (server/crosscheck/mujoco_model's MJCF), the same motor torques from the same start, with gravity, a
// payload and viscous friction; compares the actuator positions and velocities over time. MuJoCo
// closes the loops with soft constraints, so the agreement should improve as they stiffen.
#include <string>
#include <vector>

#include "engine/types.hpp"

namespace psplab {

/// The open-loop experiment both engines run.
struct CrossCheckConfig {
  Vec3 start{0.25, 0.27, 0.22};    ///< d at rest at t = 0 [m].
  double duration = 0.5;           ///< [s]
  double control_period = 1e-3;    ///< torques held over each period (ZOH) [s].
  int substeps = 8;                ///< psplab RK4 steps per control period.
  double payload_mass = 1.0;       ///< m_t [kg] (the default is 0.5).
  double viscous_friction = 5e-4;  ///< b_m [N·m·s/rad] (5× the default); Coulomb friction 0.
  /// τ_i(t) = hold torque at the start + amplitude_i·sin(2π·frequency_i·t + i) [N·m].
  Vec3 torque_amplitude{0.06, -0.05, 0.04};
  Vec3 torque_frequency{1.5, 2.0, 2.5};  ///< [Hz]
};

/// One MuJoCo resolution of the loop closures and its agreement with psplab.
struct CrossCheckRun {
  double constraint_time = 0;  ///< solref time constant [s].
  double timestep = 0;         ///< MuJoCo step [s].
  double position_error = 0;   ///< max over time and actuators of |d_psplab − d_mujoco| [m].
  double velocity_error = 0;   ///< max of |ḋ_psplab − ḋ_mujoco| [m/s].
  double constraint_gap = 0;   ///< largest loop-closure violation in MuJoCo during the run [m].
};

/// The whole comparison.
struct CrossCheckResult {
  std::string mujoco_version;       ///< mj_versionString()
  double travel = 0;                ///< largest range of any d_i during the psplab run [m].
  double speed = 0;                 ///< largest |ḋ_i| during the psplab run [m/s].
  std::vector<CrossCheckRun> runs;  ///< one per constraint stiffness, softest first.
};

/// Runs psplab once and MuJoCo once per {constraint_time, timestep} pair. Throws std::runtime_error
/// if MuJoCo refuses the model or the run leaves the workspace.
CrossCheckResult cross_check_mujoco(const CrossCheckConfig& config,
                                    const std::vector<std::pair<double, double>>& stiffnesses);

}  // namespace psplab
