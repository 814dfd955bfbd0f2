#include "server/report/report_builder.hpp"

#include "server/report/summary_cells.hpp"

namespace psplab::report_detail {

void Report::computation() {
  body_ +=
      "## Computation: DGFNC against the SOFNN with pruning\n\n"
      "The paper claims less computation than self-organising networks with pruning. What a control step costs grows "
      "with the rules a controller holds (each rule is one Gaussian per input and one weight update), so the "
      "deterministic measure here is the rules held: at the end, and on average over every step of the run. The "
      "wall-clock cost per step of each controller's final rule base is measured in [machine.md](machine.md).\n\n";
  MarkdownTable t({"scenario", "controller", "rules at end", "mean rules per step (3 joints)", "added", "pruned",
                   "steady RMS [µm]"});
  for (const char* scenario : {"paper-circle", "circle-dgfnc"})
    for (const ControllerCase& c : {kControllers[0], kControllers[1]}) {
      const RecordedRun& r = record(scenario, c);
      t.add({scenario, c.label, per_joint(r.summary["rules"]["final"]), fixed(r.mean_rules, 2),
             std::to_string(total(r.summary["rules"]["added"])), std::to_string(total(r.summary["rules"]["pruned"])),
             sig(1e3 * window_value(r.summary, "steady", "tool_error_rms_mm"))});
    }
  table("computation", t);

  machine_ +=
      "\n## Control compute time per step\n\nWall-clock of one control step of all three joints with the rule base "
      "each controller holds at the end of the run, replaying the run's last 1000 errors (median of " +
      std::string(o_.quick ? "3" : "21") +
      " repetitions; max = the slowest single step seen), and the mean and max "
      "of the reference + control stages measured during the run itself (`compute_time_us` in the summary).\n\n"
      "| scenario | controller | rules at end | replay mean [ns] | replay max [ns] | in-run mean [µs] | in-run max "
      "[µs] |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const ScenarioCase& sc : kScenarios)
    for (const ControllerCase& c : kControllers) {
      const RecordedRun& r = get(sc.scenario, c.kind);
      const ControlTiming timing = time_final_controllers(r, o_.quick ? 3 : 21);
      machine_ += "| " + sc.scenario + " | " + c.label + " | " + per_joint(r.summary["rules"]["final"]) + " | " +
                  fixed(timing.mean_ns, 0) + " | " + fixed(timing.max_ns, 0) + " | " +
                  fixed(num(r.summary["compute_time_us"]["mean"]), 2) + " | " +
                  fixed(num(r.summary["compute_time_us"]["max"]), 1) + " |\n";
    }
}

}  // namespace psplab::report_detail
