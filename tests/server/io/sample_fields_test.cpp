#include "server/io/sample_fields.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "tests/server/io/sample_testing.hpp"

namespace psplab {
namespace {

TEST(SampleFields, NamesAreUniqueIdentifiersWithSiUnits) {
  const std::set<std::string_view> units = {"1", "s", "m", "rad", "rad/s", "N·m", "ns"};
  std::set<std::string_view> names;
  for (const SampleField& f : kSampleFieldTable) {
    EXPECT_TRUE(std::regex_match(std::string(f.name), std::regex("[a-z][a-z0-9_]*"))) << f.name;
    EXPECT_TRUE(names.insert(f.name).second) << f.name << " twice";
    EXPECT_TRUE(units.contains(f.unit)) << f.name << ": " << f.unit;
    EXPECT_FALSE(f.meaning.empty()) << f.name;
    EXPECT_TRUE(f.get != nullptr) << f.name;
  }
}

TEST(SampleFields, EveryFieldReadsItsMember) {
  const StampedSample s = testing::distinct_sample();
  const Sample& x = s.sample;
  std::map<std::string, double> expected = {{"step", 7},
                                            {"time", x.time},
                                            {"tool_error", 0.5},
                                            {"saturated", 1 + 4},
                                            {"at_stop", 2 + 4},
                                            {"disturbances", 2 + 8},
                                            {"loop_time", 1e-3},
                                            {"compute_time", 1.0 / 3.0},
                                            {"wall_ns", 123456789012.0},
                                            {"robot", 2}};
  const auto each = [&](const std::string& prefix, const std::array<std::string, 3>& suffix, auto value) {
    for (int i = 0; i < 3; ++i) expected[prefix + suffix[i]] = value(i);
  };
  const std::array<std::string, 3> xyz = {"x", "y", "z"}, joints = {"1", "2", "3"};
  each("tool_des_", xyz, [&](int i) { return x.tool_desired(i); });
  each("tool_", xyz, [&](int i) { return x.tool_actual(i); });
  each("theta_ref_", joints, [&](int i) { return x.angle_desired(i); });
  each("theta_", joints, [&](int i) { return x.angle_actual(i); });
  each("e_", joints, [&](int i) { return x.angle_error(i); });
  each("edot_", joints, [&](int i) { return x.rate_error(i); });
  each("tau_", joints, [&](int i) { return x.torque(i); });
  each("u_fnn_", joints, [&](int i) { return x.u_fnn(i); });
  each("u_smc_", joints, [&](int i) { return x.u_smc(i); });
  each("s_", joints, [&](int i) { return x.surface(i); });
  each("rules_", joints, [&](int i) { return x.rules[i]; });
  ASSERT_EQ(expected.size(), kSampleFieldCount);
  const auto values = sample_values(s);
  for (std::size_t i = 0; i < kSampleFieldCount; ++i) {
    const SampleField& f = kSampleFieldTable[i];
    ASSERT_TRUE(expected.contains(std::string(f.name))) << f.name;
    EXPECT_EQ(f.get(s), expected.at(std::string(f.name))) << f.name;
    EXPECT_EQ(values[i], f.get(s)) << f.name;
    if (f.whole) {
      EXPECT_EQ(values[i], std::trunc(values[i])) << f.name;
    }
  }
}

TEST(SampleFields, TheFirstColumnsKeepTheirPlaces) {
  // Readers of state frames by position (before the hello named the columns) still find these.
  EXPECT_EQ(kSampleFieldNames[0], "step");
  EXPECT_EQ(kSampleFieldNames[1], "time");
  EXPECT_EQ(kSampleFieldNames[8], "tool_error");
  EXPECT_EQ(kSampleFieldNames[41], "wall_ns");
  EXPECT_EQ(kSampleFieldNames.back(), "robot");
}

TEST(SampleFields, IndexAndCsvHeader) {
  for (std::size_t i = 0; i < kSampleFieldCount; ++i) EXPECT_EQ(sample_field_index(kSampleFieldNames[i]), i);
  EXPECT_EQ(sample_field_index("tool_actual"), kSampleFieldCount);
  std::string joined;
  for (std::string_view name : kSampleFieldNames) joined.append(joined.empty() ? "" : ",").append(name);
  EXPECT_EQ(sample_fields_csv_header(), joined);
}

/// The rows of the table under "## Sample fields" in docs/protocol.md.
std::vector<std::string> documented_rows() {
  std::ifstream doc(std::string(PSPLAB_SOURCE_DIR) + "/docs/protocol.md");
  std::vector<std::string> rows;
  bool in_section = false, in_table = false;
  for (std::string line; std::getline(doc, line);) {
    if (line.starts_with("## ")) in_section = line == "## Sample fields";
    if (!in_section) continue;
    if (line.starts_with("|---")) {
      in_table = true;
    } else if (in_table) {
      if (!line.starts_with("|")) break;
      rows.push_back(line);
    }
  }
  return rows;
}

TEST(SampleFields, DocumentedInTheProtocol) {
  std::vector<std::string> expected;
  std::string table = "| name | unit | meaning |\n|---|---|---|\n";
  for (const SampleField& f : kSampleFieldTable) {
    expected.push_back("| `" + std::string(f.name) + "` | " + std::string(f.unit) + " | " + std::string(f.meaning) +
                       " |");
    table += expected.back() + "\n";
  }
  EXPECT_EQ(documented_rows(), expected) << "docs/protocol.md \"Sample fields\" should have the table\n" << table;
}

}  // namespace
}  // namespace psplab
