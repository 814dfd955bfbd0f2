// deploy/sweep-job.yaml and sweep-merge.yaml: valid YAML (parsed by python3-yaml), an Indexed Job on
// the project's image that reads its shard from JOB_COMPLETION_INDEX, with a shard count that
// matches, running a sweep file that exists and parses.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "server/batch/sweep_file.hpp"
#include "tests/deploy/yaml_documents.hpp"

namespace psplab {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

TEST(SweepJob, IsAnIndexedJobOnTheProjectImage) {
  const json docs = load_yaml(kSource / "deploy" / "sweep-job.yaml");
  const json& job = find_kind(docs, "Job");
  EXPECT_EQ(job["apiVersion"], "batch/v1");
  EXPECT_EQ(job["spec"]["completionMode"], "Indexed");
  const json& container = job["spec"]["template"]["spec"]["containers"][0];
  EXPECT_EQ(container["image"], "psplab:latest");  // `docker build -t psplab .`, see deploy/README.md

  std::string index_source, shards;
  for (const json& e : container["env"]) {
    if (e["name"] == "JOB_COMPLETION_INDEX") index_source = e["valueFrom"]["fieldRef"]["fieldPath"];
    if (e["name"] == "PSPLAB_SHARDS") shards = e["value"];
  }
  EXPECT_EQ(index_source, "metadata.annotations['batch.kubernetes.io/job-completion-index']");
  EXPECT_EQ(shards, std::to_string(job["spec"]["completions"].get<int>()));

  const json& args = container["args"];
  ASSERT_GE(args.size(), 4u);
  EXPECT_EQ(args[0], "sweep");
  EXPECT_GT(load_sweep(kSource / args[1].get<std::string>()).run_count(), 0);
  EXPECT_EQ(args[2], "--out");

  const std::string claim = job["spec"]["template"]["spec"]["volumes"][0]["persistentVolumeClaim"]["claimName"];
  EXPECT_EQ(find_kind(docs, "PersistentVolumeClaim")["metadata"]["name"], claim);
}

TEST(SweepJob, TheMergeJobReadsWhatTheSweepWrites) {
  const json sweep = find_kind(load_yaml(kSource / "deploy" / "sweep-job.yaml"), "Job");
  const json merge = find_kind(load_yaml(kSource / "deploy" / "sweep-merge.yaml"), "Job");
  const json& args = merge["spec"]["template"]["spec"]["containers"][0]["args"];
  EXPECT_EQ(args[0], "sweep-merge");
  EXPECT_EQ(args[1], sweep["spec"]["template"]["spec"]["containers"][0]["args"][3]);
  EXPECT_EQ(merge["spec"]["template"]["spec"]["containers"][0]["image"], "psplab:latest");
}

TEST(SweepJob, BrokenYamlIsRefused) {
  const fs::path bad = fs::temp_directory_path() / "psplab-bad.yaml";
  std::FILE* f = std::fopen(bad.c_str(), "w");
  std::fputs("kind: Job\n  spec: [unclosed\n", f);
  std::fclose(f);
  EXPECT_THROW(load_yaml(bad), std::runtime_error);
  fs::remove(bad);
}

}  // namespace
}  // namespace psplab
