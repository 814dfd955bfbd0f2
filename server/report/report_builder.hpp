#pragma once
// The machinery of `psplab report` shared by its sections (report_*.cpp): the controllers and
// scenarios it compares, and the Report that records runs, runs sweeps and accumulates the
// Markdown body and the figures. Internal to server/report/.
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "server/crosscheck/mujoco_check.hpp"
#include "server/io/scenario.hpp"
#include "server/report/markdown.hpp"
#include "server/report/report.hpp"
#include "server/report/runs.hpp"

namespace psplab::report_detail {

using nlohmann::json;
namespace fs = std::filesystem;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kBarMm = 0.010;  // the project's tracking bar: steady tool-error RMS ≤ 10 µm

/// A controller of the comparison: its label and the controller block of its shipped scenario.
struct ControllerCase {
  std::string kind, label, scenario;  ///< scenario: the shipped file whose controller block it uses
};
inline const std::vector<ControllerCase> kControllers = {{"dgfnc", "DGFNC", ""},
                                                         {"sofnn", "SOFNN with pruning", "circle-sofnn-pruning"},
                                                         {"smc", "SMC alone", "circle-smc"},
                                                         {"pid", "PID", "circle-pid"}};

/// A scenario of the comparison and the window its error is measured in.
struct ScenarioCase {
  std::string scenario, label, window;
};
inline const std::vector<ScenarioCase> kScenarios = {{"circle-dgfnc", "circle", "steady"},
                                                     {"helix-dgfnc", "helix", "steady"},
                                                     {"payload-step", "payload step 0.5 → 1.5 kg at 4 s", "after"},
                                                     {"push", "push 40 N × 50 ms at 3 s", "after"},
                                                     {"paper-circle", "circle, the paper's jump start", "steady"}};

inline const std::vector<std::string> kRobustnessSweeps = {"robustness-payload", "robustness-friction",
                                                           "robustness-noise", "robustness-control-rate"};

/// Everything the report accumulates while it runs.
class Report {
 public:
  Report(const ReportOptions& o, std::ostream& log) : o_(o), log_(log) {}
  ReportOutcome run();

 private:
  json scenario_json(const std::string& name) const;
  Scenario parse(const json& j) const { return parse_scenario(j, o_.assets / "scenarios"); }
  const RecordedRun& record(const std::string& scenario, const ControllerCase& c);
  const RecordedRun& get(const std::string& scenario, const std::string& kind) const {
    return runs_.at(scenario + "/" + kind);
  }
  std::string data_file(const std::string& scenario, const std::string& kind, bool zoom);
  void figure(const std::string& name, const std::string& caption, int width, int height, const std::string& body);
  void table(const std::string& title, const MarkdownTable& t);
  std::vector<json> sweep(const std::string& name);

  void paper_figures();
  void comparison();
  void ablation();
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
  std::map<double, std::pair<int, int>> map_counts_;               ///< start map: ramp_in → passed, runs
  std::map<std::string, std::pair<int, int>> interaction_counts_;  ///< controller → tracking, runs
  CrossCheckResult mujoco_;
};

}  // namespace psplab::report_detail
