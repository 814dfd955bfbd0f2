#pragma once
// The subcommands that inspect the model without running it, each printing JSON on stdout:
// `fk --d D1,D2,D3`, `ik --tool X,Y,Z [--from D]`, `dynamics --d D [--dd V] [--tau T] [--payload KG]`
// (each with `--robot FILE.json`) and `params` (the controller, robot and trajectory schema).
#include <ostream>
#include <span>
#include <string>

namespace psplab {

/// Forward kinematics of actuator positions [m]: pose, motor angles, joints, tool, workspace.
int cmd_fk(std::span<const std::string> args, std::ostream& out);

/// Tool-space inverse kinematics (Newton from --from, default home); exit 3 when unreachable.
int cmd_ik(std::span<const std::string> args, std::ostream& out, std::ostream& err);

/// Mass matrix, bias, friction, stop forces, accelerations and energy at a state.
int cmd_dynamics(std::span<const std::string> args, std::ostream& out);

/// Every controller parameter (unit, range, default, meaning), the robot defaults, the trajectory kinds.
int cmd_params(std::span<const std::string> args, std::ostream& out);

}  // namespace psplab
