#pragma once
// Tool-space trajectories (docs/model.md §4): the desired motion of the tool tip in the base frame {B}.
// Every kind gives position, velocity and acceleration in closed form, so that the joint references
// come from tool-space IK and the Jacobian, never from finite differences.
//
// Each kind has a params struct (defaults from docs/model.md §4) and a constructor that validates it and
// throws TrajectoryError naming the field. Times t are measured from the trajectory's own start.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/field_error.hpp"
#include "engine/types.hpp"

namespace psplab {

/// Desired tool-tip motion at one instant, base frame {B}.
struct ToolSample {
  Vec3 position = Vec3::Zero();      ///< tool tip [m], {B}.
  Vec3 velocity = Vec3::Zero();      ///< tool-tip velocity [m/s], {B}.
  Vec3 acceleration = Vec3::Zero();  ///< tool-tip acceleration [m/s²], {B}.
};

/// Thrown for an invalid trajectory parameter. what() reads
/// "circle.radius: must be in (0, 0.2] m, got -1": field, allowed range (or rule), value.
class TrajectoryError : public FieldError {
 public:
  using FieldError::FieldError;
};

/// A tool-tip trajectory. Implementations are immutable after construction; copy with clone().
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// One of trajectory_kinds(): "circle", "helix", "point", "waypoints", "figure_eight".
  virtual std::string_view kind() const = 0;
  /// Position, velocity and acceleration at time t [s] from the trajectory's start, all analytic.
  /// Precondition: t ≥ 0 and finite.
  virtual ToolSample sample(double t) const = 0;
  /// A span [s] such that sampling [0, coverage_time()] visits every position the trajectory will
  /// ever reach: one period for periodic kinds, the whole z cycle for a helix, the arrival at the
  /// last point for waypoints. Used to check reachability before a run.
  virtual double coverage_time() const = 0;
  virtual std::unique_ptr<Trajectory> clone() const = 0;
};

/// Default time [s] over which a trajectory leaves rest, and over which a trajectory changed during a
/// run is joined (docs/model.md §4): RampIn and Transition use it unless a scenario or request says otherwise.
/// 0 is the paper's start, a velocity step at t = 0.
inline constexpr double kDefaultRampIn = 0.5;

/// Every kind name a Trajectory can report, in a fixed order.
std::span<const std::string_view> trajectory_kinds();

/// A trajectory of the named kind with its default parameters (docs/model.md §4).
/// Throws TrajectoryError with field "kind" for an unknown name.
std::unique_ptr<Trajectory> make_trajectory(std::string_view kind);

// ---------------------------------------------------------------------------------------------

/// Horizontal circle at constant speed.
struct CircleParams {
  Vec3 centre{0.0, 0.0, 0.40};  ///< centre of the circle [m], {B}; the circle lies at z = centre.z.
  double radius = 0.03;         ///< [m], in (0, 0.2].
  double period = 4.0;          ///< time of one revolution [s], in [0.1, 3600].
  double phase = 0.0;           ///< start angle about the centre from base +x [rad], in [−2π, 2π].
  bool clockwise = false;       ///< direction seen from above (+z of {B}); false = counter-clockwise.
};

/// Starts at centre + radius·(cos phase, sin phase, 0), already at full speed 2π·radius/period.
class Circle final : public Trajectory {
 public:
  static constexpr std::string_view kKind = "circle";
  explicit Circle(const CircleParams& params = {});
  const CircleParams& params() const { return params_; }

  std::string_view kind() const override { return kKind; }
  ToolSample sample(double t) const override;
  /// One period.
  double coverage_time() const override { return params_.period; }
  std::unique_ptr<Trajectory> clone() const override;

 private:
  CircleParams params_;
};

// ---------------------------------------------------------------------------------------------

/// What a helix does once it has risen by `rise`.
enum class HelixEnd {
  /// Go back down at the same rate while circling on, then up again, forever: z follows a triangle
  /// wave of period 2·turns·period whose corners (top and bottom) are rounded over turn_time.
  kRepeat,
  /// Keep circling at the top height z_start + rise; the vertical speed eases to 0 over turn_time.
  kHold,
};

/// The circle of CircleParams with z moving linearly with time.
struct HelixParams {
  Eigen::Vector2d centre_xy{0.0, 0.0};  ///< x, y of the helix axis [m], {B}.
  double radius = 0.03;                 ///< [m], in (0, 0.2].
  double period = 4.0;                  ///< time of one revolution [s], in [0.1, 3600].
  double phase = 0.0;                   ///< start angle about the axis from base +x [rad], in [−2π, 2π].
  bool clockwise = false;               ///< direction seen from above (+z of {B}); false = counter-clockwise.
  double z_start = 0.38;                ///< height of the start point [m], {B}.
  double rise = 0.04;                   ///< height gained during the rise [m], in [−0.4, 0.4]; negative descends.
  /// Revolutions during the rise, in (0, 1000]. With kRepeat it must be a multiple of 0.5, so that
  /// the motion is periodic and coverage_time() covers it.
  double turns = 3.0;
  HelixEnd after = HelixEnd::kRepeat;  ///< behaviour after the rise.
  /// Time [s] over which the vertical speed turns round at the top and bottom (kRepeat) or comes to
  /// rest at the top (kHold), centred on the corner of the linear profile, with a minimum-jerk speed
  /// profile: position, speed and acceleration stay continuous. In [0, 3600]; it is capped at the
  /// rise time. 0 keeps the sharp corner, a vertical speed step of 2·rise/(turns·period).
  double turn_time = 1.0;
};

