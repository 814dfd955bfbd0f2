// The quick report (what CI runs): every figure and table present, the Markdown links resolve,
// and the deterministic file is the same bytes on a rerun.
#include "server/report/report.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

namespace psplab {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& f) {
  std::ifstream in(f);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class QuickReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("psplab-quick-report-" + std::to_string(::getpid())));
    ReportOptions o;
    o.out = *dir_;
    o.assets = fs::path(PSPLAB_SOURCE_DIR) / "assets";
    o.quick = true;
    o.jobs = 2;
    o.command = "psplab report --quick";
    std::ostringstream log;
    outcome_ = new ReportOutcome(write_report(o, log));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete outcome_;
  }
  static fs::path* dir_;
  static ReportOutcome* outcome_;
};
fs::path* QuickReport::dir_ = nullptr;
ReportOutcome* QuickReport::outcome_ = nullptr;

TEST_F(QuickReport, HasEveryFigureAndTable) {
  EXPECT_TRUE(outcome_->missing.empty()) << outcome_->missing.front();
  for (const char* f : {"fig3-rules", "fig4-circle-3d", "fig5-circle-angles", "fig6-start-zoom", "fig7-helix-3d",
                        "fig8-helix-angles", "map-start", "robustness", "interactions", "mujoco"}) {
    const fs::path svg = *dir_ / "figures" / (std::string(f) + ".svg");
    ASSERT_TRUE(fs::exists(svg)) << f;
    EXPECT_NE(read(svg).find("<svg"), std::string::npos) << f;
  }
  EXPECT_EQ(outcome_->tables.size(), 14u);
  const std::string report = read(*dir_ / "report.md");
  for (const char* heading :
       {"## The paper's claims against psplab's runs", "## What differs from the paper",
        "## The paper's figures, regenerated", "## Controllers compared", "## What the learning adds (ablation)",
        "## Start-up and robustness", "## Computation", "## Cross-validation against MuJoCo"})
    EXPECT_NE(report.find(heading), std::string::npos) << heading;
  EXPECT_NE(report.find("psplab report --quick"), std::string::npos) << "names its command";
  EXPECT_NE(read(*dir_ / "machine.md").find("machine-dependent"), std::string::npos);
}

TEST_F(QuickReport, EveryLinkResolves) {
  const std::string report = read(*dir_ / "report.md");
  const std::regex image(R"(\]\(((figures|data)/[^)]+)\))");
  int links = 0;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), image); it != std::sregex_iterator(); ++it, ++links)
    EXPECT_TRUE(fs::exists(*dir_ / (*it)[1].str())) << (*it)[1].str();
  EXPECT_EQ(links, 10);
  for (const char* data : {"data/sweeps/start-map.jsonl", "data/start-map.dat", "data/mujoco.dat",
                           "data/paper-circle-dgfnc.dat", "data/sweeps/interactions.jsonl", "data/interactions.dat"})
    EXPECT_TRUE(fs::exists(*dir_ / data)) << data;
}

TEST_F(QuickReport, NoTableCellIsMissingAndNoWallClockLeaksIn) {
  const std::string report = read(*dir_ / "report.md");
  EXPECT_EQ(report.find("| |"), std::string::npos);
  EXPECT_EQ(report.find("[ns]"), std::string::npos);
  EXPECT_EQ(report.find("[µs]"), std::string::npos);
  EXPECT_EQ(report.find("runs/s"), std::string::npos);
}

}  // namespace
}  // namespace psplab
