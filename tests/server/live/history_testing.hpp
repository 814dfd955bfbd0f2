#pragma once
// A sample source for the history tests: real SampleRings, one per robot, filled by hand with
// samples whose values follow from their step.
#include <map>
#include <memory>

#include "server/live/session_history.hpp"

namespace psplab::live::testing {

/// A sample at `step` (tool error step·1e-9 m, Θ_ref about the home angle, rules step % 7).
inline Sample history_sample(std::int64_t step) {
  Sample s;
  s.step = step;
  s.time = static_cast<double>(step) * 1e-3;
  s.tool_error = static_cast<double>(step) * 1e-9;
  s.angle_desired = Vec3::Constant(157 + 1e-4 * static_cast<double>(step % 1000));
  s.angle_error = Vec3::Constant(1e-6);
  s.torque = Vec3(0.01, 0.02, 0.03);
  s.rules = {static_cast<int>(step % 7), 1, 1};
  return s;
}

class RingSource final : public SampleSource {
 public:
  explicit RingSource(std::size_t capacity = 1u << 12) : capacity_(capacity) {}

  /// Starts a run of `robot` at `first_step` (adds the robot if it is new).
  void begin_run(RobotId robot, std::int64_t first_step = 0) {
    auto& ring = rings_[robot];
    if (!ring) ring = std::make_unique<SampleRing>(capacity_);
    ring->begin_run(robot, first_step);
    next_[robot] = first_step;
  }
  /// Publishes the robot's next `n` steps.
  void step(RobotId robot, std::int64_t n) {
    for (std::int64_t k = 0; k < n; ++k) rings_.at(robot)->push(history_sample(next_[robot]++), 0);
  }
  void remove(RobotId robot) {
    rings_.erase(robot);
    next_.erase(robot);
  }

  std::vector<RobotId> robots() const override {
    std::vector<RobotId> ids;
    for (const auto& [id, ring] : rings_) ids.push_back(id);
    return ids;
  }
  RingRead copy_since(RobotId robot, std::int64_t since, std::vector<StampedSample>& out,
                      std::size_t max) const override {
    const auto it = rings_.find(robot);
    if (it == rings_.end()) return RingRead{0, since, 0, 0};
    return it->second->copy_since(since, out, max);
  }

 private:
  std::size_t capacity_;
  std::map<RobotId, std::unique_ptr<SampleRing>> rings_;
  std::map<RobotId, std::int64_t> next_;
};

/// The steps of `rows`.
inline std::vector<std::int64_t> steps(const std::vector<TierRow>& rows) {
  std::vector<std::int64_t> out;
  for (const TierRow& r : rows) out.push_back(r.step);
  return out;
}

/// True when the steps go up by exactly `stride` from the first to the last.
inline bool contiguous(const std::vector<TierRow>& rows, std::int64_t stride) {
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].step - rows[i - 1].step != stride) return false;
  return true;
}

}  // namespace psplab::live::testing
