// `psplab sweep` through run_cli: files, progress, shard selection from options and environment.
#include "server/cli/sweep.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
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
  "name": "tiny",
  "base": {"duration": 0.2, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
           "output": {"windows": [{"name": "steady", "from": 0.1, "to": 0.2}]}},
  "parameters": [{"name": "radius", "path": "/trajectory/radius", "values": [0.02, 0.025, 0.03]},
                 {"name": "k1", "path": "/controller/params/k1", "values": [30, 40]}],
  "pass": {"metric": "steady.rms_mm", "max": 100}})";

class CliSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("psplab-cli-sweep-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "sweep.json") << kSweep;
    ::unsetenv("JOB_COMPLETION_INDEX");
    ::unsetenv("PSPLAB_SHARDS");
  }
  void TearDown() override {
    ::unsetenv("JOB_COMPLETION_INDEX");
    ::unsetenv("PSPLAB_SHARDS");
    fs::remove_all(dir_);
  }
  std::string sweep_file() const { return (dir_ / "sweep.json").string(); }
  fs::path dir_;
};

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST_F(CliSweep, WritesRowsDescriptionAndProgress) {
  const CliResult r = cli({"sweep", sweep_file(), "--out", (dir_ / "all").string(), "--jobs", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json info = json::parse(r.out);
  EXPECT_EQ(info["runs"], 6);
  EXPECT_EQ(info["runs_total"], 6);
  EXPECT_EQ(info["shards"], 1);
  EXPECT_EQ(info["passed"], 6);
  EXPECT_EQ(info["jobs"], 2);
  EXPECT_GT(info["simulated_s_per_wall_s"].get<double>(), 0.0);
  EXPECT_EQ(json::parse(std::ifstream(dir_ / "all" / "runs.json")), info);
  EXPECT_EQ(lines_of(dir_ / "all" / "runs.jsonl").size(), 6u);
  EXPECT_FALSE(fs::exists(dir_ / "all" / "runs.jsonl.partial"));
  EXPECT_NE(r.err.find("sweep: 6/6 runs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("runs/s"), std::string::npos);
  EXPECT_NE(r.err.find("simulated s/s"), std::string::npos);
}

TEST_F(CliSweep, ShardFromTheOptionOrFromTheJobIndex) {
  ASSERT_EQ(cli({"sweep", sweep_file(), "--out", dir_.string(), "--shard", "1/4"}).code, 0);
  const auto rows = lines_of(dir_ / "runs-1-of-4.jsonl");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(json::parse(rows[0])["run"], 1);
  EXPECT_EQ(json::parse(rows[1])["run"], 5);

  ::setenv("JOB_COMPLETION_INDEX", "2", 1);
  EXPECT_EQ(cli({"sweep", sweep_file(), "--out", dir_.string()}).code, 2);  // no shard count
  ASSERT_EQ(cli({"sweep", sweep_file(), "--out", dir_.string(), "--shards", "4"}).code, 0);
  EXPECT_EQ(json::parse(std::ifstream(dir_ / "runs-2-of-4.json"))["shard"], 2);
  ::setenv("PSPLAB_SHARDS", "3", 1);
  ASSERT_EQ(cli({"sweep", sweep_file(), "--out", dir_.string()}).code, 0);
  EXPECT_EQ(lines_of(dir_ / "runs-2-of-3.jsonl").size(), 2u);
  ::setenv("JOB_COMPLETION_INDEX", "3", 1);
  const CliResult bad = cli({"sweep", sweep_file(), "--out", dir_.string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("JOB_COMPLETION_INDEX: must be a whole number in [0, 2], got '3'"), std::string::npos)
      << bad.err;
}

TEST_F(CliSweep, BadInputIsNamed) {
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"sweep", sweep_file()}, "--out: is required"},
           {{"sweep", sweep_file(), "--out", "x", "--shard", "4/4"}, "--shard: must be a whole number in [0, 3]"},
           {{"sweep", sweep_file(), "--out", "x", "--shard", "1"}, "--shard: expects I/N"},
           {{"sweep", sweep_file(), "--out", "x", "--jobs", "0"}, "--jobs: must be a whole number in [1, 1024]"},
           {{"sweep", sweep_file(), "--out", "x", "--shards", "2"}, "--shards: needs JOB_COMPLETION_INDEX"},
           {{"sweep", (dir_ / "none.json").string(), "--out", "x"}, "SWEEP.json: cannot open"},
       }) {
    const CliResult r = cli(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace psplab
