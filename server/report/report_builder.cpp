#include "server/report/report_builder.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "server/batch/sweep_run.hpp"
#include "server/io/json_input.hpp"
#include "server/report/plots.hpp"

namespace psplab {
namespace report_detail {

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

void Report::figure(const std::string& name, const std::string& caption, int width, int height,
                    const std::string& body) {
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
  machine_ += "| " + name + " | " + std::to_string(p.done) + " | " + std::to_string(o_.jobs) + " | " +
              fixed(p.elapsed, 2) + " | " + fixed(static_cast<double>(p.done) / p.elapsed, 1) + " | " +
              fixed(p.simulated / p.elapsed, 0) + " |\n";
  return sweeps_[name] = rows;
}

ReportOutcome Report::run() {
  fs::create_directories(o_.out);
  machine_ =
      "# psplab results: machine-dependent numbers\n\nWall-clock measurements of `" + o_.command + "`" +
      (o_.quick ? " (quick configuration)" : "") + " with " + gnuplot_version() +
      ". They vary from run to run and from machine to machine (this machine may be shared with other jobs); the "
      "deterministic results are in [report.md](report.md).\n\n## Sweep throughput\n\n"
      "| sweep | runs | threads | wall [s] | runs/s | simulated s per wall s |\n|---|---|---|---|---|---|\n";
  paper_figures();
  comparison();
  ablation();
  start_map();
  robustness();
  interactions();
  computation();
  mujoco();
  claims_and_header();
  body_ +=
      "## Files\n\n`report.md` (this), `machine.md` (wall-clock numbers), `figures/` (SVG and the gnuplot scripts), "
      "`data/` (the plotted traces; `data/sweeps/*.jsonl`, one row per sweep run as `psplab sweep` writes them).\n";
  std::ofstream(o_.out / "report.md") << body_;
  std::ofstream(o_.out / "machine.md") << machine_;
  for (const std::string& f : outcome_.figures)
    if (!fs::exists(o_.out / f) || fs::file_size(o_.out / f) < 200) outcome_.missing.push_back("figure file " + f);
  return outcome_;
}

}  // namespace report_detail

ReportOutcome write_report(const ReportOptions& options, std::ostream& log) {
  report_detail::Report report(options, log);
  return report.run();
}

}  // namespace psplab
