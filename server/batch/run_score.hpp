#pragma once
// The score of one run: how well the tool tip followed its path, what it cost, and how the run
// came through its disturbances. One accumulator, fed one Sample per step, for every run that is
// scored: `psplab run` (summary.json's "score") and the live classroom challenge. No I/O.
//
// score_json() gives (SI units unless the key says otherwise; sums are over the steps run, each
// step standing for one control period dt, with t its sample's time):
//   tool_error_rms_mm   √(mean of |e_tool|²) over the steps [mm]
//   tool_error_max_mm   max |e_tool| [mm]
//   itae                Σ t·|e_tool|·dt ≈ ∫ t·|e_tool| dt [mm·s²]
//   control_effort      Σ (τ₁² + τ₂² + τ₃²)·dt ≈ ∫ Σᵢ τᵢ² dt of the commanded torques [N²·m²·s]
//   saturation_time_s   time during which any motor's command was clipped at ±torque_max [s]
//   fault               null, or {"text": what stopped the run, "time": when [s]}
//   time_in_fault_s     duration_s − fault.time when the run faulted, else 0 [s]
//   recoveries          [{"time" [s], "recovery_time_s" [s] or null}], one per perturbing timeline
//                       entry (disturbance, payload, friction, fault), in time order; see
//                       DisturbanceResponse
//   duration_s          the run's planned length [s]
// Under modelled loop timing the same scenario gives a bit-identical score.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "server/io/scenario.hpp"

namespace psplab {

/// Millimetres per metre: the scores' lengths are in mm.
inline constexpr double kMmPerM = 1e3;

/// What a score needs to know of its run besides the samples.
struct ScoreSetup {
  double control_period = 1e-3;           ///< dt, the time each sample stands for [s]
  double duration = 0;                    ///< the run's planned length [s]
  double recovery_threshold = 2e-5;       ///< tool error below which the robot counts as recovered [m]
  std::vector<double> disturbance_times;  ///< of the perturbing timeline entries, ascending [s]
};

/// The setup of a run of `scenario`: its control period, duration, recovery threshold and the
/// times of its perturbing timeline entries (Action::perturbs).
ScoreSetup score_setup(const Scenario& scenario);

/// The response to one perturbing timeline entry, over its window [time, until): until the next
/// perturbation or the end of the run.
struct DisturbanceResponse {
  double time = 0;         ///< of the perturbation [s]
  double until = 0;        ///< end of its window: the next perturbation or the run's duration [s]
  double peak = 0;         ///< largest tool error in the window [m]
  double peak_time = 0;    ///< when it was reached [s]
  double last_above = -1;  ///< start of the last step in the window above the threshold [s] (−1: none)
};

/// Accumulates the score of one run, one sample per step.
class RunScore {
 public:
  explicit RunScore(ScoreSetup setup);

  /// Adds the sample of one step run (Simulation::last_sample() after a step that returned true).
  void add(const Sample& x);
  /// Records that the run stopped at a fault at simulated `time` [s] (Simulation::time() after the
  /// step that faulted) with `text` (Simulation::fault_text()).
  void set_fault(std::string text, double time);

  /// Largest tool error so far [m].
  double tool_error_max() const { return max_tool_; }
  /// Time each motor's command was clipped at ±torque_max [s].
  const Vec3& saturation_time_per_motor() const { return saturation_per_motor_; }
  /// One response per ScoreSetup::disturbance_times, in that order.
  const std::vector<DisturbanceResponse>& responses() const { return responses_; }
  /// Recovery time of response `i` [s]: from the perturbation to the end of the last step above the
  /// threshold (0 if the error never exceeded it); nullopt if it did not settle, i.e. if the last
  /// step of its window was above the threshold (a run that faulted is judged on the steps it ran).
  std::optional<double> recovery_time(std::size_t i) const;

  /// The score object of the file comment.
  nlohmann::json score_json() const;

 private:
  ScoreSetup setup_;
  std::vector<DisturbanceResponse> responses_;
  long samples_ = 0;
  double sum_sq_tool_ = 0;                    ///< Σ |e_tool|² [m²]
  double max_tool_ = 0;                       ///< [m]
  double itae_ = 0;                           ///< [mm·s²]
  double effort_ = 0;                         ///< [N²·m²·s]
  double saturation_any_ = 0;                 ///< [s]
  Vec3 saturation_per_motor_ = Vec3::Zero();  ///< [s]
  std::optional<std::string> fault_text_;
  double fault_time_ = 0;  ///< [s], when fault_text_ is set
};

/// The ranking of scores (score_json() objects), best first: a strict weak order for std::sort.
/// A run without a fault ranks before one with a fault, and of two faulted runs the later fault
/// ranks first; then the lower tool_error_rms_mm ranks first, ties broken by the lower
/// tool_error_max_mm. Scores equal in all four rank neither before the other.
bool ranks_before(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace psplab
