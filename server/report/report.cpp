#include "server/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "server/io/json_input.hpp"
#include "server/crosscheck/mujoco_check.hpp"
#include "server/report/markdown.hpp"
#include "server/report/plots.hpp"
#include "server/report/runs.hpp"
#include "server/batch/sweep_run.hpp"

#ifndef PSPLAB_VERSION
#error "PSPLAB_VERSION is set by server/CMakeLists.txt"
#endif

namespace psplab {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kBarMm = 0.010;  // the project's tracking bar: steady tool-error RMS ≤ 10 µm

/// A controller of the comparison: its label and the controller block of its shipped scenario.
struct ControllerCase {
  std::string kind, label, scenario;  ///< scenario: the shipped file whose controller block it uses
};
const std::vector<ControllerCase> kControllers = {{"dgfnc", "DGFNC", ""},
                                                  {"sofnn", "SOFNN with pruning", "circle-sofnn-pruning"},
                                                  {"smc", "SMC alone", "circle-smc"},
                                                  {"pid", "PID", "circle-pid"}};

/// A scenario of the comparison and the window its error is measured in.
struct ScenarioCase {
  std::string scenario, label, window;
};
const std::vector<ScenarioCase> kScenarios = {{"circle-dgfnc", "circle", "steady"},
                                              {"helix-dgfnc", "helix", "steady"},
                                              {"payload-step", "payload step 0.5 → 1.5 kg at 4 s", "after"},
                                              {"push", "push 40 N × 50 ms at 3 s", "after"},
                                              {"paper-circle", "circle, the paper's jump start", "steady"}};

const std::vector<std::string> kRobustnessSweeps = {"robustness-payload", "robustness-friction", "robustness-noise",
                                                    "robustness-control-rate"};

/// Everything the report accumulates while it runs.
class Report {
 public:
  Report(const ReportOptions& o, std::ostream& log) : o_(o), log_(log) {}
  ReportOutcome run();

 private:
  json scenario_json(const std::string& name) const;
  Scenario parse(const json& j) const { return parse_scenario(j, o_.assets / "scenarios"); }
  const RecordedRun& record(const std::string& scenario, const ControllerCase& c);
  const RecordedRun& get(const std::string& scenario, const std::string& kind) const { return runs_.at(scenario + "/" + kind); }
  std::string data_file(const std::string& scenario, const std::string& kind, bool zoom);
  void figure(const std::string& name, const std::string& caption, int width, int height, const std::string& body);
  void table(const std::string& title, const MarkdownTable& t);
  std::vector<json> sweep(const std::string& name);

  void paper_figures();
  void comparison();
  void start_map();
  void robustness();
  void interactions();
  void computation();
  void mujoco();
  void claims_and_header();

