#include "server/report/report_builder.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "server/report/plots.hpp"

namespace psplab::report_detail {

void Report::interactions() {
  const std::vector<json> rows = sweep("interactions");
  body_ +=
      "### What a class does to it (`assets/sweeps/interactions.json`)\n\n"
      "Seeded random sequences of 2–4 changes on the default circle — pushes of 5–30 N, one gain scaled ×0.5–×2, "
      "payload 0–2 kg, trajectory switches, motor-torque steps of 2–8 mN·m, sensor noise — each run until 5 s after "
      "its last change; a run *ends tracking* with no fault and a tool-error RMS ≤ 50 µm over its last 2 s. The same "
      "sequences for DGFNC at its defaults, DGFNC with the `paper` preset (the controller before the change, "
      "docs/dgfnc-interaction.md) and PID.\n\n";
  struct Count {
    int runs = 0, tracking = 0;
  };
  std::map<std::string, Count> totals;
  std::map<std::string, std::map<std::string, Count>> by_kind;  // kind → controller → count
  std::vector<std::string> controllers;
  for (const json& r : rows) {
    const json& c = r["params"]["controller"];
    const std::string label =
        c["kind"].get<std::string>() + (c.contains("preset") ? " (" + c["preset"].get<std::string>() + ")" : "");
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
    plots += std::string(i ? ", " : "") + "'data/interactions.dat' u ($1 + " +
             fixed(0.25 * (static_cast<double>(i) - 1), 2) + "):" + std::to_string(i + 2) +
             " w boxes fs solid 0.7 title '" + controllers[i] + "'";
  }
  figure("interactions",
         "Share of the interaction sequences that lose the robot (no fault and ≤ 50 µm at the end counts as "
         "kept), by the kinds of change a sequence holds: the paper preset against the defaults and PID.",
         1000, 420,
         "set boxwidth 0.25\nset style fill solid\nset ylabel 'sequences lost [%]'\nset yrange [0:*]\nset xtics (" +
             xtics + ")\nset key top left\nset grid ytics\nplot " + plots + "\n");
  table("interactions", t);
}

}  // namespace psplab::report_detail
