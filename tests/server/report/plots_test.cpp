#include "server/report/plots.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace psplab {
namespace {

namespace fs = std::filesystem;

class ReportPlots : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("psplab-report-plots-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ReportPlots, DataFilesHaveAHeaderAndSevenDigits) {
  write_data(dir_ / "data" / "x.dat", {"a", "b"}, {{1.0, 0.123456789}, {2.5, 1e-9}});
  std::ifstream in(dir_ / "data" / "x.dat");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(text, "# a b\n1 0.1234568\n2.5 1e-09\n");
}

TEST_F(ReportPlots, GnuplotWritesTheSvgAndKeepsTheScript) {
  write_data(dir_ / "data" / "x.dat", {"t", "y"}, {{0, 1}, {1, 2}, {2, 0}});
  const std::string svg = plot(dir_, "line", 400, 300, "plot 'data/x.dat' u 1:2 w l\n");
  EXPECT_EQ(svg, "figures/line.svg");
  std::ifstream in(dir_ / svg);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "figures" / "line.gp"));
  EXPECT_FALSE(gnuplot_version().empty());
}

TEST_F(ReportPlots, AGnuplotErrorIsReportedNotIgnored) {
  EXPECT_THROW(plot(dir_, "broken", 400, 300, "plot 'data/none.dat' u 1:2 w l\n"), std::runtime_error);
}

}  // namespace
}  // namespace psplab