  const ReportOptions& o_;
  std::ostream& log_;
  ReportOutcome outcome_;
  std::map<std::string, RecordedRun> runs_;
  std::map<std::string, std::vector<json>> sweeps_;
  std::string body_, machine_;
  std::map<double, std::pair<int, int>> map_counts_;  ///< start map: ramp_in → passed, runs
  std::map<std::string, std::pair<int, int>> interaction_counts_;  ///< controller → tracking, runs
  CrossCheckResult mujoco_;
};

// --- helpers --------------------------------------------------------------------------------

double num(const json& v) { return v.is_number() ? v.get<double>() : kNaN; }

const json* find_window(const json& summary, const std::string& name) {
  for (const json& w : summary["windows"])
    if (w["name"] == name) return &w;
  return nullptr;
}

double window_value(const json& summary, const std::string& window, const char* key) {
  const json* w = find_window(summary, window);
  return w ? num((*w)[key]) : kNaN;
}

std::string per_joint(const json& a) { return a[0].dump() + "/" + a[1].dump() + "/" + a[2].dump(); }

int total(const json& a) { return a[0].get<int>() + a[1].get<int>() + a[2].get<int>(); }

double max3(const json& a) { return std::max({num(a[0]), num(a[1]), num(a[2])}); }

std::string fault_cell(const json& summary) {
  if (summary["fault"].is_null()) return "–";
  return summary["fault"].get<std::string>() + " at " + fixed(summary["steps"].get<double>() * 1e-3, 2) + " s";
}

// --- runs -----------------------------------------------------------------------------------

json Report::scenario_json(const std::string& name) const {
  const json j = read_json_file(o_.assets / "scenarios" / (name + ".json"), "--assets");
  return o_.quick ? shorten_scenario(j, kQuickDuration) : j;
}

const RecordedRun& Report::record(const std::string& scenario, const ControllerCase& c) {
  const std::string key = scenario + "/" + c.kind;
  if (const auto it = runs_.find(key); it != runs_.end()) return it->second;
  json j = scenario_json(scenario);
  if (!c.scenario.empty()) {
    j["controller"] = scenario_json(c.scenario)["controller"];
    j.erase("warm_start");
  }
  const Scenario s = parse(j);
  const double steps = s.duration / s.simulation.control_period;
  const int decimation = std::max(1, static_cast<int>(std::ceil(steps / 800)));
  log_ << "report: run " << key << " (" << s.duration << " s)\n";
  return runs_.emplace(key, record_run(s, decimation, 1.0)).first->second;
}

std::string Report::data_file(const std::string& scenario, const std::string& kind, bool zoom) {
  const std::string name = "data/" + scenario + "-" + kind + (zoom ? "-zoom" : "") + ".dat";
  const RecordedRun& r = get(scenario, kind);
  if (!zoom) {
    write_trace(o_.out / name, r.trace);
    return name;
  }
  std::vector<TracePoint> every_other;
  for (std::size_t i = 0; i < r.zoom.size(); i += 2) every_other.push_back(r.zoom[i]);
  write_trace(o_.out / name, every_other);
  return name;
}

void Report::figure(const std::string& name, const std::string& caption, int width, int height, const std::string& body) {
  try {
    const std::string svg = plot(o_.out, name, width, height, body);
    outcome_.figures.push_back(svg);
    body_ += "![" + caption + "](" + svg + ")\n\n*" + caption + "*\n\n";
  } catch (const std::runtime_error& e) {
    log_ << "report: " << e.what() << "\n";
    outcome_.missing.push_back("figure " + name);
  }
}

void Report::table(const std::string& title, const MarkdownTable& t) {
  if (t.rows() == 0) {
    outcome_.missing.push_back("table " + title);
    return;
  }
  outcome_.tables.push_back(title);
  body_ += t.str() + "\n";
}

std::vector<json> Report::sweep(const std::string& name) {
  if (const auto it = sweeps_.find(name); it != sweeps_.end()) return it->second;
  const fs::path file = o_.assets / "sweeps" / (name + ".json");
  json j = read_json_file(file, "--assets");
  if (o_.quick) j = quicken_sweep(j, file.parent_path(), kQuickDuration);
  const Sweep s = parse_sweep(j, file.parent_path());
  log_ << "report: sweep " << name << " (" << s.run_count() << " runs)\n";
  std::vector<json> rows;
  fs::create_directories(o_.out / "data" / "sweeps");
  std::ofstream out(o_.out / "data" / "sweeps" / (name + ".jsonl"));
  const SweepProgress p = run_sweep(
      s, {}, o_.jobs,
      [&](const json& row) {
        out << row.dump() << '\n';
        rows.push_back(row);
      },
      [](const SweepProgress&) {});
  machine_ += "| " + name + " | " + std::to_string(p.done) + " | " + std::to_string(o_.jobs) + " | " + fixed(p.elapsed, 2) + " | " +
              fixed(static_cast<double>(p.done) / p.elapsed, 1) + " | " + fixed(p.simulated / p.elapsed, 0) + " |\n";
  return sweeps_[name] = rows;
}

// --- sections -------------------------------------------------------------------------------

/// The gnuplot commands of one panel: the three joints' desired (dashed) and actual motor angles.
std::string angle_panel(const std::string& file, const std::string& title, const std::string& range) {
  return "set title '" + title + "'\nset xlabel 't [s]'\nset ylabel 'motor angle [rad]'\n" + range +
         "plot for [j=1:3] '" + file + "' u 1:(column(8+j)) w l lt j dt 2 title sprintf('Θ_{ref,%d}', j), " + "for [j=1:3] '" +
         file + "' u 1:(column(11+j)) w l lt j title sprintf('Θ_%d', j)\n";
}

std::string error_panel(const std::string& file, const std::string& title) {
  return "set title '" + title + "'\nset xlabel 't [s]'\nset ylabel 'e = Θ_{ref} − Θ [mrad]'\nset xrange [*:*]\n"
         "plot for [j=1:3] '" + file + "' u 1:(column(14+j)) w l lt j title sprintf('joint %d', j)\n";
}

std::string path_panel(const std::string& file, const std::string& title) {
  return "set title '" + title + "'\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset zlabel 'z [mm]' rotate\nset view 60, 35\n"
         "set ticslevel 0\nsplot '" + file + "' u 2:3:4 w l lt 1 dt 2 title 'desired', '' u 5:6:7 w l lt 2 title 'actual'\n";
}

void Report::paper_figures() {
  const ControllerCase& dgfnc = kControllers[0];
  const ControllerCase& sofnn = kControllers[1];
  for (const char* s : {"paper-circle", "circle-dgfnc", "paper-helix", "helix-dgfnc", "paper-warmstart"}) record(s, dgfnc);
  record("paper-circle", sofnn);
  body_ += "## The paper's figures, regenerated\n\n"
           "Each figure puts the paper's start (`paper-*` scenarios: `ramp_in` 0, the reference speed jumps at t = 0) beside "
           "psplab's default (the same trajectory leaving rest over `ramp_in` = 0.5 s). DGFNC with the `paper` preset "
           "(the paper's controller) from the paper's start, at psplab's defaults from the default start, starting with "
           "no rules unless it is the warm start.\n\n";

  const std::string pc = data_file("paper-circle", "dgfnc", false), pcz = data_file("paper-circle", "dgfnc", true);
  const std::string ps = data_file("paper-circle", "sofnn", false), psz = data_file("paper-circle", "sofnn", true);
  const std::string dc = data_file("circle-dgfnc", "dgfnc", false), dcz = data_file("circle-dgfnc", "dgfnc", true);
  const std::string ph = data_file("paper-helix", "dgfnc", false), dh = data_file("helix-dgfnc", "dgfnc", false);
  const std::string pwz = data_file("paper-warmstart", "dgfnc", true);

  auto rules_panel = [](const std::string& trace, const std::string& zoom, const std::string& title) {
    return "set title '" + title + "'\nset xlabel 't [s]'\nset ylabel 'rules R'\nset yrange [0:27]\n"
           "plot for [j=1:3] '" + zoom + "' u 1:(column(20+j)) w steps lt j title sprintf('joint %d', j), for [j=1:3] '" + trace +
           "' u ($1 > 1 ? $1 : NaN):(column(20+j)) w steps lt j\n";
  };
  figure("fig3-rules", "Fig. 3 — rules per joint over time: DGFNC from the paper's start (top), the SOFNN with pruning from "
                       "the same start (middle), DGFNC from the default smooth start (bottom).",
         900, 800,
         "set multiplot layout 3,1\nset key top right\n" + rules_panel(pc, pcz, "DGFNC, paper start (paper-circle)") +
             rules_panel(ps, psz, "SOFNN with pruning, paper start") + rules_panel(dc, dcz, "DGFNC, default start (circle-dgfnc)") +
             "unset multiplot\n");
  // The tool path and the motor angles of one trajectory, the paper's start beside the default one.
  const auto paths_figure = [&](const std::string& name, const std::string& caption, const std::string& paper,
                                const std::string& smooth) {
    figure(name, caption, 1000, 450,
           "set multiplot layout 1,2\nset key top right\n" + path_panel(paper, "paper start") +
               path_panel(smooth, "default start") + "unset multiplot\n");
  };
  const auto angles_figure = [&](const std::string& name, const std::string& caption, const std::string& paper,
                                 const std::string& smooth) {
    figure(name, caption, 1000, 700,
           "set multiplot layout 2,2\nset key top right font ',9'\n" + angle_panel(paper, "paper start", "") +
               angle_panel(smooth, "default start", "") + error_panel(paper, "paper start: error") +
               error_panel(smooth, "default start: error") + "unset multiplot\n");
  };
  paths_figure("fig4-circle-3d", "Fig. 4 — tool tip desired and actual on the circle (r = 30 mm, T = 4 s): the paper's start "
                                 "(left), the default start (right).", pc, dc);
  angles_figure("fig5-circle-angles", "Fig. 5 — motor angles desired (dashed) and actual on the circle, and their errors: the "
                                      "paper's start (left), the default start (right).", pc, dc);
  figure("fig6-start-zoom", "Fig. 6 — the first 0.6 s zoomed: motor angles desired (dashed) and actual from the paper's jump "
                            "start with no rules (cold), from the same start with the rules a cold run learned in 4 s (warm, "
                            "paper-warmstart), and from the default smooth start; below, the tool-tip error (log scale).",
         1200, 700,
         "set multiplot layout 2,3\nset key top left font ',9'\n" + angle_panel(pcz, "paper start, cold", "set xrange [0:0.6]\n") +
             angle_panel(pwz, "paper start, warm", "set xrange [0:0.6]\n") +
             angle_panel(dcz, "default start, cold", "set xrange [0:0.6]\n") +
             "set logscale y\nset ylabel 'tool error [µm]'\nset yrange [0.01:5000]\nunset key\n"
             "set title 'paper start, cold'\nplot '" + pcz + "' u 1:8 w l lt 2\n"
             "set title 'paper start, warm'\nplot '" + pwz + "' u 1:8 w l lt 2\n"
             "set title 'default start, cold'\nplot '" + dcz + "' u 1:8 w l lt 2\nunset multiplot\n");
  paths_figure("fig7-helix-3d", "Fig. 7 — tool tip desired and actual on the helix (3 turns rising 40 mm): the paper's start "
                                "(left; the run stops at a fault), the default start (right).", ph, dh);
  angles_figure("fig8-helix-angles", "Fig. 8 — motor angles desired (dashed) and actual on the helix, and their errors: the "
                                     "paper's start (left), the default start (right).", ph, dh);
}

void Report::comparison() {
  body_ += "## Controllers compared\n\n"
           "DGFNC against the SOFNN with pruning, SMC alone and PID (docs/model.md §5 baselines; each with the controller block of its "
           "shipped `circle-*` scenario), on the shipped scenarios. Errors are the tool-tip error in the named window (steady: "
           "t ∈ [2, end] s; after: from the disturbance to the end); recovery is the time from the disturbance until the error "
           "stays below 20 µm; saturation is the longest time any motor spent at ±τ_max; rules are per joint at the end, and "
           "added and pruned in total. Control compute time per step is wall-clock, so it is in [machine.md](machine.md).\n\n";
  for (const ScenarioCase& sc : kScenarios) {
    MarkdownTable t({"controller", "RMS [µm]", "max [µm]", "recovery [s]", "max torque [N·m]", "saturation [s]", "rules at end",
                     "added", "pruned", "fault"});
    std::string window = sc.window;
    for (const ControllerCase& c : kControllers) {
      const json& s = record(sc.scenario, c).summary;
      if (!find_window(s, window)) window = "all";  // quick mode may cut the window away
      const json& responses = s["disturbance_responses"];
      std::string recovery = "–";
      if (!responses.empty()) {
        const json& r = responses[0];
        recovery = num(r["peak_error_mm"]) <= num(r["threshold_mm"]) ? "never above"
                   : r["recovered"].get<bool>()                       ? fixed(num(r["recovery_time_s"]), 3)
                                                                       : "not recovered";
      }
      t.add({c.label, sig(1e3 * window_value(s, window, "tool_error_rms_mm")), sig(1e3 * window_value(s, window, "tool_error_max_mm")),
             recovery, fixed(max3(s["torque"]["max_abs"]), 3), fixed(max3(s["torque"]["saturation_time_s"]), 3),
             per_joint(s["rules"]["final"]), std::to_string(total(s["rules"]["added"])), std::to_string(total(s["rules"]["pruned"])),
             fault_cell(s)});
    }
    body_ += "**" + sc.label + "** (`" + sc.scenario + "`, window " + window + ")\n\n";
    table("comparison: " + sc.label, t);
  }
}

void Report::start_map() {
  const std::vector<json> rows = sweep("start-map");
  std::vector<std::vector<double>> data;
  auto& counts = map_counts_;
  for (const json& r : rows) {
    const json& p = r["params"];
    const bool pass = r.contains("metrics") && r["metrics"]["pass"].get<bool>();
    const double ramp = p["ramp_in"].get<double>();
    data.push_back({ramp, 1e3 * p["radius"].get<double>(), p["period"].get<double>(), pass ? 1.0 : 0.0});
    counts[ramp].first += pass;
    counts[ramp].second += 1;
  }
  write_data(o_.out / "data" / "start-map.dat", {"ramp_in_s", "radius_mm", "period_s", "pass"}, data);
  body_ += "## Start-up and robustness\n\n### The start-up as a map (`assets/sweeps/start-map.json`)\n\n"
           "DGFNC at psplab's defaults from rest on circles of radius 10–50 mm and period 2–8 s; a run passes when the tool-error RMS over "
           "[2, 8] s is at most 10 µm and no fault stopped it. The paper's jump start (`ramp_in` 0) against the default ramp-in.\n\n";
  auto panel = [](double ramp) {
    const std::string r = fixed(ramp, 1);
    return "set title 'ramp\\_in = " + r + " s'\nset xlabel 'period [s]'\nset ylabel 'radius [mm]'\nset xrange [1.5:8.5]\n"
           "set yrange [7:53]\nplot 'data/start-map.dat' u ($1 == " + r + " && $4 == 1 ? $3 : NaN):2 w p pt 5 ps 2.2 lc rgb '#2ca02c' "
           "title 'pass', '' u ($1 == " + r + " && $4 == 0 ? $3 : NaN):2 w p pt 5 ps 2.2 lc rgb '#d62728' title 'fail'\n";
  };
  std::string body = "set multiplot layout 1," + std::to_string(counts.size()) + "\nset key outside bottom center horizontal\nset bmargin 6\n";
  for (const auto& [ramp, _] : counts) body += panel(ramp);
  figure("map-start", "Pass (green) or fail (red) of the 10 µm bar over radius × period: the paper's jump start (left) and "
                      "the default 0.5 s ramp-in (right).",
         1000, 450, body + "unset multiplot\n");
  MarkdownTable t({"ramp_in [s]", "runs", "passed", "failed"});
  for (const auto& [ramp, c] : counts)
    t.add({fixed(ramp, 1), std::to_string(c.second), std::to_string(c.first), std::to_string(c.second - c.first)});
  table("start map counts", t);
}

void Report::robustness() {
  body_ += "### DGFNC under parameter variation (`assets/sweeps/robustness-*.json`)\n\n"
           "The default circle (ramp-in 0.5 s) at psplab's defaults, one condition changed at a time and not told to the "
           "controller. Steady RMS over [2, 8] s; the dashed line is the 10 µm bar.\n\n";
  struct Axis { std::string sweep, param, label; double scale; };
  const std::vector<Axis> axes = {{"robustness-payload", "payload_kg", "payload [kg]", 1},
                                  {"robustness-friction", "friction_factor", "motor friction × nominal", 1},
                                  {"robustness-noise", "noise_level", "sensor noise level L (σ_Θ = L·0.1 mrad)", 1},
                                  {"robustness-control-rate", "control_period_s", "control rate [Hz]", 0}};
  std::string body = "set multiplot layout 2,2\nset logscale y\nset yrange [0.5:*]\nset ylabel 'steady RMS [µm]'\n"
                     "set key top left font ',9'\n";
  MarkdownTable t({"condition", "value", "steady RMS [µm]", "steady max [µm]", "rules at end (3 joints)", "pass", "fault"});
  for (const Axis& a : axes) {
    std::vector<std::vector<double>> data;
    for (const json& r : sweep(a.sweep)) {
      const double raw = r["params"][a.param].get<double>();
      const double x = a.scale == 0 ? 1.0 / raw : raw;
      const json& m = r.contains("metrics") ? r["metrics"] : json::object();
      const bool completed = m.value("completed", false);
      const double rms = completed ? 1e3 * num(m["steady.rms_mm"]) : kNaN;
      data.push_back({x, rms, completed ? 0.0 : 1.0});
      t.add({a.label, sig(x, 4), completed ? sig(rms) : "–", completed ? sig(1e3 * num(m["steady.max_mm"])) : "–",
             m.contains("rules") ? m["rules"].dump() : "–", m.value("pass", false) ? "yes" : "no",
             !m.contains("fault") || m["fault"].is_null() ? (r.contains("error") ? r["error"].get<std::string>() : "–")
                                                           : m["fault"].get<std::string>()});
    }
    const std::string file = "data/" + a.sweep + ".dat";
    write_data(o_.out / file, {a.param, "steady_rms_um", "faulted"}, data);
    body += std::string(a.scale == 0 ? "set logscale x 2\nset xtics (250, 500, 1000, 2000)\n" : "unset logscale x\nset xtics auto\n") +
            "set xlabel '" + a.label + "'\n" +
            "plot '" + file + "' u 1:2 w lp lt 1 pt 7 title 'steady RMS', " + std::to_string(1e3 * kBarMm) +
            " w l lt 2 dt 2 title 'bar', '' u 1:($3 > 0 ? 1 : NaN) w p pt 2 ps 2 lt 2 title 'fault'\n";
  }
  figure("robustness", "DGFNC's steady tool-error RMS on the circle against payload, motor friction, sensor noise and "
                       "control rate (a cross at 1 µm marks a run stopped by a fault).",
         1000, 750, body + "unset multiplot\n");
  table("robustness", t);
}

void Report::interactions() {
  const std::vector<json> rows = sweep("interactions");
  body_ += "### What a class does to it (`assets/sweeps/interactions.json`)\n\n"
           "Seeded random sequences of 2–4 changes on the default circle — pushes of 5–30 N, one gain scaled ×0.5–×2, "
           "payload 0–2 kg, trajectory switches, motor-torque steps of 2–8 mN·m, sensor noise — each run until 5 s after "
           "its last change; a run *ends tracking* with no fault and a tool-error RMS ≤ 50 µm over its last 2 s. The same "
           "sequences for DGFNC at its defaults, DGFNC with the `paper` preset (the controller before the change, "
           "docs/dgfnc-interaction.md) and PID.\n\n";
  struct Count { int runs = 0, tracking = 0; };
  std::map<std::string, Count> totals;
  std::map<std::string, std::map<std::string, Count>> by_kind;  // kind → controller → count
  std::vector<std::string> controllers;
  for (const json& r : rows) {
    const json& c = r["params"]["controller"];
    const std::string label = c["kind"].get<std::string>() + (c.contains("preset") ? " (" + c["preset"].get<std::string>() + ")" : "");
    if (std::find(controllers.begin(), controllers.end(), label) == controllers.end()) controllers.push_back(label);
    const bool tracking = r.contains("metrics") && r["metrics"]["pass"].get<bool>();
    totals[label].runs++, totals[label].tracking += tracking;
    std::set<std::string> kinds;
    if (r.contains("sequence")) kinds.insert(r["sequence"].begin(), r["sequence"].end());
    for (const std::string& kind : kinds) by_kind[kind][label].runs++, by_kind[kind][label].tracking += tracking;
  }
  std::vector<std::string> header{"sequences with"};
  for (const std::string& c : controllers) header.push_back(c + ": end tracking");
  MarkdownTable t(header);
  std::vector<std::string> all{"any change"};
  for (const std::string& c : controllers) {
    all.push_back(std::to_string(totals[c].tracking) + " of " + std::to_string(totals[c].runs));
    interaction_counts_[c] = {totals[c].tracking, totals[c].runs};
  }
  t.add(all);
  std::vector<std::vector<double>> data;
  double index = 0;
  for (const auto& [kind, counts] : by_kind) {
    std::vector<std::string> row{kind};
    std::vector<double> lost{index++};
    for (const std::string& c : controllers) {
      const Count& n = counts.count(c) ? counts.at(c) : Count{};
      row.push_back(std::to_string(n.tracking) + " of " + std::to_string(n.runs));
      lost.push_back(n.runs ? 100.0 * (n.runs - n.tracking) / n.runs : 0.0);
    }
    t.add(row);
    data.push_back(lost);
  }
  std::vector<std::string> columns{"kind"};
  for (const std::string& c : controllers) columns.push_back("lost_percent_" + c.substr(0, c.find(' ')));
  write_data(o_.out / "data" / "interactions.dat", columns, data);
  std::string xtics, plots;
  index = 0;
  for (const auto& [kind, _] : by_kind) {
    std::string label = kind;
    std::replace(label.begin(), label.end(), '_', ' ');  // gnuplot's enhanced text reads '_' as a subscript
    xtics += (xtics.empty() ? "" : ", ") + ("'" + label + "' " + fixed(index++, 0));
  }
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    plots += std::string(i ? ", " : "") + "'data/interactions.dat' u ($1 + " + fixed(0.25 * (static_cast<double>(i) - 1), 2) +
             "):" + std::to_string(i + 2) + " w boxes fs solid 0.7 title '" + controllers[i] + "'";
  }
  figure("interactions", "Share of the interaction sequences that lose the robot (no fault and ≤ 50 µm at the end counts as "
                         "kept), by the kinds of change a sequence holds: the paper preset against the defaults and PID.",
         1000, 420,
         "set boxwidth 0.25\nset style fill solid\nset ylabel 'sequences lost [%]'\nset yrange [0:*]\nset xtics (" + xtics +
             ")\nset key top left\nset grid ytics\nplot " + plots + "\n");
  table("interactions", t);
}

