#include "server/report/report_builder.hpp"

#include "server/report/summary_cells.hpp"

namespace psplab::report_detail {

void Report::comparison() {
  body_ +=
      "## Controllers compared\n\n"
      "DGFNC against the SOFNN with pruning, SMC alone and PID (docs/model.md §5 baselines; each with the controller "
      "block of its "
      "shipped `circle-*` scenario), on the shipped scenarios. Errors are the tool-tip error in the named window "
      "(steady: "
      "t ∈ [2, end] s; after: from the disturbance to the end); recovery is the time from the disturbance until the "
      "error "
      "stays below 20 µm; saturation is the longest time any motor spent at ±τ_max; rules are per joint at the end, "
      "and "
      "added and pruned in total. Control compute time per step is wall-clock, so it is in "
      "[machine.md](machine.md).\n\n";
  for (const ScenarioCase& sc : kScenarios) {
    MarkdownTable t({"controller", "RMS [µm]", "max [µm]", "recovery [s]", "max torque [N·m]", "saturation [s]",
                     "rules at end", "added", "pruned", "fault"});
    std::string window = sc.window;
    for (const ControllerCase& c : kControllers) {
      const json& s = record(sc.scenario, c).summary;
      if (!find_window(s, window)) window = "all";  // quick mode may cut the window away
      const json& responses = s["disturbance_responses"];
      std::string recovery = "–";
      if (!responses.empty()) {
        const json& r = responses[0];
        recovery = num(r["peak_error_mm"]) <= num(r["threshold_mm"]) ? "never above"
                   : r["recovered"].get<bool>()                      ? fixed(num(r["recovery_time_s"]), 3)
                                                                     : "not recovered";
      }
      t.add({c.label, sig(1e3 * window_value(s, window, "tool_error_rms_mm")),
             sig(1e3 * window_value(s, window, "tool_error_max_mm")), recovery, fixed(max3(s["torque"]["max_abs"]), 3),
             fixed(max3(s["torque"]["saturation_time_s"]), 3), per_joint(s["rules"]["final"]),
             std::to_string(total(s["rules"]["added"])), std::to_string(total(s["rules"]["pruned"])), fault_cell(s)});
    }
    body_ += "**" + sc.label + "** (`" + sc.scenario + "`, window " + window + ")\n\n";
    table("comparison: " + sc.label, t);
  }
}

}  // namespace psplab::report_detail
