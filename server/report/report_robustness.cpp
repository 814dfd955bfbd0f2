#include "server/report/report_builder.hpp"

#include "server/report/plots.hpp"
#include "server/report/summary_cells.hpp"

namespace psplab::report_detail {

void Report::robustness() {
  body_ +=
      "### DGFNC under parameter variation (`assets/sweeps/robustness-*.json`)\n\n"
      "The default circle (ramp-in 0.5 s) at psplab's defaults, one condition changed at a time and not told to the "
      "controller. Steady RMS over [2, 8] s; the dashed line is the 10 µm bar.\n\n";
  struct Axis {
    std::string sweep, param, label;
    double scale;
  };
  const std::vector<Axis> axes = {{"robustness-payload", "payload_kg", "payload [kg]", 1},
                                  {"robustness-friction", "friction_factor", "motor friction × nominal", 1},
                                  {"robustness-noise", "noise_level", "sensor noise level L (σ_Θ = L·0.1 mrad)", 1},
                                  {"robustness-control-rate", "control_period_s", "control rate [Hz]", 0}};
  std::string body =
      "set multiplot layout 2,2\nset logscale y\nset yrange [0.5:*]\nset ylabel 'steady RMS [µm]'\n"
      "set key top left font ',9'\n";
  MarkdownTable t(
      {"condition", "value", "steady RMS [µm]", "steady max [µm]", "rules at end (3 joints)", "pass", "fault"});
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
    body += std::string(a.scale == 0 ? "set logscale x 2\nset xtics (250, 500, 1000, 2000)\n"
                                     : "unset logscale x\nset xtics auto\n") +
            "set xlabel '" + a.label + "'\n" + "plot '" + file + "' u 1:2 w lp lt 1 pt 7 title 'steady RMS', " +
            std::to_string(1e3 * kBarMm) +
            " w l lt 2 dt 2 title 'bar', '' u 1:($3 > 0 ? 1 : NaN) w p pt 2 ps 2 lt 2 title 'fault'\n";
  }
  figure("robustness",
         "DGFNC's steady tool-error RMS on the circle against payload, motor friction, sensor noise and "
         "control rate (a cross at 1 µm marks a run stopped by a fault).",
         1000, 750, body + "unset multiplot\n");
  table("robustness", t);
}

}  // namespace psplab::report_detail