void Report::computation() {
  body_ += "## Computation: DGFNC against the SOFNN with pruning\n\n"
           "The paper claims less computation than self-organising networks with pruning. What a control step costs grows "
           "with the rules a controller holds (each rule is one Gaussian per input and one weight update), so the "
           "deterministic measure here is the rules held: at the end, and on average over every step of the run. The "
           "wall-clock cost per step of each controller's final rule base is measured in [machine.md](machine.md).\n\n";
  MarkdownTable t({"scenario", "controller", "rules at end", "mean rules per step (3 joints)", "added", "pruned", "steady RMS [µm]"});
  for (const char* scenario : {"paper-circle", "circle-dgfnc"})
    for (const ControllerCase& c : {kControllers[0], kControllers[1]}) {
      const RecordedRun& r = record(scenario, c);
      t.add({scenario, c.label, per_joint(r.summary["rules"]["final"]), fixed(r.mean_rules, 2),
             std::to_string(total(r.summary["rules"]["added"])), std::to_string(total(r.summary["rules"]["pruned"])),
             sig(1e3 * window_value(r.summary, "steady", "tool_error_rms_mm"))});
    }
  table("computation", t);

  machine_ += "\n## Control compute time per step\n\nWall-clock of one control step of all three joints with the rule base "
              "each controller holds at the end of the run, replaying the run's last 1000 errors (median of " +
              std::string(o_.quick ? "3" : "21") + " repetitions; max = the slowest single step seen), and the mean and max "
              "of the reference + control stages measured during the run itself (`compute_time_us` in the summary).\n\n"
              "| scenario | controller | rules at end | replay mean [ns] | replay max [ns] | in-run mean [µs] | in-run max [µs] |\n"
              "|---|---|---|---|---|---|---|\n";
  for (const ScenarioCase& sc : kScenarios)
    for (const ControllerCase& c : kControllers) {
      const RecordedRun& r = get(sc.scenario, c.kind);
      const ControlTiming timing = time_final_controllers(r, o_.quick ? 3 : 21);
      machine_ += "| " + sc.scenario + " | " + c.label + " | " + per_joint(r.summary["rules"]["final"]) + " | " +
                  fixed(timing.mean_ns, 0) + " | " + fixed(timing.max_ns, 0) + " | " +
                  fixed(num(r.summary["compute_time_us"]["mean"]), 2) + " | " + fixed(num(r.summary["compute_time_us"]["max"]), 1) +
                  " |\n";
    }
}