/// Starts at (centre_xy + radius·(cos phase, sin phase), z_start), rising at rise/(turns·period).
/// Outside the turn windows z is exactly the linear (triangle-wave) profile; a rounded turn cuts the
/// corner, so the turn-around height falls short of the corner by 0.156·(rise/(turns·period))·turn_time
/// (0.52 mm at the defaults).
class Helix final : public Trajectory {
 public:
  static constexpr std::string_view kKind = "helix";
  explicit Helix(const HelixParams& params = {});
  const HelixParams& params() const { return params_; }

  std::string_view kind() const override { return kKind; }
  ToolSample sample(double t) const override;
  /// kRepeat: one up-and-down cycle and the rounded bottom after it, 2·turns·period + turn_time/2.
  /// kHold: the rise, the rounded stop and one top circle, (turns + 1)·period + turn_time/2.
  double coverage_time() const override;
  std::unique_ptr<Trajectory> clone() const override;

 private:
  double rise_time() const { return params_.turns * params_.period; }
  /// turn_time capped at the rise time [s].
  double turn_time() const;
  HelixParams params_;
};

// ---------------------------------------------------------------------------------------------

/// One fixed tool position (a step command when it changes between runs).
struct PointParams {
  Vec3 position{0.0, 0.0, 0.40};  ///< [m], {B}; the default is the tool tip at the home pose.
};

/// Constant position, zero velocity and acceleration.
class Point final : public Trajectory {
 public:
  static constexpr std::string_view kKind = "point";
  explicit Point(const PointParams& params = {});
  const PointParams& params() const { return params_; }

  std::string_view kind() const override { return kKind; }
  ToolSample sample(double t) const override;
  /// Zero: the single position is visited at t = 0.
  double coverage_time() const override { return 0.0; }
  std::unique_ptr<Trajectory> clone() const override;

 private:
  PointParams params_;
};

// ---------------------------------------------------------------------------------------------

/// One target of a waypoint path.
struct Waypoint {
  Vec3 position{0.0, 0.0, 0.40};  ///< target [m], {B}.
  /// Time of the straight segment from the previous point (or the start) to here [s], in (0, 3600].
  double duration = 1.0;
  double dwell = 0.0;  ///< time to rest here after arriving [s], in [0, 3600].
};

/// Straight segments with minimum-jerk timing, at rest at every point.
struct WaypointsParams {
  static constexpr std::size_t kMaxPoints = 1000;
  Vec3 start{0.0, 0.0, 0.40};  ///< where the path starts at t = 0 [m], {B}.
  /// The targets in order, 1 to kMaxPoints of them. Default: a 30 mm square in the plane z = 0.40,
  /// one second per side, back to the start.
  std::vector<Waypoint> points{{Vec3(0.03, 0.0, 0.40), 1.0, 0.0},
                               {Vec3(0.03, 0.03, 0.40), 1.0, 0.0},
                               {Vec3(0.0, 0.03, 0.40), 1.0, 0.0},
                               {Vec3(0.0, 0.0, 0.40), 1.0, 0.0}};
};

/// Segment k runs from the previous point to points[k] with p = from + (to − from)·s(τ),
/// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = (t − t_k)/duration_k: zero velocity and acceleration at both ends,
/// so the path is continuous in position, velocity and acceleration. The tool then rests at
/// points[k] for dwell_k before the next segment starts, and holds the last point for ever.
class Waypoints final : public Trajectory {
 public:
  static constexpr std::string_view kKind = "waypoints";
  explicit Waypoints(WaypointsParams params = {});
  const WaypointsParams& params() const { return params_; }

  std::string_view kind() const override { return kKind; }
  ToolSample sample(double t) const override;
  /// The arrival at the last point (its dwell and the hold after it add no new position).
  double coverage_time() const override;
  std::unique_ptr<Trajectory> clone() const override;

  /// Time [s] at which the tool arrives at points[k] (cumulative durations and earlier dwells).
  double arrival_time(std::size_t k) const;

 private:
  WaypointsParams params_;
  std::vector<double> segment_starts_;  ///< start time of segment k [s], increasing.
};

// ---------------------------------------------------------------------------------------------

/// Lissajous figure eight in a horizontal plane.
struct FigureEightParams {
  /// Crossing point of the eight [m], {B}; the figure lies in the plane z = centre.z.
  Vec3 centre{0.0, 0.0, 0.40};
  double x_amplitude = 0.03;   ///< a [m], half the extent along base x, in (0, 0.2].
  double y_amplitude = 0.015;  ///< b [m], half the extent along base y, in (0, 0.2].
  double period = 6.0;         ///< time of one full eight [s], in [0.1, 3600]; ω = 2π/period.
};

/// x = cx + a·sin ωt, y = cy + b·sin 2ωt, z = cz. Starts at the centre at full speed.
class FigureEight final : public Trajectory {
 public:
  static constexpr std::string_view kKind = "figure_eight";
  explicit FigureEight(const FigureEightParams& params = {});
  const FigureEightParams& params() const { return params_; }

  std::string_view kind() const override { return kKind; }
  ToolSample sample(double t) const override;
  /// One period.
  double coverage_time() const override { return params_.period; }
  std::unique_ptr<Trajectory> clone() const override;

 private:
  FigureEightParams params_;
};

}  // namespace psplab
