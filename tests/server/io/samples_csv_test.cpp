#include "server/io/samples_csv.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "tests/server/io/sample_testing.hpp"

namespace psplab {
namespace {

TEST(SamplesCsv, HeaderIsTheTablesNamesAndRowsReadBackExactly) {
  const StampedSample s = testing::distinct_sample();
  std::ostringstream out;
  write_samples_csv_header(out);
  write_samples_csv_row(out, s);
  std::istringstream in(out.str());
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, sample_fields_csv_header());
  const auto values = sample_values(s);
  const auto cells = testing::split_csv_line(row);
  ASSERT_EQ(cells.size(), kSampleFieldCount) << row;
  for (std::size_t i = 0; i < kSampleFieldCount; ++i) EXPECT_EQ(std::stod(cells[i]), values[i]) << kSampleFieldNames[i];
}

}  // namespace
}  // namespace psplab