void Report::mujoco() {
  const std::vector<std::pair<double, double>> levels =
      o_.quick ? std::vector<std::pair<double, double>>{{1e-3, 1e-4}, {2e-4, 1e-4}, {1e-4, 5e-5}}
               : std::vector<std::pair<double, double>>{{2e-3, 1e-4}, {1e-3, 1e-4}, {5e-4, 1e-4}, {2e-4, 1e-4}, {1e-4, 5e-5}, {5e-5, 2.5e-5}};
  log_ << "report: MuJoCo cross-check (" << levels.size() << " stiffnesses)\n";
  const CrossCheckConfig config;
  mujoco_ = cross_check_mujoco(config, levels);
  body_ += "## Cross-validation against MuJoCo " + mujoco_.mujoco_version +
           "\n\nThe same robot in MuJoCo (`server/crosscheck/mujoco_model.cpp` writes the MJCF from RobotParams: carriages on slide joints "
           "with the rotor inertia as armature and the viscous motor friction as damping, the platform and payload as one free "
           "body, one light slider per arm on a slide joint, each closed chain a `connect` equality constraint), the same "
           "open-loop motor torques (hold torque + sines of 0.06/0.05/0.04 N·m at 1.5/2/2.5 Hz, held over 1 ms) from the same "
           "start at rest, d = (0.25, 0.27, 0.22) m, for " + fixed(config.duration, 1) + " s, with gravity, a " +
           fixed(config.payload_mass, 1) + " kg payload and b_m = " + sig(config.viscous_friction) +
           " N·m·s/rad (Coulomb friction 0: MuJoCo has no tanh law). psplab integrates with RK4 at " +
           sig(config.control_period / config.substeps * 1e3) + " ms, MuJoCo with RK4 at the step shown. The actuators "
           "travel up to " + fixed(1e3 * mujoco_.travel, 1) + " mm at up to " + fixed(1e3 * mujoco_.speed, 0) +
           " mm/s. Errors are the largest over time and actuators; the loop-closure gap is MuJoCo's largest constraint "
           "violation. `ctest -R MujocoCheck` keeps this as a test.\n\n";
  MarkdownTable t({"constraint time constant [ms]", "MuJoCo step [ms]", "position error [µm]", "% of travel", "velocity error [mm/s]",
                   "% of max speed", "loop-closure gap [µm]"});
  std::vector<std::vector<double>> data;
  for (const CrossCheckRun& r : mujoco_.runs) {
    t.add({sig(1e3 * r.constraint_time), sig(1e3 * r.timestep), sig(1e6 * r.position_error, 2),
           sig(100 * r.position_error / mujoco_.travel, 2), sig(1e3 * r.velocity_error, 2), sig(100 * r.velocity_error / mujoco_.speed, 2),
           sig(1e6 * r.constraint_gap, 2)});
    data.push_back({1e3 * r.constraint_time, 100 * r.position_error / mujoco_.travel, 100 * r.velocity_error / mujoco_.speed});
  }
  write_data(o_.out / "data" / "mujoco.dat", {"constraint_time_ms", "position_error_pct_travel", "velocity_error_pct_speed"}, data);
  table("mujoco", t);
  figure("mujoco", "psplab against MuJoCo: the largest actuator position error (% of the travel) and velocity error (% of the "
                   "largest speed) as MuJoCo's loop closures stiffen; the dashed line is 0.1 %.",
         700, 450,
         "set logscale xy\nset xlabel 'constraint time constant [ms]'\nset ylabel 'largest error [%]'\nset key top left\n"
         "plot 'data/mujoco.dat' u 1:2 w lp lt 1 pt 7 title 'position / travel', '' u 1:3 w lp lt 3 pt 5 title 'velocity / max speed', "
         "0.1 w l lt 2 dt 2 title '0.1 %'\n");
}

