#include "engine/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/min_jerk.hpp"
#include "engine/trajectory_checks.hpp"

namespace psplab {
namespace {

using namespace trajectory_checks;

constexpr double kMaxRadius = 0.2;     // [m] circle radius, figure-eight amplitudes
constexpr double kMinPeriod = 0.1;     // [s]
constexpr double kMaxHelixRise = 0.4;  // [m], either direction
constexpr double kMaxHelixTurns = 1000.0;

constexpr std::array<std::string_view, 5> kKinds{Circle::kKind, Helix::kKind, Point::kKind, Waypoints::kKind,
                                                 FigureEight::kKind};

std::string field_name(std::string_view kind, std::string_view name) {
  return std::string(kind) + "." + std::string(name);
}

/// Positions and coordinates lie within ±kMaxCoordinate [m] (reachability is checked elsewhere):
/// far beyond any robot, near enough that a segment's derivatives stay finite.
constexpr double kMaxCoordinate = 1000.0;

/// A position or coordinate [m]: finite, within ±kMaxCoordinate.
template <int N>
void require_finite(const std::string& field, const Eigen::Matrix<double, N, 1>& value) {
  if (value.allFinite() && value.cwiseAbs().maxCoeff() <= kMaxCoordinate) return;
  std::ostringstream os;
  os << "must be finite and within ±" << kMaxCoordinate << " m, got ";
  if (N > 1) os << "(";
  for (int i = 0; i < N; ++i) os << (i > 0 ? ", " : "") << value[i];
  os << (N > 1 ? ") m" : " m");
  throw TrajectoryError(field, os.str());
}

void require_finite(const std::string& field, double coordinate) {
  require_finite(field, Eigen::Matrix<double, 1, 1>(coordinate));
}

/// The repeat time of a periodic kind.
void validate_period(std::string_view kind, double period) {
  require_in(field_name(kind, "period"), period, closed(kMinPeriod, kMaxDuration, "s"));
}

/// Radius, period and start angle, shared by the circle and the helix.
void validate_circle(std::string_view kind, double radius, double period, double phase) {
  require_in(field_name(kind, "radius"), radius, left_open(0.0, kMaxRadius, "m"));
  validate_period(kind, period);
  require_in(field_name(kind, "phase"), phase, closed(-2.0 * kPi, 2.0 * kPi, "rad"));
}

/// Time within the current repetition of a motion of the given period, in [0, period).
double time_in_period(double t, double period) { return t - period * std::floor(t / period); }

/// Uniform horizontal circular motion about `centre` (whose z is kept): the shared core of the
/// circle and the helix.
ToolSample circle_motion(const Vec3& centre, double radius, double period, double phase, bool clockwise, double t) {
  const double omega = (clockwise ? -2.0 : 2.0) * kPi / period;  // signed angular rate [rad/s]
  const double angle = phase + omega * time_in_period(t, period);
  const Vec3 radial(std::cos(angle), std::sin(angle), 0.0);
  const Vec3 tangential(-radial.y(), radial.x(), 0.0);
  return {centre + radius * radial, radius * omega * tangential, -radius * omega * omega * radial};
}

/// Height above z_start [m], vertical speed [m/s] and acceleration [m/s²] of a helix.
struct VerticalMotion {
  double height = 0;
  double speed = 0;
  double acceleration = 0;
};

/// A corner of a piecewise-linear height profile, rounded over `width` seconds centred on it: the
/// speed goes from `before` to `after` [m/s] along the minimum-jerk blend. `height` is the height the
/// linear profile has at the corner; `since` is the time from the corner [s], |since| < width/2.
VerticalMotion rounded_corner(double since, double width, double height, double before, double after) {
  const double x = since / width + 0.5;
  const MinJerkSample w = min_jerk(x);
  const double change = after - before;
  return {height - 0.5 * width * before + width * (before * x + change * w.integral), before + change * w.value,
          change * w.first_derivative / width};
}

/// Rise by `rise` over `rise_time` at constant speed, then hold; the stop is rounded over `turn`.
VerticalMotion rise_and_hold(double t, double rise_time, double rise, double turn) {
  const double rate = rise / rise_time;
  if (std::abs(t - rise_time) < 0.5 * turn) return rounded_corner(t - rise_time, turn, rise, rate, 0.0);
  if (t < rise_time) return {rate * t, rate, 0.0};
  return {rise, 0.0, 0.0};
}

/// Up by `rise` over `rise_time`, down again over the same time, forever (a triangle wave); the top
/// and bottom corners, except the start at t = 0, are rounded over `turn`.
VerticalMotion rise_and_fall(double t, double rise_time, double rise, double turn) {
  const double rate = rise / rise_time;
  const double cycle = 2.0 * rise_time;
  const double c = time_in_period(t, cycle);
  const double half = 0.5 * turn;
  if (std::abs(c - rise_time) < half) return rounded_corner(c - rise_time, turn, rise, rate, -rate);
  if (c > cycle - half) return rounded_corner(c - cycle, turn, 0.0, -rate, rate);
  if (c < half && t > half) return rounded_corner(c, turn, 0.0, -rate, rate);
  if (c < rise_time) return {rate * c, rate, 0.0};
  return {rise - rate * (c - rise_time), -rate, 0.0};
}

}  // namespace

std::span<const std::string_view> trajectory_kinds() { return kKinds; }

std::unique_ptr<Trajectory> make_trajectory(std::string_view kind) {
  if (kind == Circle::kKind) return std::make_unique<Circle>();
  if (kind == Helix::kKind) return std::make_unique<Helix>();
  if (kind == Point::kKind) return std::make_unique<Point>();
  if (kind == Waypoints::kKind) return std::make_unique<Waypoints>();
  if (kind == FigureEight::kKind) return std::make_unique<FigureEight>();
  std::ostringstream os;
  os << "must be one of";
  for (std::size_t i = 0; i < kKinds.size(); ++i) os << (i > 0 ? ", " : " ") << kKinds[i];
  os << ", got \"" << kind << "\"";
  throw TrajectoryError("kind", os.str());
}

// --- Circle ---------------------------------------------------------------------------------

Circle::Circle(const CircleParams& params) : params_(params) {
  require_finite(field_name(kKind, "centre"), params_.centre);
  validate_circle(kKind, params_.radius, params_.period, params_.phase);
}

ToolSample Circle::sample(double t) const {
  const CircleParams& p = params_;
  return circle_motion(p.centre, p.radius, p.period, p.phase, p.clockwise, t);
}

std::unique_ptr<Trajectory> Circle::clone() const { return std::make_unique<Circle>(*this); }

// --- Helix ----------------------------------------------------------------------------------

Helix::Helix(const HelixParams& params) : params_(params) {
  require_finite(field_name(kKind, "centre_xy"), params_.centre_xy);
  validate_circle(kKind, params_.radius, params_.period, params_.phase);
  require_finite(field_name(kKind, "z_start"), params_.z_start);
  require_in(field_name(kKind, "rise"), params_.rise, closed(-kMaxHelixRise, kMaxHelixRise, "m"));
  require_in(field_name(kKind, "turns"), params_.turns, left_open(0.0, kMaxHelixTurns, ""));
  const double half_turns = 2.0 * params_.turns;
  if (params_.after == HelixEnd::kRepeat && std::abs(half_turns - std::round(half_turns)) > 1e-9) {
    std::ostringstream os;
    os << "must be a multiple of 0.5 when the helix repeats, got " << params_.turns;
    throw TrajectoryError(field_name(kKind, "turns"), os.str());
  }
  require_in(field_name(kKind, "turn_time"), params_.turn_time, closed(0.0, kMaxDuration, "s"));
}

double Helix::turn_time() const { return std::min(params_.turn_time, rise_time()); }

ToolSample Helix::sample(double t) const {
  const HelixParams& p = params_;
  const Vec3 axis_start(p.centre_xy.x(), p.centre_xy.y(), p.z_start);
  ToolSample s = circle_motion(axis_start, p.radius, p.period, p.phase, p.clockwise, t);
  const VerticalMotion z = p.after == HelixEnd::kHold ? rise_and_hold(t, rise_time(), p.rise, turn_time())
                                                      : rise_and_fall(t, rise_time(), p.rise, turn_time());
  s.position.z() += z.height;
  s.velocity.z() = z.speed;
  s.acceleration.z() = z.acceleration;
  return s;
}

double Helix::coverage_time() const {
  // The rounded corner after the cycle's end (repeat) or before the top circle (hold) is included.
  const double half_turn = 0.5 * turn_time();
  return params_.after == HelixEnd::kRepeat ? 2.0 * rise_time() + half_turn : rise_time() + half_turn + params_.period;
}

std::unique_ptr<Trajectory> Helix::clone() const { return std::make_unique<Helix>(*this); }

// --- Point ----------------------------------------------------------------------------------

Point::Point(const PointParams& params) : params_(params) {
  require_finite(field_name(kKind, "position"), params_.position);
}

ToolSample Point::sample(double /*t*/) const { return {params_.position, Vec3::Zero(), Vec3::Zero()}; }

std::unique_ptr<Trajectory> Point::clone() const { return std::make_unique<Point>(*this); }

// --- Waypoints ------------------------------------------------------------------------------

Waypoints::Waypoints(WaypointsParams params) : params_(std::move(params)) {
  require_finite(field_name(kKind, "start"), params_.start);
  const std::size_t n = params_.points.size();
  if (n == 0 || n > WaypointsParams::kMaxPoints) {
    std::ostringstream os;
    os << "must hold 1 to " << WaypointsParams::kMaxPoints << " points, got " << n;
    throw TrajectoryError(field_name(kKind, "points"), os.str());
  }
  segment_starts_.reserve(n);
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Waypoint& w = params_.points[k];
    const std::string prefix = "points[" + std::to_string(k) + "].";
    require_finite(field_name(kKind, prefix + "position"), w.position);
    // at least a control period: a segment's acceleration goes as its distance over duration²
    require_in(field_name(kKind, prefix + "duration"), w.duration, closed(1e-3, kMaxDuration, "s"));
    require_in(field_name(kKind, prefix + "dwell"), w.dwell, closed(0.0, kMaxDuration, "s"));
    segment_starts_.push_back(t);
    t += w.duration + w.dwell;
  }
}

