#pragma once
// Trajectories made of other trajectories (docs/model.md §4): RampIn starts one at rest, Transition
// joins a running one onto a new one without a step. Both keep position, velocity and acceleration
// continuous, so the joint references stay smooth through a start or a change.
#include <memory>
#include <string_view>

#include "engine/trajectory.hpp"

namespace psplab {

/// Wraps a trajectory so that it starts at rest and reaches the inner speed over ramp_time T.
///
/// Time warp τ(t) with τ̇ = s(t/T), the minimum-jerk blend: τ̇ rises smoothly from 0 to 1,
/// τ(0) = 0, τ(T) = T/2, then τ = t − T/2. So p = inner.p(τ), v = inner.v(τ)·τ̇,
/// a = inner.a(τ)·τ̇² + inner.v(τ)·τ̈, continuous in acceleration at t = 0 and t = T; after the
/// ramp the output equals the inner trajectory delayed by T/2.
class RampIn final : public Trajectory {
 public:
  /// `inner` must not be null; ramp_time [s] in (0, 3600].
  RampIn(std::unique_ptr<Trajectory> inner, double ramp_time);

  const Trajectory& inner() const { return *inner_; }
  double ramp_time() const { return ramp_time_; }

  /// The inner trajectory's kind: the ramp modifies the timing, not the shape.
  std::string_view kind() const override { return inner_->kind(); }
  ToolSample sample(double t) const override;
  /// The time at which τ reaches the inner coverage time c: c + T/2, but at least T.
  double coverage_time() const override;
  std::unique_ptr<Trajectory> clone() const override;

 private:
  std::unique_ptr<Trajectory> inner_;
  double ramp_time_;
};

// ---------------------------------------------------------------------------------------------

/// Joins a running trajectory onto a new one without a step (docs/model.md §4: a trajectory changed during a
/// run). Over [0, T] the output is (1 − w)·from(from_time + t) + w·to(t) with the minimum-jerk weight
/// w = s(t/T): w, ẇ and ẅ vanish at both ends, so position, velocity and acceleration are continuous
/// with `from` at t = 0 and with `to` at t = T; after T the output is `to` itself.
class Transition final : public Trajectory {
 public:
  /// Transitions nested inside `from` (a change during a change) at most this deep.
  static constexpr int kMaxDepth = 4;

  /// `from` continues from its own time `from_time` [s ≥ 0]; duration T [s] in (0, 3600].
  /// Throws TrajectoryError for a null trajectory, a bad time, or nesting deeper than kMaxDepth.
  Transition(std::shared_ptr<const Trajectory> from, double from_time, std::shared_ptr<const Trajectory> to,
             double duration);

  const std::shared_ptr<const Trajectory>& from() const { return from_; }
  /// The time [s] of `from` at which the blend starts.
  double from_time() const { return from_time_; }
  const std::shared_ptr<const Trajectory>& to() const { return to_; }
  double duration() const { return duration_; }
  /// 1 + the depth of `from` when it is itself a Transition.
  int depth() const { return depth_; }

  /// The new trajectory's kind.
  std::string_view kind() const override { return to_->kind(); }
  ToolSample sample(double t) const override;
  /// The blend plus the new trajectory's coverage after it: T + to.coverage_time().
  double coverage_time() const override { return duration_ + to_->coverage_time(); }
  std::unique_ptr<Trajectory> clone() const override;

 private:
  std::shared_ptr<const Trajectory> from_;
  double from_time_;
  std::shared_ptr<const Trajectory> to_;
  double duration_;
  int depth_;
};

}  // namespace psplab
