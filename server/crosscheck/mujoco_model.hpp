#pragma once
// An MJCF (MuJoCo XML) description of the same 3-PSP robot, generated from RobotParams so that it
// tracks the model: the cross-check against MuJoCo (server/crosscheck/mujoco_check) loads it. Tree: three
// carriages on vertical slide joints in the world; the platform as a free body with the payload
// folded into its inertia; under it one light slider per arm on a slide joint along the arm (the
// passive prismatic joint). Each closed chain is a `connect` equality constraint (a spherical
// joint) between slider i and carriage i, so the loops are closed by MuJoCo's soft constraints.
// Drives: a motor actuator with gear κ = 2π/lead (control = motor torque [N·m]), the rotor inertia
// as the slide joint's armature J_m·κ² and the viscous motor friction as its damping b_m·κ².
// MuJoCo has no tanh Coulomb law: compare with coulomb_friction = 0.
#include <string>

#include "engine/robot_model.hpp"

namespace psplab {

/// Numerics of the generated MuJoCo model.
struct MjcfOptions {
  double timestep = 1e-4;         ///< MuJoCo step [s] (RK4).
  double constraint_time = 2e-3;  ///< solref time constant of the loop closures [s]: smaller is stiffer.
  double slider_mass = 1e-6;      ///< [kg] of each slider body (MuJoCo needs moving bodies to have mass).
  double payload_mass = 0.5;      ///< m_t [kg] at the tool tip.
};

/// The MJCF of `model` assembled at actuator positions d0 [m] (the start: MuJoCo's qpos0 is this
/// pose, so a carriage joint value q_i means d_i = d0_i + q_i). Throws ModelError if d0 is outside
/// the workspace.
std::string robot_mjcf(const RobotModel& model, const Vec3& d0, const MjcfOptions& options = {});

}  // namespace psplab
