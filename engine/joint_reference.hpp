#pragma once
// Joint references from a tool-space trajectory (docs/model.md §4): Θ_ref by tool IK (Newton from the
// previous solution, its first step taken with the Jacobian kept from there), Θ̇_ref and Θ̈_ref from
// the Jacobian and J̇ḋ — never finite differences.
#include <optional>

#include "engine/kinematics.hpp"
#include "engine/trajectory.hpp"

namespace psplab {

/// References at one instant, in actuator and motor-angle space.
struct JointReference {
  ToolSample tool;                           ///< desired tool motion, {B}.
  Vec3 position = Vec3::Zero();              ///< d_ref [m].
  Vec3 velocity = Vec3::Zero();              ///< ḋ_ref [m/s].
  Vec3 acceleration = Vec3::Zero();          ///< d̈_ref [m/s²].
  Vec3 angle = Vec3::Zero();                 ///< Θ_ref = κ·d_ref [rad].
  Vec3 rate = Vec3::Zero();                  ///< Θ̇_ref [rad/s].
  Vec3 angular_acceleration = Vec3::Zero();  ///< Θ̈_ref [rad/s²].
};

/// Where a trajectory first leaves the workspace.
struct Unreachable {
  double time;   ///< trajectory time [s] of the first unreachable sample.
  Vec3 point;    ///< the tool position there [m], {B}.
  Reach reason;  ///< which limit.
};

/// Most samples find_unreachable() takes of one trajectory (bounds its time: ≈ 40 ms here).
inline constexpr long kMaxReachSamples = 200'000;

/// Samples [0, coverage_time] every `step` seconds (and the end) and returns the first sample
/// whose tool position is not reachable, or nothing if all are. Trajectories longer than
/// kMaxReachSamples · step are sampled every coverage_time / kMaxReachSamples instead.
std::optional<Unreachable> find_unreachable(const RobotModel& model, const Trajectory& trajectory, double step = 1e-3);

/// Stateful reference generator: remembers the last IK solution, and the tool Jacobian there, for
/// the next Newton start.
class ReferenceGenerator {
 public:
  explicit ReferenceGenerator(const RobotModel& model);

  /// References for the tool sample; if IK fails (cannot happen for a checked trajectory),
  /// the last good reference is held with zero rates and `ok()` turns false.
  const JointReference& update(const ToolSample& tool);
  const JointReference& last() const { return last_; }
  bool ok() const { return ok_; }
  /// Restarts the Newton iteration from `d` (after a reset or a trajectory switch).
  void seed(const Vec3& d);
  /// Continues from another generator's last() and ok() (a checkpoint): the next update starts its
  /// Newton iteration where that generator's would, from last.position, and holds `last` if IK fails.
  void restore(const JointReference& last, bool ok);

 private:
  /// Takes `pose` (forward kinematics of last_.position) as where the next Newton iteration starts.
  void start_from(const PlatformPose& pose);
  /// Keeps the tool point and J_t⁻¹ = J_t'⁻¹·Rᵀ at `pose`, given J_t'⁻¹ there.
  void keep(const PlatformPose& pose, const Mat3& inverse_local_tool_jacobian);

  const RobotModel* model_;
  JointReference last_;
  bool ok_ = true;
  Vec3 tool_at_last_ = Vec3::Zero();               ///< tool tip [m], {B}, at last_.position.
  Mat3 inverse_tool_jacobian_ = Mat3::Identity();  ///< J_t⁻¹ [m/m], {B}, at last_.position.
};

}  // namespace psplab
