#include "server/batch/sweep_run.hpp"

#include <gtest/gtest.h>

namespace psplab {
namespace {

using nlohmann::json;

Sweep small_sweep() {
  return parse_sweep(json::parse(R"({
    "base": {"duration": 0.3, "trajectory": {"kind": "circle", "radius": 0.02}, "controller": {"kind": "dgfnc"},
             "timeline": [{"time": 0.1, "payload": 1.0}],
             "output": {"windows": [{"name": "late", "from": 0.2, "to": 0.3}]}},
    "parameters": [{"name": "radius", "path": "/trajectory/radius", "values": [0.02, 0.06]},
                   {"name": "centre", "path": "/trajectory/centre", "values": [[0, 0, 0.4], [0.04, 0, 0.4]]},
                   {"name": "kind", "path": "/controller/kind", "values": ["dgfnc", "pid"]}],
    "pass": {"metric": "late.rms_mm", "max": 1.0}})"),
                     ".");
}

TEST(SweepRun, ShardsSplitRunsRoundRobin) {
  EXPECT_EQ(shard_size(10, {0, 3}), 4);
  EXPECT_EQ(shard_size(10, {2, 3}), 3);
  EXPECT_EQ(shard_size(2, {2, 3}), 0);
  EXPECT_EQ(shard_stem({}), "runs");
  EXPECT_EQ(shard_stem({1, 4}), "runs-1-of-4");
}

TEST(SweepRun, ARowIsDeterministicAndHoldsTheMetrics) {
  const Sweep s = small_sweep();
  const SweepRow a = run_sweep_row(s, 1), b = run_sweep_row(s, 1);
  EXPECT_EQ(a.row.dump(), b.row.dump());  // bit for bit, no wall-clock inside
  EXPECT_EQ(a.row["run"], 1);
  EXPECT_EQ(a.row["params"], json::parse(R"({"radius": 0.02, "centre": [0, 0, 0.4], "kind": "pid"})"));
  const json& m = a.row["metrics"];
  for (const char* key : {"completed", "late.rms_mm", "late.max_mm", "max_mm", "torque_max_nm", "saturation_s", "rules",
                          "rules_added", "peak_mm", "recovery_s", "pass"})
    EXPECT_TRUE(m.contains(key)) << key;
  EXPECT_EQ(m["rules"], 0);  // PID has no rules
  EXPECT_GT(m["peak_mm"].get<double>(), 0.0);
  EXPECT_NEAR(a.simulated, 0.3, 1e-9);
}

TEST(SweepRun, AnInvalidCombinationIsARowWithItsError) {
  // radius 0.06 and centre x = 0.04 m are each fine, but together the circle leaves the workspace.
  const SweepRow r = run_sweep_row(small_sweep(), 6);
  EXPECT_FALSE(r.row.contains("metrics"));
  EXPECT_NE(r.row["error"].get<std::string>().find("trajectory"), std::string::npos) << r.row.dump();
}

TEST(SweepRun, RowsComeInRunOrderWhateverTheThreadCount) {
  const Sweep s = small_sweep();
  std::vector<std::string> one, three;
  const SweepProgress p1 = run_sweep(
      s, {}, 1, [&](const json& row) { one.push_back(row.dump()); }, [](const SweepProgress&) {});
  run_sweep(
      s, {}, 3, [&](const json& row) { three.push_back(row.dump()); }, [](const SweepProgress&) {});
  EXPECT_EQ(one, three);
  ASSERT_EQ(one.size(), 8u);
  for (std::size_t k = 0; k < one.size(); ++k) EXPECT_EQ(json::parse(one[k])["run"], k);
  EXPECT_EQ(p1.done, 8);
  EXPECT_NEAR(p1.simulated, 6 * 0.3, 1e-9);  // the two unreachable runs simulate nothing
  std::vector<long> shard_runs;
  run_sweep(
      s, {1, 4}, 2, [&](const json& row) { shard_runs.push_back(row["run"].get<long>()); },
      [](const SweepProgress&) {});
  EXPECT_EQ(shard_runs, (std::vector<long>{1, 5}));
}

}  // namespace
}  // namespace psplab
