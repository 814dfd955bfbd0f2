#include "server/report/runs.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>

#include "server/batch/scenario_run.hpp"
#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

constexpr std::size_t kReplaySteps = 1000;

TracePoint point_of(const Sample& s) {
  return {s.time,         s.tool_desired, s.tool_actual, s.tool_error, s.angle_desired,
          s.angle_actual, s.angle_error,  s.torque,      s.rules};
}

/// The first, middle and last of a list.
json three_of(const json& values) {
  if (values.size() <= 3) return values;
  return json::array({values.front(), values[values.size() / 2], values.back()});
}

}  // namespace

json shorten_scenario(json s, double cap) {
  s["duration"] = std::min(s.value("duration", cap), cap);
  if (s.contains("output") && s["output"].contains("windows")) {
    json kept = json::array();
    for (json w : s["output"]["windows"]) {
      if (w["from"].get<double>() >= cap) continue;
      w["to"] = std::min(w["to"].get<double>(), cap);
      kept.push_back(w);
    }
    s["output"]["windows"] = kept;
  }
  if (s.contains("timeline")) {
    json kept = json::array();
    for (const json& e : s["timeline"])
      if (e["time"].get<double>() <= cap) kept.push_back(e);
    s["timeline"] = kept;
  }
  return s;
}

json quicken_sweep(json sweep, const std::filesystem::path& dir, double cap) {
  if (sweep.contains("base_file")) {
    sweep["base"] = read_json_file(dir / sweep["base_file"].get<std::string>(), "base_file");
    sweep.erase("base_file");
  }
  sweep["base"] = shorten_scenario(sweep["base"], cap);
  for (json& p : sweep["parameters"]) {
    if (p.contains("values")) p["values"] = three_of(p["values"]);
    if (p.contains("range") && p["range"].contains("steps"))
      p["range"]["steps"] = std::min(3, p["range"]["steps"].get<int>());
    if (p.contains("generate") && p.contains("range"))
      p["range"]["to"] = p["range"]["from"].get<double>() + 2;  // whole seeds
  }
  if (sweep.contains("samples")) sweep["samples"] = std::min(8, sweep["samples"].get<int>());
  return sweep;
}

RecordedRun record_run(const Scenario& scenario, int decimation, double zoom_until) {
  RecordedRun r;
  double rule_sum = 0;
  long steps = 0;
  std::vector<std::pair<Vec3, Vec3>> errors;
  r.summary = run_scenario(scenario, std::nullopt, [&](const Simulation& sim) {
    const Sample& s = sim.last_sample();
    if (steps % decimation == 0) r.trace.push_back(point_of(s));
    if (s.time <= zoom_until) r.zoom.push_back(point_of(s));
    rule_sum += s.rules[0] + s.rules[1] + s.rules[2];
    errors.emplace_back(s.angle_error, s.rate_error);
    if (errors.size() > 2 * kReplaySteps) errors.erase(errors.begin(), errors.end() - kReplaySteps);
    ++steps;
    if (steps == static_cast<long>(std::llround(scenario.duration / scenario.simulation.control_period)) || sim.fault())
      for (int j = 0; j < 3; ++j) r.final_controllers[j] = sim.controller(j).clone();
  });
  // A run stopped by a fault never reaches its last step: take the controllers where it stopped.
  if (!r.final_controllers[0]) {
    Simulation replay = make_simulation(scenario);
    while (replay.step()) {
    }
    for (int j = 0; j < 3; ++j) r.final_controllers[j] = replay.controller(j).clone();
  }
  r.mean_rules = steps ? rule_sum / static_cast<double>(steps) : 0.0;
  const std::size_t keep = std::min(errors.size(), kReplaySteps);
  r.last_errors.assign(errors.end() - static_cast<std::ptrdiff_t>(keep), errors.end());
  return r;
}

ControlTiming time_final_controllers(const RecordedRun& run, int repetitions) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> means;
  ControlTiming t;
  JointSignals in;
  for (int rep = 0; rep < repetitions; ++rep) {
    std::array<std::unique_ptr<JointController>, 3> c;
    for (int j = 0; j < 3; ++j) c[j] = run.final_controllers[j]->clone();
    double total = 0;
    for (const auto& [e, de] : run.last_errors) {
      const auto begin = Clock::now();
      for (int j = 0; j < 3; ++j) {
        in.angle_ref = e[j];  // the controllers see only e = ref − angle and ė = rate_ref − rate
        in.rate_ref = de[j];
        c[j]->update(in);
      }
      const double ns = std::chrono::duration<double, std::nano>(Clock::now() - begin).count();
      total += ns;
      t.max_ns = std::max(t.max_ns, ns);
    }
    means.push_back(total / static_cast<double>(std::max<std::size_t>(1, run.last_errors.size())));
  }
  std::sort(means.begin(), means.end());
  t.mean_ns = means.empty() ? 0.0 : means[means.size() / 2];
  return t;
}

}  // namespace psplab
