#include "engine/trajectory_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "engine/trajectory.hpp"

namespace psplab::trajectory_checks {
namespace {

/// The message require_in throws for `value` in `range`, or "" when it accepts the value.
std::string refusal(double value, const Range& range) {
  try {
    require_in("kind.field", value, range);
    return "";
  } catch (const TrajectoryError& e) {
    EXPECT_EQ(e.field(), "kind.field");
    return e.what();
  }
}

TEST(TrajectoryChecks, ClosedRangeAcceptsBothEdges) {
  EXPECT_EQ(refusal(0.1, closed(0.1, 3600.0, "s")), "");
  EXPECT_EQ(refusal(3600.0, closed(0.1, 3600.0, "s")), "");
  EXPECT_EQ(refusal(0.0999, closed(0.1, 3600.0, "s")), "kind.field: must be in [0.1, 3600] s, got 0.0999");
}

TEST(TrajectoryChecks, LeftOpenRangeRefusesItsLowerEdge) {
  EXPECT_EQ(refusal(0.0, left_open(0.0, 0.2, "m")), "kind.field: must be in (0, 0.2] m, got 0");
  EXPECT_EQ(refusal(0.2, left_open(0.0, 0.2, "m")), "");
  EXPECT_EQ(refusal(0.25, left_open(0.0, 0.2, "m")), "kind.field: must be in (0, 0.2] m, got 0.25");
}

TEST(TrajectoryChecks, NonFiniteValuesAreRefusedWhateverTheRange) {
  const double max = std::numeric_limits<double>::max();
  EXPECT_NE(refusal(std::nan(""), closed(-max, max, "")), "");
  EXPECT_NE(refusal(std::numeric_limits<double>::infinity(), closed(0.0, max, "s")), "");
  EXPECT_EQ(refusal(2.0, closed(0.0, 5.0, "")), "");
  EXPECT_EQ(refusal(7.0, closed(0.0, 5.0, "")), "kind.field: must be in [0, 5], got 7");
}

}  // namespace
}  // namespace psplab::trajectory_checks