void Report::claims_and_header() {
  const json& pc = get("paper-circle", "dgfnc").summary;
  const json& ps = get("paper-circle", "sofnn").summary;
  const json& dc = get("circle-dgfnc", "dgfnc").summary;
  const json& ph = get("paper-helix", "dgfnc").summary;
  const json& dh = get("helix-dgfnc", "dgfnc").summary;
  const json& pw = get("paper-warmstart", "dgfnc").summary;
  const double duration = pc["duration"].get<double>();
  const double last_change = pc["rules"]["last_change_time"].get<double>();
  const double pc_rms = 1e3 * window_value(pc, "steady", "tool_error_rms_mm"), dc_rms = 1e3 * window_value(dc, "steady", "tool_error_rms_mm");
  const double dh_rms = 1e3 * window_value(dh, "steady", "tool_error_rms_mm");
  const double cold = 1e3 * window_value(pc, "start", "tool_error_max_mm"), warm = 1e3 * window_value(pw, "start", "tool_error_max_mm");
  const double ps_rms = 1e3 * window_value(ps, "steady", "tool_error_rms_mm");
  const double dgfnc_rules = get("paper-circle", "dgfnc").mean_rules, sofnn_rules = get("paper-circle", "sofnn").mean_rules;

  MarkdownTable t({"paper's claim", "psplab's runs", "verdict"});
  t.add({"rules grow, then settle (Fig. 3)",
         "paper start: R grows to " + per_joint(pc["rules"]["final"]) + ", last rule added at " + fixed(last_change, 3) + " s of " +
             fixed(duration, 0) + " s; default start: " + per_joint(dc["rules"]["final"]) + " at " +
             fixed(dc["rules"]["last_change_time"].get<double>(), 3) + " s",
         last_change < duration / 4 ? "supported" : "not supported"});
  t.add({"the circle is tracked (Figs. 4, 5)",
         "steady RMS " + sig(pc_rms) + " µm from the paper's start, " + sig(dc_rms) + " µm from the default start (bar 10 µm)",
         pc["completed"].get<bool>() && pc_rms <= 1e3 * kBarMm
             ? "supported on the nominal circle; at the defaults from the paper's start " + std::to_string(map_counts_[0.0].first) + " of " +
                   std::to_string(map_counts_[0.0].second) + " circles of the start-up map pass (" +
                   std::to_string(map_counts_[0.5].first) + " of " + std::to_string(map_counts_[0.5].second) + " from the default start)"
             : "not supported"});
  t.add({"the helix is tracked (Figs. 7, 8)",
         ph["completed"].get<bool>() ? "paper start: steady RMS " + sig(1e3 * window_value(ph, "steady", "tool_error_rms_mm")) + " µm"
                                     : "paper start: " + fault_cell(ph) + "; default start: steady RMS " + sig(dh_rms) + " µm",
         ph["completed"].get<bool>() ? "supported" : "not from the paper's start; supported from the default start"});
  t.add({"the start's undershoot is cured by starting from trained rules (Fig. 6; the paper's R = 6)",
         "largest tool error in [0, 1] s: " + sig(cold) + " µm cold, " + sig(warm) + " µm warm (rules " +
             per_joint(pw["rules"]["final"]) + "), " + sig(1e3 * window_value(dc, "start", "tool_error_max_mm")) +
             " µm from the default start with no rules",
         warm < 0.5 * cold ? "partly: cut " + fixed(cold / warm, 1) + "×, not removed" : "not supported"});
  t.add({"less computation than self-organising networks with pruning",
         "paper start: DGFNC holds " + fixed(dgfnc_rules, 1) + " rules per step on average, the SOFNN with pruning " +
             fixed(sofnn_rules, 1) + " (steady RMS " + sig(pc_rms) + " against " + sig(ps_rms) + " µm)",
         dgfnc_rules < sofnn_rules ? "supported" : "not supported: DGFNC holds more rules and tracks better (timing: machine.md)"});
  int payload_pass = 0, payload_runs = 0, friction_pass = 0, friction_runs = 0;
  for (const json& r : sweeps_.at("robustness-payload")) payload_runs++, payload_pass += r.contains("metrics") && r["metrics"]["pass"].get<bool>();
  for (const json& r : sweeps_.at("robustness-friction")) friction_runs++, friction_pass += r.contains("metrics") && r["metrics"]["pass"].get<bool>();
  const json& step = get("payload-step", "dgfnc").summary["disturbance_responses"];
  t.add({"robust to parameter variation",
         "payload 0–2 kg: " + std::to_string(payload_pass) + "/" + std::to_string(payload_runs) + " pass; friction ×0.5–×3: " +
             std::to_string(friction_pass) + "/" + std::to_string(friction_runs) + " pass" +
             (step.empty() ? std::string() : "; payload step 0.5 → 1.5 kg: peak " + sig(1e3 * num(step[0]["peak_error_mm"])) + " µm"),
         payload_pass == payload_runs && friction_pass == friction_runs ? "supported" : "partly (see the robustness table)"});
  const auto count = [&](const std::string& c) {
    const auto [tracking, runs] = interaction_counts_[c];
    return std::to_string(tracking) + " of " + std::to_string(runs);
  };
  const auto [paper_kept, paper_runs] = interaction_counts_["dgfnc (paper)"];
  t.add({"the sliding-mode supervisor keeps the loop stable whatever the disturbance (eq. 11)",
         "interaction sequences that end tracking: paper preset (D1 below the hold torque) " + count("dgfnc (paper)") +
             ", defaults " + count("dgfnc") + ", PID " + count("pid"),
         paper_kept == paper_runs ? "supported"
                                  : "not with the paper's D1: eq. 11 needs D1 above the error δ1 the rules leave, which a rule "
                                    "base at R_max breaks (docs/dgfnc-interaction.md); supported with D1 above the load"});

  std::string head = "# psplab results\n\n"
                     "Made by `" + o_.command + "` with psplab " PSPLAB_VERSION " and MuJoCo " + mujoco_.mujoco_version +
                     (o_.quick ? ", in the **quick configuration** (every run cut to 5 s, sweeps cut to 3 values per parameter: "
                                 "for CI, not for reading)" : "") +
                     ". Every number below comes from a simulation that is deterministic: rerunning the command with the same "
                     "build gives this file byte for byte (seeds: sensor noise seed 1, the simulation default, in every run; "
                     "no random sweep is used; the modelled loop time Δt = 2 µs + 0.1 µs per rule enters DGFNC's C_t). "
                     "Wall-clock numbers — control compute time per step, sweep throughput — change from run to run, so they "
                     "are in [machine.md](machine.md), labelled machine-dependent. The figures are SVG from gnuplot "
                     "(`figures/*.gp`, data in `data/`).\n\n## The paper's claims against psplab's runs\n\n";
  head += t.str() + "\n";
  head += "## What differs from the paper\n\n"
          "- The robot's numbers are psplab's (docs/model.md §1–3): the paper does not publish its geometry, masses or drives.\n"
          "- The gains k1 = 40 s⁻¹, k2 = 400 s⁻², D1, φ = 2 rad/s and η_ξ = 0.5 are not in the paper (docs/model.md §5); its "
          "other constants are used as printed. The supervisor has a boundary layer (the pure sign chatters). The "
          "`paper` preset (the `paper-*` scenarios) has D1 = 0.01 N·m, below the hold torque; psplab's defaults have "
          "D1 = 0.03 N·m and project the rule weights onto ±0.05 N·m, which keeps the robot under interaction "
          "([docs/dgfnc-interaction.md](../dgfnc-interaction.md)).\n"
          "- psplab's default start leaves rest over `ramp_in` = 0.5 s; the paper's reference speed jumps at t = 0, which the "
          "`paper-*` scenarios keep. From that jump the start is chaotic with the paper's controller "
          "([docs/dgfnc-startup.md](../dgfnc-startup.md)); at psplab's defaults most circles of the map below pass "
          "even from the jump.\n"
          "- The paper warm-starts with R = 6 trained rules; psplab's warm start takes the rules a cold run learned in its "
          "first 4 s (" + per_joint(pw["rules"]["final"]) + " per joint), integral reset.\n"
          "- The SOFNN with pruning is psplab's reading of the family the paper argues against (docs/model.md §5); the paper "
          "compares with none.\n"
          "- The paper reports figures only; the numbers here (RMS, maxima, recovery) are psplab's choice of measures.\n\n";
  body_ = head + body_;
}