double Waypoints::arrival_time(std::size_t k) const { return segment_starts_.at(k) + params_.points[k].duration; }

double Waypoints::coverage_time() const { return arrival_time(params_.points.size() - 1); }

ToolSample Waypoints::sample(double t) const {
  // The last segment that has started by t (the first one for t before the start).
  const auto next = std::upper_bound(segment_starts_.begin(), segment_starts_.end(), t);
  const std::size_t k =
      next == segment_starts_.begin() ? 0 : static_cast<std::size_t>(next - segment_starts_.begin()) - 1;
  const Waypoint& target = params_.points[k];
  const Vec3& from = k == 0 ? params_.start : params_.points[k - 1].position;
  const Vec3 delta = target.position - from;
  const double duration = target.duration;
  const MinJerkSample s = min_jerk((t - segment_starts_[k]) / duration);
  return {from + delta * s.value, delta * (s.first_derivative / duration),
          delta * (s.second_derivative / (duration * duration))};
}

std::unique_ptr<Trajectory> Waypoints::clone() const { return std::make_unique<Waypoints>(*this); }

// --- FigureEight ----------------------------------------------------------------------------

FigureEight::FigureEight(const FigureEightParams& params) : params_(params) {
  require_finite(field_name(kKind, "centre"), params_.centre);
  require_in(field_name(kKind, "x_amplitude"), params_.x_amplitude, left_open(0.0, kMaxRadius, "m"));
  require_in(field_name(kKind, "y_amplitude"), params_.y_amplitude, left_open(0.0, kMaxRadius, "m"));
  validate_period(kKind, params_.period);
}

ToolSample FigureEight::sample(double t) const {
  const FigureEightParams& p = params_;
  const double omega = 2.0 * kPi / p.period;
  const double angle = omega * time_in_period(t, p.period);
  const double a = p.x_amplitude, b = p.y_amplitude;
  const double s1 = std::sin(angle), c1 = std::cos(angle);
  const double s2 = std::sin(2.0 * angle), c2 = std::cos(2.0 * angle);
  return {p.centre + Vec3(a * s1, b * s2, 0.0), omega * Vec3(a * c1, 2.0 * b * c2, 0.0),
          -omega * omega * Vec3(a * s1, 4.0 * b * s2, 0.0)};
}

std::unique_ptr<Trajectory> FigureEight::clone() const { return std::make_unique<FigureEight>(*this); }

}  // namespace psplab
