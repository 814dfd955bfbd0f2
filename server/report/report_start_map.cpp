#include "server/report/report_builder.hpp"

#include "server/report/plots.hpp"

namespace psplab::report_detail {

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
  body_ +=
      "## Start-up and robustness\n\n### The start-up as a map (`assets/sweeps/start-map.json`)\n\n"
      "DGFNC at psplab's defaults from rest on circles of radius 10–50 mm and period 2–8 s; a run passes when the "
      "tool-error RMS over "
      "[2, 8] s is at most 10 µm and no fault stopped it. The paper's jump start (`ramp_in` 0) against the default "
      "ramp-in.\n\n";
  auto panel = [](double ramp) {
    const std::string r = fixed(ramp, 1);
    return "set title 'ramp\\_in = " + r +
           " s'\nset xlabel 'period [s]'\nset ylabel 'radius [mm]'\nset xrange [1.5:8.5]\n"
           "set yrange [7:53]\nplot 'data/start-map.dat' u ($1 == " +
           r +
           " && $4 == 1 ? $3 : NaN):2 w p pt 5 ps 2.2 lc rgb '#2ca02c' "
           "title 'pass', '' u ($1 == " +
           r + " && $4 == 0 ? $3 : NaN):2 w p pt 5 ps 2.2 lc rgb '#d62728' title 'fail'\n";
  };
  std::string body = "set multiplot layout 1," + std::to_string(counts.size()) +
                     "\nset key outside bottom center horizontal\nset bmargin 6\n";
  for (const auto& [ramp, _] : counts) body += panel(ramp);
  figure("map-start",
         "Pass (green) or fail (red) of the 10 µm bar over radius × period: the paper's jump start (left) and "
         "the default 0.5 s ramp-in (right).",
         1000, 450, body + "unset multiplot\n");
  MarkdownTable t({"ramp_in [s]", "runs", "passed", "failed"});
  for (const auto& [ramp, c] : counts)
    t.add({fixed(ramp, 1), std::to_string(c.second), std::to_string(c.first), std::to_string(c.second - c.first)});
  table("start map counts", t);
}

}  // namespace psplab::report_detail
