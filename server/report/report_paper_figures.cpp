#include "server/report/report_builder.hpp"

#include "server/report/plots.hpp"

namespace psplab::report_detail {

void Report::paper_figures() {
  const ControllerCase& dgfnc = kControllers[0];
  const ControllerCase& sofnn = kControllers[1];
  for (const char* s : {"paper-circle", "circle-dgfnc", "paper-helix", "helix-dgfnc", "paper-warmstart"})
    record(s, dgfnc);
  record("paper-circle", sofnn);
  body_ +=
      "## The paper's figures, regenerated\n\n"
      "Each figure puts the paper's start (`paper-*` scenarios: `ramp_in` 0, the reference speed jumps at t = 0) "
      "beside "
      "psplab's default (the same trajectory leaving rest over `ramp_in` = 0.5 s). DGFNC with the `paper` preset "
      "(the paper's controller) from the paper's start, at psplab's defaults from the default start, starting with "
      "no rules unless it is the warm start.\n\n";

  const std::string pc = data_file("paper-circle", "dgfnc", false), pcz = data_file("paper-circle", "dgfnc", true);
  const std::string ps = data_file("paper-circle", "sofnn", false), psz = data_file("paper-circle", "sofnn", true);
  const std::string dc = data_file("circle-dgfnc", "dgfnc", false), dcz = data_file("circle-dgfnc", "dgfnc", true);
  const std::string ph = data_file("paper-helix", "dgfnc", false), dh = data_file("helix-dgfnc", "dgfnc", false);
  const std::string pwz = data_file("paper-warmstart", "dgfnc", true);

  auto rules_panel = [](const std::string& trace, const std::string& zoom, const std::string& title) {
    return "set title '" + title +
           "'\nset xlabel 't [s]'\nset ylabel 'rules R'\nset yrange [0:27]\n"
           "plot for [j=1:3] '" +
           zoom + "' u 1:(column(20+j)) w steps lt j title sprintf('joint %d', j), for [j=1:3] '" + trace +
           "' u ($1 > 1 ? $1 : NaN):(column(20+j)) w steps lt j\n";
  };
  figure("fig3-rules",
         "Fig. 3 — rules per joint over time: DGFNC from the paper's start (top), the SOFNN with pruning from "
         "the same start (middle), DGFNC from the default smooth start (bottom).",
         900, 800,
         "set multiplot layout 3,1\nset key top right\n" + rules_panel(pc, pcz, "DGFNC, paper start (paper-circle)") +
             rules_panel(ps, psz, "SOFNN with pruning, paper start") +
             rules_panel(dc, dcz, "DGFNC, default start (circle-dgfnc)") + "unset multiplot\n");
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
  paths_figure("fig4-circle-3d",
               "Fig. 4 — tool tip desired and actual on the circle (r = 30 mm, T = 4 s): the paper's start "
               "(left), the default start (right).",
               pc, dc);
  angles_figure("fig5-circle-angles",
                "Fig. 5 — motor angles desired (dashed) and actual on the circle, and their errors: the "
                "paper's start (left), the default start (right).",
                pc, dc);
  figure("fig6-start-zoom",
         "Fig. 6 — the first 0.6 s zoomed: motor angles desired (dashed) and actual from the paper's jump "
         "start with no rules (cold), from the same start with the rules a cold run learned in 4 s (warm, "
         "paper-warmstart), and from the default smooth start; below, the tool-tip error (log scale).",
         1200, 700,
         "set multiplot layout 2,3\nset key top left font ',9'\n" +
             angle_panel(pcz, "paper start, cold", "set xrange [0:0.6]\n") +
             angle_panel(pwz, "paper start, warm", "set xrange [0:0.6]\n") +
             angle_panel(dcz, "default start, cold", "set xrange [0:0.6]\n") +
             "set logscale y\nset ylabel 'tool error [µm]'\nset yrange [0.01:5000]\nunset key\n"
             "set title 'paper start, cold'\nplot '" +
             pcz +
             "' u 1:8 w l lt 2\n"
             "set title 'paper start, warm'\nplot '" +
             pwz +
             "' u 1:8 w l lt 2\n"
             "set title 'default start, cold'\nplot '" +
             dcz + "' u 1:8 w l lt 2\nunset multiplot\n");
  paths_figure("fig7-helix-3d",
               "Fig. 7 — tool tip desired and actual on the helix (3 turns rising 40 mm): the paper's start "
               "(left; the run stops at a fault), the default start (right).",
               ph, dh);
  angles_figure("fig8-helix-angles",
                "Fig. 8 — motor angles desired (dashed) and actual on the helix, and their errors: the "
                "paper's start (left), the default start (right).",
                ph, dh);
}

}  // namespace psplab::report_detail
