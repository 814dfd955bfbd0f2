// `psplab sweep-merge`: sharded-then-merged equals unsharded, line for line; ranking; refusals.
#include "server/cli/sweep_merge.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/server/cli/cli_result.hpp"

namespace psplab {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kSweep = R"({
  "base": {"duration": 0.25, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
           "output": {"windows": [{"name": "steady", "from": 0.1, "to": 0.25}]}},
  "mode": "random", "samples": 7, "seed": 3,
  "parameters": [{"name": "period", "path": "/trajectory/period", "range": {"from": 2, "to": 6}},
                 {"name": "kind", "path": "/controller/kind", "values": ["dgfnc", "pid", "sofnn"]}]})";

std::string read_file(const fs::path& f) {
  std::ifstream in(f);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class CliSweepMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("psplab-cli-sweep-merge-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "sweep.json") << kSweep;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string sweep(const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"sweep", (dir_ / "sweep.json").string(), "--out", (dir_ / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = cli(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return (dir_ / out).string();
  }
  fs::path dir_;
};

TEST_F(CliSweepMerge, ShardedThenMergedEqualsUnshardedLineForLine) {
  const std::string whole = sweep("whole", {"--jobs", "1"});
  // Three shards in two folders, on different thread counts.
  const std::string a = sweep("a", {"--shard", "0/3", "--jobs", "2"});
  sweep("a", {"--shard", "2/3", "--jobs", "1"});
  const std::string b = sweep("b", {"--shard", "1/3", "--jobs", "3"});
  const CliResult merged = cli({"sweep-merge", a, b});
  ASSERT_EQ(merged.code, 0) << merged.err;
  const std::string expected = read_file(fs::path(whole) / "runs.jsonl");
  EXPECT_EQ(merged.out, expected);
  std::istringstream lines(expected);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) EXPECT_EQ(json::parse(line)["run"], n);
  EXPECT_EQ(n, 7);
  ASSERT_EQ(cli({"sweep-merge", b, a, "--out", (dir_ / "merged.jsonl").string()}).code, 0);
  EXPECT_EQ(read_file(dir_ / "merged.jsonl"), expected);
}

TEST_F(CliSweepMerge, RanksCompletedRunsByAMetric) {
  const std::string whole = sweep("whole");
  const CliResult r = cli({"sweep-merge", whole, "--rank", "steady.rms_mm", "--top", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<json> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(json::parse(line));
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i]["rank"], i + 1);
  EXPECT_LE(rows[0]["metrics"]["steady.rms_mm"].get<double>(), rows[1]["metrics"]["steady.rms_mm"].get<double>());
  EXPECT_LE(rows[1]["metrics"]["steady.rms_mm"].get<double>(), rows[2]["metrics"]["steady.rms_mm"].get<double>());
  const CliResult down = cli({"sweep-merge", whole, "--rank", "steady.rms_mm", "--descending", "--top", "1"});
  EXPECT_GE(json::parse(down.out)["metrics"]["steady.rms_mm"].get<double>(),
            rows[2]["metrics"]["steady.rms_mm"].get<double>());
  const CliResult typo = cli({"sweep-merge", whole, "--rank", "steady.rms"});
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.err.find("--rank: no completed run has a number for \"steady.rms\""), std::string::npos) << typo.err;
}

TEST_F(CliSweepMerge, RefusesIncompleteOrMixedShards) {
  const std::string a = sweep("a", {"--shard", "0/2"});
  CliResult r = cli({"sweep-merge", a});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("shards missing: 1 of 2"), std::string::npos) << r.err;
  r = cli({"sweep-merge", a, a});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("repeats shard 0"), std::string::npos) << r.err;

  std::string other = kSweep;
  other.replace(other.find("\"seed\": 3"), 9, "\"seed\": 4");
  std::ofstream(dir_ / "other.json") << other;
  ASSERT_EQ(cli({"sweep", (dir_ / "other.json").string(), "--out", (dir_ / "o").string(), "--shard", "1/2"}).code, 0);
  r = cli({"sweep-merge", a, (dir_ / "o").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("belongs to another sweep"), std::string::npos) << r.err;

  const std::string whole = sweep("whole");
  std::ofstream(fs::path(whole) / "runs.jsonl", std::ios::app) << "{\"run\": 3}\n";
  r = cli({"sweep-merge", whole});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("run 3 appears twice"), std::string::npos) << r.err;
  r = cli({"sweep-merge", (dir_ / "empty").string()});
  EXPECT_EQ(r.code, 2);
}

}  // namespace
}  // namespace psplab
