#include "server/report/report_builder.hpp"

#include "server/report/summary_cells.hpp"

#ifndef PSPLAB_VERSION
#error "PSPLAB_VERSION is set by server/CMakeLists.txt"
#endif

namespace psplab::report_detail {

void Report::claims_and_header() {
  const json& pc = get("paper-circle", "dgfnc").summary;
  const json& ps = get("paper-circle", "sofnn").summary;
  const json& dc = get("circle-dgfnc", "dgfnc").summary;
  const json& ph = get("paper-helix", "dgfnc").summary;
  const json& dh = get("helix-dgfnc", "dgfnc").summary;
  const json& pw = get("paper-warmstart", "dgfnc").summary;
  const double duration = pc["duration"].get<double>();
  const double last_change = pc["rules"]["last_change_time"].get<double>();
  const double pc_rms = 1e3 * window_value(pc, "steady", "tool_error_rms_mm"),
               dc_rms = 1e3 * window_value(dc, "steady", "tool_error_rms_mm");
  const double dh_rms = 1e3 * window_value(dh, "steady", "tool_error_rms_mm");
  const double cold = 1e3 * window_value(pc, "start", "tool_error_max_mm"),
               warm = 1e3 * window_value(pw, "start", "tool_error_max_mm");
  const double ps_rms = 1e3 * window_value(ps, "steady", "tool_error_rms_mm");
  const double dgfnc_rules = get("paper-circle", "dgfnc").mean_rules,
               sofnn_rules = get("paper-circle", "sofnn").mean_rules;

  MarkdownTable t({"paper's claim", "psplab's runs", "verdict"});
  t.add({"rules grow, then settle (Fig. 3)",
         "paper start: R grows to " + per_joint(pc["rules"]["final"]) + ", last rule added at " +
             fixed(last_change, 3) + " s of " + fixed(duration, 0) + " s; default start: " +
             per_joint(dc["rules"]["final"]) + " at " + fixed(dc["rules"]["last_change_time"].get<double>(), 3) + " s",
         last_change < duration / 4 ? "supported" : "not supported"});
  t.add({"the circle is tracked (Figs. 4, 5)",
         "steady RMS " + sig(pc_rms) + " µm from the paper's start, " + sig(dc_rms) +
             " µm from the default start (bar 10 µm)",
         pc["completed"].get<bool>() && pc_rms <= 1e3 * kBarMm
             ? "supported on the nominal circle; at the defaults from the paper's start " +
                   std::to_string(map_counts_[0.0].first) + " of " + std::to_string(map_counts_[0.0].second) +
                   " circles of the start-up map pass (" + std::to_string(map_counts_[0.5].first) + " of " +
                   std::to_string(map_counts_[0.5].second) + " from the default start)"
             : "not supported"});
  t.add({"the helix is tracked (Figs. 7, 8)",
         ph["completed"].get<bool>()
             ? "paper start: steady RMS " + sig(1e3 * window_value(ph, "steady", "tool_error_rms_mm")) + " µm"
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
         dgfnc_rules < sofnn_rules ? "supported"
                                   : "not supported: DGFNC holds more rules and tracks better (timing: machine.md)"});
  int payload_pass = 0, payload_runs = 0, friction_pass = 0, friction_runs = 0;
  for (const json& r : sweeps_.at("robustness-payload"))
    payload_runs++, payload_pass += r.contains("metrics") && r["metrics"]["pass"].get<bool>();
  for (const json& r : sweeps_.at("robustness-friction"))
    friction_runs++, friction_pass += r.contains("metrics") && r["metrics"]["pass"].get<bool>();
  const json& step = get("payload-step", "dgfnc").summary["disturbance_responses"];
  t.add({"robust to parameter variation",
         "payload 0–2 kg: " + std::to_string(payload_pass) + "/" + std::to_string(payload_runs) +
             " pass; friction ×0.5–×3: " + std::to_string(friction_pass) + "/" + std::to_string(friction_runs) +
             " pass" +
             (step.empty() ? std::string()
                           : "; payload step 0.5 → 1.5 kg: peak " + sig(1e3 * num(step[0]["peak_error_mm"])) + " µm"),
         payload_pass == payload_runs && friction_pass == friction_runs ? "supported"
                                                                        : "partly (see the robustness table)"});
  const auto count = [&](const std::string& c) {
    const auto [tracking, runs] = interaction_counts_[c];
    return std::to_string(tracking) + " of " + std::to_string(runs);
  };
  const auto [paper_kept, paper_runs] = interaction_counts_["dgfnc (paper)"];
  t.add({"the sliding-mode supervisor keeps the loop stable whatever the disturbance (eq. 11)",
         "interaction sequences that end tracking: paper preset (D1 below the hold torque) " + count("dgfnc (paper)") +
             ", defaults " + count("dgfnc") + ", PID " + count("pid"),
         paper_kept == paper_runs
             ? "supported"
             : "not with the paper's D1: eq. 11 needs D1 above the error δ1 the rules leave, which a rule "
               "base at R_max breaks (docs/dgfnc-interaction.md); supported with D1 above the load"});

  std::string head =
      "# psplab results\n\n"
      "Made by `" +
      o_.command + "` with psplab " PSPLAB_VERSION " and MuJoCo " + mujoco_.mujoco_version +
      (o_.quick ? ", in the **quick configuration** (every run cut to 5 s, sweeps cut to 3 values per parameter: "
                  "for CI, not for reading)"
                : "") +
      ". Every number below comes from a simulation that is deterministic: rerunning the command with the same "
      "build gives this file byte for byte (seeds: sensor noise seed 1, the simulation default, in every run; "
      "no random sweep is used; the modelled loop time Δt = 2 µs + 0.1 µs per rule enters DGFNC's C_t). "
      "Wall-clock numbers — control compute time per step, sweep throughput — change from run to run, so they "
      "are in [machine.md](machine.md), labelled machine-dependent. The figures are SVG from gnuplot "
      "(`figures/*.gp`, data in `data/`).\n\n## The paper's claims against psplab's runs\n\n";
  head += t.str() + "\n";
  head +=
      "## What differs from the paper\n\n"
      "- The robot's numbers are psplab's (docs/model.md §1–3): the paper does not publish its geometry, masses or "
      "drives.\n"
      "- The gains k1 = 40 s⁻¹, k2 = 400 s⁻², D1, φ and η_ξ = 0.5 are not in the paper (docs/model.md §5); its "
      "other constants are used as printed. The supervisor has a boundary layer (the pure sign chatters). The "
      "`paper` preset (the `paper-*` scenarios) has D1 = 0.01 N·m, below the hold torque, and φ = 2 rad/s; psplab's "
      "defaults have D1 = 0.08 N·m with φ = 5 rad/s (the same slope D1/φ) and project the rule weights onto "
      "±0.05 N·m, which keeps the robot under interaction and beats the PID under pushes "
      "([docs/dgfnc-interaction.md](../dgfnc-interaction.md), [docs/dgfnc-defaults.md](../dgfnc-defaults.md)).\n"
      "- psplab's default start leaves rest over `ramp_in` = 0.5 s; the paper's reference speed jumps at t = 0, which "
      "the "
      "`paper-*` scenarios keep. From that jump the start is chaotic with the paper's controller "
      "([docs/dgfnc-startup.md](../dgfnc-startup.md)); at psplab's defaults most circles of the map below pass "
      "even from the jump.\n"
      "- The paper warm-starts with R = 6 trained rules; psplab's warm start takes the rules a cold run learned in its "
      "first 4 s (" +
      per_joint(pw["rules"]["final"]) +
      " per joint), integral reset.\n"
      "- The SOFNN with pruning is psplab's reading of the family the paper argues against (docs/model.md §5); the "
      "paper "
      "compares with none.\n"
      "- The paper reports figures only; the numbers here (RMS, maxima, recovery) are psplab's choice of measures.\n\n";
  body_ = head + body_;
}

}  // namespace psplab::report_detail
