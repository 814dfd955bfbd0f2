#include "engine/controller.hpp"
#include "server/batch/scenario_run.hpp"
#include "server/io/json_input.hpp"
#include "server/report/report_builder.hpp"
#include "server/report/summary_cells.hpp"

namespace psplab::report_detail {

namespace {

/// A file of the ablation (under the assets folder) and the window its error is measured in.
struct AblationFile {
  std::string path, label, window;
};
const std::vector<AblationFile> kAblationFiles = {
    {"scenarios/circle-dgfnc.json", "circle", "steady"},
    {"challenges/circle-pushes.json", "challenge: four pushes on the circle", "all"},
    {"challenges/helix-payload.json", "challenge: payload steps on the helix", "all"},
    {"scenarios/push-eight.json", "pushes and payload changes on the figure eight", "all"}};

/// DGFNC's default value of parameter `name`.
double dgfnc_default(std::string_view name) {
  for (const auto& [param, value] : preset_values("dgfnc", "default"))
    if (param == name) return value;
  return kNaN;
}

/// The same gains with the learning taken away step by step, then the PID.
std::vector<std::pair<std::string, json>> ablation_controllers() {
  return {{"SMC alone (FNN off), DGFNC's D1 and φ",
           {{"kind", "smc"}, {"params", {{"D1", dgfnc_default("D1")}, {"phi", dgfnc_default("phi")}}}}},
          {"DGFNC, growth frozen at one rule", {{"kind", "dgfnc"}, {"params", {{"r_max", 1}}}}},
          {"DGFNC", {{"kind", "dgfnc"}}},
          {"PID", {{"kind", "pid"}}}};
}

}  // namespace

void Report::ablation() {
  body_ +=
      "## What the learning adds (ablation)\n\n"
      "The same surface and supervisor (k1, k2, D1, φ at DGFNC's defaults) with the fuzzy-neural part off (SMC "
      "alone), with rule growth frozen at one rule per joint (r_max = 1: the first rule's weight still adapts), and "
      "full DGFNC, beside the PID at its defaults; tool-error RMS and maximum in the named window "
      "([docs/dgfnc-defaults.md](../dgfnc-defaults.md)).\n\n";
  for (const AblationFile& f : kAblationFiles) {
    MarkdownTable t({"controller", "RMS [µm]", "max [µm]", "rules at end", "fault"});
    std::string window = f.window;
    for (const auto& [label, controller] : ablation_controllers()) {
      json j = read_json_file(o_.assets / f.path, "--assets");
      if (o_.quick) j = shorten_scenario(j, kQuickDuration);
      j["controller"] = controller;
      log_ << "report: run " << f.path << " / " << label << "\n";
      const json s = run_scenario(parse_scenario(j, (o_.assets / f.path).parent_path()), std::nullopt);
      if (!find_window(s, window)) window = "all";  // quick mode may cut the window away
      t.add({label, sig(1e3 * window_value(s, window, "tool_error_rms_mm")),
             sig(1e3 * window_value(s, window, "tool_error_max_mm")), per_joint(s["rules"]["final"]), fault_cell(s)});
    }
    body_ += "**" + f.label + "** (`" + f.path + "`, window " + window + ")\n\n";
    table("ablation: " + f.label, t);
  }
}

}  // namespace psplab::report_detail