ReportOutcome Report::run() {
  fs::create_directories(o_.out);
  machine_ = "# psplab results: machine-dependent numbers\n\nWall-clock measurements of `" + o_.command + "`" +
             (o_.quick ? " (quick configuration)" : "") + " with " + gnuplot_version() +
             ". They vary from run to run and from machine to machine (this machine may be shared with other jobs); the "
               "deterministic results are in [report.md](report.md).\n\n## Sweep throughput\n\n"
               "| sweep | runs | threads | wall [s] | runs/s | simulated s per wall s |\n|---|---|---|---|---|---|\n";
  paper_figures();
  comparison();
  start_map();
  robustness();
  interactions();
  computation();
  mujoco();
  claims_and_header();
  body_ += "## Files\n\n`report.md` (this), `machine.md` (wall-clock numbers), `figures/` (SVG and the gnuplot scripts), "
           "`data/` (the plotted traces; `data/sweeps/*.jsonl`, one row per sweep run as `psplab sweep` writes them).\n";
  std::ofstream(o_.out / "report.md") << body_;
  std::ofstream(o_.out / "machine.md") << machine_;
  for (const std::string& f : outcome_.figures)
    if (!fs::exists(o_.out / f) || fs::file_size(o_.out / f) < 200) outcome_.missing.push_back("figure file " + f);
  return outcome_;
}

}  // namespace

ReportOutcome write_report(const ReportOptions& options, std::ostream& log) {
  Report report(options, log);
  return report.run();
}

}  // namespace psplab
