#include "server/report/markdown.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace psplab {
namespace {

TEST(ReportMarkdown, NumbersAreFormattedFixedAndLocaleFree) {
  EXPECT_EQ(sig(0.0024076327965), "0.00241");
  EXPECT_EQ(sig(2112.4, 3), "2.11e+03");
  EXPECT_EQ(sig(14.7, 2), "15");
  EXPECT_EQ(sig(std::nan("")), "–");
  EXPECT_EQ(fixed(0.26512, 3), "0.265");
  EXPECT_EQ(fixed(-1.0, 1), "-1.0");
}

TEST(ReportMarkdown, TablesHaveAHeaderARuleAndRowsOfTheSameWidth) {
  MarkdownTable t({"a", "b"});
  EXPECT_EQ(t.rows(), 0u);
  t.add({"1", "2"});
  EXPECT_EQ(t.str(), "| a | b |\n|---|---|\n| 1 | 2 |\n");
  EXPECT_THROW(t.add({"only one"}), std::logic_error);
}

}  // namespace
}  // namespace psplab
