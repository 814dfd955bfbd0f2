#include "engine/trajectory_blend.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "engine/min_jerk.hpp"
#include "engine/trajectory_checks.hpp"

namespace psplab {

using namespace trajectory_checks;

// --- RampIn ---------------------------------------------------------------------------------

RampIn::RampIn(std::unique_ptr<Trajectory> inner, double ramp_time) : inner_(std::move(inner)), ramp_time_(ramp_time) {
  if (!inner_) throw TrajectoryError("ramp_in.inner", "must be a trajectory, got null");
  require_in("ramp_in.ramp_time", ramp_time_, left_open(0.0, kMaxDuration, "s"));
}

ToolSample RampIn::sample(double t) const {
  const double T = ramp_time_;
  const MinJerkSample s = min_jerk(t / T);
  const double warped_time = T * s.integral;         // τ
  const double warp_rate = s.value;                  // τ̇
  const double warp_accel = s.first_derivative / T;  // τ̈
  const ToolSample in = inner_->sample(warped_time);
  return {in.position, in.velocity * warp_rate, in.acceleration * (warp_rate * warp_rate) + in.velocity * warp_accel};
}

double RampIn::coverage_time() const { return std::max(ramp_time_, inner_->coverage_time() + 0.5 * ramp_time_); }

std::unique_ptr<Trajectory> RampIn::clone() const { return std::make_unique<RampIn>(inner_->clone(), ramp_time_); }

// --- Transition -----------------------------------------------------------------------------

Transition::Transition(std::shared_ptr<const Trajectory> from, double from_time, std::shared_ptr<const Trajectory> to,
                       double duration)
    : from_(std::move(from)), from_time_(from_time), to_(std::move(to)), duration_(duration), depth_(1) {
  if (!from_) throw TrajectoryError("transition.from", "must be a trajectory, got null");
  if (!to_) throw TrajectoryError("transition.to", "must be a trajectory, got null");
  require_in("transition.from_time", from_time_, closed(0.0, std::numeric_limits<double>::max(), "s"));
  require_in("transition.duration", duration_, left_open(0.0, kMaxDuration, "s"));
  if (const auto* inner = dynamic_cast<const Transition*>(from_.get())) depth_ = inner->depth() + 1;
  if (depth_ > kMaxDepth) {
    std::ostringstream os;
    os << "a trajectory change may start at most " << kMaxDepth
       << " deep inside earlier changes that are still blending in; wait for them to finish";
    throw TrajectoryError("transition.depth", os.str());
  }
}

ToolSample Transition::sample(double t) const {
  const ToolSample b = to_->sample(t);
  if (t >= duration_) return b;
  const ToolSample a = from_->sample(from_time_ + t);
  const MinJerkSample w = min_jerk(t / duration_);
  const double w1 = w.first_derivative / duration_;                 // ẇ
  const double w2 = w.second_derivative / (duration_ * duration_);  // ẅ
  const Vec3 dp = b.position - a.position;
  const Vec3 dv = b.velocity - a.velocity;
  return {a.position + w.value * dp, a.velocity + w.value * dv + w1 * dp,
          a.acceleration + w.value * (b.acceleration - a.acceleration) + 2.0 * w1 * dv + w2 * dp};
}

std::unique_ptr<Trajectory> Transition::clone() const { return std::make_unique<Transition>(*this); }

}  // namespace psplab
