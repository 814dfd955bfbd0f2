#include "server/batch/scenario_run.hpp"

#include <chrono>
#include <cmath>
#include <fstream>

#include "server/batch/run_score.hpp"
#include "server/io/json_input.hpp"
#include "server/io/recording_mcap.hpp"
#include "server/io/rules_json.hpp"
#include "server/io/samples_csv.hpp"

namespace psplab {
namespace {

using nlohmann::json;

/// Running statistics of one analysis window.
struct WindowStats {
  const ReportWindow* window;
  double sum_sq_tool = 0, max_tool = 0;
  Vec3 sum_sq_angle = Vec3::Zero();
  long samples = 0;
};

/// One step, timed as the live loop times it: the engine reads no clock, so the controller's half
/// (the changes due, sense, reference, control) is measured here on the steady clock and handed to
/// the second half. The time is the summary's compute_time_us and, with loop_timing measured, the
/// next step's Δt in C_t; with the default modelled timing the run does not depend on it.
bool timed_step(Simulation& sim) {
  using Clock = std::chrono::steady_clock;
  const auto begin = Clock::now();
  return sim.step_control() && sim.step_plant(std::chrono::duration<double>(Clock::now() - begin).count());
}

Simulation cold_start_learning(const Scenario& s) {
  Simulation sim(s.robot, s.simulation, s.trajectory, s.controller);
  for (const auto& [name, value] : s.controller_params) sim.apply(SetControllerParam{name, value, -1});
  for (const TimedChange& tc : s.timeline)
    for (const Change& c : tc.action.changes) sim.schedule(tc.time, c);
  const auto steps = static_cast<long>(std::llround(s.warm_start.learn_for / s.simulation.control_period));
  for (long k = 0; k < steps && timed_step(sim);) ++k;
  return sim;
}

}  // namespace

Simulation make_simulation(const Scenario& s, std::vector<ChangeRecord>* changes) {
  std::optional<std::array<RuleSet, 3>> rules = s.warm_start.rules;
  if (s.warm_start.learn_for > 0) {
    const Simulation learner = cold_start_learning(s);
    rules.emplace();
    for (int j = 0; j < 3; ++j) (*rules)[j] = learner.controller(j).export_rules();
  }
  Simulation sim(s.robot, s.simulation, s.trajectory, s.controller);
  const auto apply = [&](const Change& c) {
    sim.apply(c);
    if (changes) changes->push_back({0, 0.0, sim.describe(c)});
  };
  for (const auto& [name, value] : s.controller_params) apply(SetControllerParam{name, value, -1});
  if (rules) {
    if (s.warm_start.reset_integral)
      for (RuleSet& r : *rules) r.integral = 0.0;
    apply(LoadRules{*rules});
  }
  for (const TimedChange& tc : s.timeline)
    for (const Change& c : tc.action.changes) sim.schedule(tc.time, c);
  return sim;
}

json run_scenario(const Scenario& s, const std::optional<std::filesystem::path>& out_dir, const StepObserver& observe,
                  int robot, std::array<RuleSet, 3>* final_rules_out) {
  std::vector<ChangeRecord> change_log;  // the run's recorder of changes, beside the step
  Simulation sim = make_simulation(s, &change_log);
  std::ofstream csv, mcap;
  std::optional<RecordingWriter> recording;  // run.mcap, beside samples.csv at its decimation
  if (out_dir) {
    std::error_code error;
    std::filesystem::create_directories(*out_dir, error);
    if (error) throw InputError("--out", "cannot create '" + out_dir->string() + "': " + error.message());
    csv.open(*out_dir / "samples.csv");
    if (!csv) throw InputError("--out", "cannot write '" + (*out_dir / "samples.csv").string() + "'");
    write_samples_csv_header(csv);
    mcap.open(*out_dir / "run.mcap", std::ios::binary);
    if (!mcap) throw InputError("--out", "cannot write '" + (*out_dir / "run.mcap").string() + "'");
    recording.emplace(mcap, sim.model(), kSampleFieldNames);
    recording->add_robot(robot, {{"decimation", std::to_string(s.decimation) + " from step 0"},
                                 {"control_period", std::to_string(s.simulation.control_period) + " s"}});
  }

  std::vector<WindowStats> windows;
  for (const ReportWindow& w : s.windows) windows.push_back({&w});
  RunScore score(score_setup(s));

  const double period = s.simulation.control_period;
  const auto total_steps = static_cast<long>(std::llround(s.duration / period));
  Vec3 max_torque = Vec3::Zero();
  std::array<int, 3> added{}, pruned{};
  double compute_sum = 0, compute_max = 0;
  double last_rule_change = 0;
  json rules_over_time = json::array();
  std::array<int, 3> previous_rules{-1, -1, -1};
  long done = 0;
  for (; done < total_steps; ++done) {
    const bool stepped = timed_step(sim);
    change_log.insert(change_log.end(), sim.last_changes().begin(), sim.last_changes().end());
    if (!stepped) break;
    const Sample& x = sim.last_sample();
    if (observe) observe(sim);
    if (csv.is_open() && done % s.decimation == 0) {
      const auto now = std::chrono::steady_clock::now().time_since_epoch();
      const StampedSample stamped{robot, std::chrono::duration_cast<std::chrono::nanoseconds>(now).count(), x};
      write_samples_csv_row(csv, stamped);
      recording->add_sample(stamped);
    }
    if (recording) {
      for (const ChangeRecord& c : sim.last_changes()) recording->add_event(c.time, 2, "change_applied", c.what);
      for (const SimulationEvent& e : sim.last_events())
        if (e.event.kind == ControllerEventKind::rule_added)
          recording->add_event(e.time, 2, "rule_added", "joint " + std::to_string(e.joint + 1) + ": a rule added");
    }
    score.add(x);
    for (WindowStats& w : windows) {
      if (x.time < w.window->from || x.time > w.window->to) continue;
      w.sum_sq_tool += x.tool_error * x.tool_error;
      w.max_tool = std::max(w.max_tool, x.tool_error);
      w.sum_sq_angle += x.angle_error.cwiseAbs2();
      ++w.samples;
    }
    max_torque = max_torque.cwiseMax(x.torque.cwiseAbs());
    for (const SimulationEvent& e : sim.last_events()) {
      if (e.event.kind == ControllerEventKind::rule_added) ++added[e.joint], last_rule_change = e.time;
      if (e.event.kind == ControllerEventKind::rule_pruned) ++pruned[e.joint], last_rule_change = e.time;
    }
    if (x.rules != previous_rules) {
      rules_over_time.push_back({{"time", x.time}, {"rules", x.rules}});
      previous_rules = x.rules;
    }
    compute_sum += x.compute_time;
    compute_max = std::max(compute_max, x.compute_time);
  }

  json window_json = json::array();
  for (const WindowStats& w : windows) {
    const double n = static_cast<double>(std::max(1L, w.samples));
    window_json.push_back({{"name", w.window->name},
                           {"from", w.window->from},
                           {"to", w.window->to},
                           {"samples", w.samples},
                           {"tool_error_rms_mm", kMmPerM * std::sqrt(w.sum_sq_tool / n)},
                           {"tool_error_max_mm", kMmPerM * w.max_tool},
                           {"angle_error_rms_rad", to_json((w.sum_sq_angle / n).cwiseSqrt())}});
  }
  if (sim.fault()) score.set_fault(sim.fault_text(), sim.time());
  if (recording) {
    if (sim.fault()) recording->add_event(sim.time(), 4, "fault", sim.fault_text());
    recording->finish();
  }
  json response_json = json::array();
  std::size_t i = 0;
  for (const TimedChange& tc : s.timeline) {
    if (!tc.action.perturbs) continue;
    const DisturbanceResponse& r = score.responses()[i];
    const std::optional<double> recovery = score.recovery_time(i++);
    response_json.push_back({{"time", r.time},
                             {"action", tc.action.key},
                             {"peak_error_mm", kMmPerM * r.peak},
                             {"peak_time", r.peak_time},
                             {"threshold_mm", kMmPerM * s.recovery_threshold},
                             {"recovered", recovery.has_value()},
                             {"recovery_time_s", recovery ? json(*recovery) : json(nullptr)}});
  }
  std::array<RuleSet, 3> final_rules;
  std::array<int, 3> final_count{};
  for (int j = 0; j < 3; ++j) {
    final_rules[j] = sim.controller(j).export_rules();
    final_count[j] = static_cast<int>(final_rules[j].rules.size());
  }
  json changes = json::array();
  for (const ChangeRecord& c : change_log) changes.push_back({{"step", c.step}, {"time", c.time}, {"what", c.what}});
  const double steps_run = static_cast<double>(std::max(1L, done));
  json summary = {
      {"scenario", s.name},
      {"controller", s.controller},
      {"duration", s.duration},
      {"steps", done},
      {"completed", done == total_steps},
      {"fault", sim.fault() ? json(sim.fault_text()) : json(nullptr)},
      {"windows", window_json},
      {"tool_error_max_mm", kMmPerM * score.tool_error_max()},
      {"torque",
       {{"max_abs", to_json(max_torque)},
        {"limit", s.robot->params().torque_max},
        {"saturation_time_s", to_json(score.saturation_time_per_motor())}}},
      {"rules",
       {{"final", final_count},
        {"added", added},
        {"pruned", pruned},
        {"last_change_time", last_rule_change},
        {"over_time", rules_over_time}}},
      {"disturbance_responses", response_json},
      {"compute_time_us", {{"mean", 1e6 * compute_sum / steps_run}, {"max", 1e6 * compute_max}}},
      {"changes", changes},
      {"score", score.score_json()},
  };
  if (final_rules_out) *final_rules_out = final_rules;
  if (out_dir) {
    std::ofstream(*out_dir / "summary.json") << summary.dump(2) << "\n";
    std::ofstream(*out_dir / "rules.json") << rule_sets_to_json(final_rules).dump(2) << "\n";
  }
  return summary;
}

}  // namespace psplab
