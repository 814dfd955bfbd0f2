#include "server/batch/run_score.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

namespace psplab {
namespace {

using nlohmann::json;

/// The ranking key of a score: (faulted, −fault time, RMS, max), compared lexicographically.
std::tuple<bool, double, double, double> rank_key(const json& score) {
  const json& fault = score.at("fault");
  return {!fault.is_null(), fault.is_null() ? 0.0 : -fault.at("time").get<double>(),
          score.at("tool_error_rms_mm").get<double>(), score.at("tool_error_max_mm").get<double>()};
}

}  // namespace

ScoreSetup score_setup(const Scenario& s) {
  ScoreSetup setup{s.simulation.control_period, s.duration, s.recovery_threshold, {}};
  for (const TimedChange& tc : s.timeline)
    if (tc.action.perturbs) setup.disturbance_times.push_back(tc.time);
  return setup;
}

RunScore::RunScore(ScoreSetup setup) : setup_(std::move(setup)) {
  for (const double t : setup_.disturbance_times) responses_.push_back({t, setup_.duration});
  for (std::size_t i = 0; i + 1 < responses_.size(); ++i) responses_[i].until = responses_[i + 1].time;
}

void RunScore::add(const Sample& x) {
  const double dt = setup_.control_period;
  ++samples_;
  sum_sq_tool_ += x.tool_error * x.tool_error;
  max_tool_ = std::max(max_tool_, x.tool_error);
  itae_ += x.time * kMmPerM * x.tool_error * dt;
  effort_ += x.torque.squaredNorm() * dt;
  for (int j = 0; j < 3; ++j) saturation_per_motor_[j] += x.saturated[j] ? dt : 0.0;
  if (std::find(x.saturated.begin(), x.saturated.end(), true) != x.saturated.end()) saturation_any_ += dt;
  for (DisturbanceResponse& r : responses_) {
    if (x.time < r.time || x.time >= r.until) continue;
    if (x.tool_error > r.peak) r.peak = x.tool_error, r.peak_time = x.time;
    if (x.tool_error > setup_.recovery_threshold) r.last_above = x.time;
  }
}

void RunScore::set_fault(std::string text, double time) {
  fault_text_ = std::move(text);
  fault_time_ = time;
}

std::optional<double> RunScore::recovery_time(std::size_t i) const {
  const DisturbanceResponse& r = responses_.at(i);
  const double dt = setup_.control_period;
  if (r.last_above >= r.until - dt) return std::nullopt;  // above the threshold at the window's end
  return std::max(0.0, r.last_above + dt - r.time);
}

json RunScore::score_json() const {
  json recoveries = json::array();
  for (std::size_t i = 0; i < responses_.size(); ++i) {
    const std::optional<double> t = recovery_time(i);
    recoveries.push_back({{"time", responses_[i].time}, {"recovery_time_s", t ? json(*t) : json(nullptr)}});
  }
  const double n = static_cast<double>(std::max(1L, samples_));
  return {{"tool_error_rms_mm", kMmPerM * std::sqrt(sum_sq_tool_ / n)},
          {"tool_error_max_mm", kMmPerM * max_tool_},
          {"itae", itae_},
          {"control_effort", effort_},
          {"saturation_time_s", saturation_any_},
          {"fault", fault_text_ ? json{{"text", *fault_text_}, {"time", fault_time_}} : json(nullptr)},
          {"time_in_fault_s", fault_text_ ? setup_.duration - fault_time_ : 0.0},
          {"recoveries", recoveries},
          {"duration_s", setup_.duration}};
}

bool ranks_before(const json& a, const json& b) { return rank_key(a) < rank_key(b); }

}  // namespace psplab
