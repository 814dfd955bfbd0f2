// Robustness to what a class does (assets/sweeps/interactions.json): 200 seeded interaction sequences
// (server/batch/interaction.hpp) for DGFNC at its defaults, DGFNC with the paper preset and PID. Prints the
// count that ends tracking per controller and per kind of change; DGFNC at its defaults must end
// tracking in at least 99 % of them (docs/dgfnc-interaction.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <thread>

#include "server/batch/sweep_run.hpp"

namespace psplab {
namespace {

using nlohmann::json;

struct Tally {
  int runs = 0;
  int tracking = 0;
  std::map<std::string, std::pair<int, int>> by_kind;  ///< kind → (sequences with it, of them tracking)
};

TEST(InteractionSweep, DefaultsEndTrackingInNinetyNinePercent) {
  const Sweep sweep = load_sweep(std::string(PSPLAB_SOURCE_DIR) + "/assets/sweeps/interactions.json");
  ASSERT_EQ(sweep.run_count(), 600);
  std::map<std::string, Tally> tallies;
  std::vector<std::string> lost_defaults;
  const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run_sweep(
      sweep, {}, jobs,
      [&](const json& row) {
        ASSERT_FALSE(row.contains("error")) << row.dump();
        const std::string controller = row["params"]["controller"].dump();
        const bool tracking = row["metrics"]["pass"].get<bool>();
        Tally& t = tallies[controller];
        ++t.runs;
        t.tracking += tracking;
        std::set<std::string> kinds(row["sequence"].begin(), row["sequence"].end());
        for (const std::string& kind : kinds) {
          ++t.by_kind[kind].first;
          t.by_kind[kind].second += tracking;
        }
        if (!tracking && controller == R"({"kind":"dgfnc"})") lost_defaults.push_back(row.dump());
      },
      [](const SweepProgress&) {}, 60.0);
  for (const auto& [controller, t] : tallies) {
    std::cout << controller << ": " << t.tracking << " of " << t.runs << " end tracking;";
    for (const auto& [kind, counts] : t.by_kind)
      std::cout << " " << kind << " " << counts.second << "/" << counts.first;
    std::cout << "\n";
  }
  for (const std::string& row : lost_defaults) std::cout << "lost at the defaults: " << row << "\n";
  const Tally& defaults = tallies[R"({"kind":"dgfnc"})"];
  const Tally& paper = tallies[R"({"kind":"dgfnc","preset":"paper"})"];
  ASSERT_EQ(defaults.runs, 200);
  ASSERT_EQ(paper.runs, 200);
  EXPECT_GE(defaults.tracking, 198);
  // The paper's controller is kept as it is: it still loses some of the same sequences.
  EXPECT_LT(paper.tracking, defaults.tracking);
}

}  // namespace
}  // namespace psplab
