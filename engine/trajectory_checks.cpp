#include "engine/trajectory_checks.hpp"

#include <cmath>
#include <sstream>

#include "engine/trajectory.hpp"

namespace psplab::trajectory_checks {

void require_in(const std::string& field, double value, const Range& range) {
  const bool above_lo = range.lo_open ? value > range.lo : value >= range.lo;
  if (std::isfinite(value) && above_lo && value <= range.hi) return;
  std::ostringstream os;
  os << "must be in " << (range.lo_open ? "(" : "[") << range.lo << ", " << range.hi << "]";
  if (!range.unit.empty()) os << " " << range.unit;
  os << ", got " << value;
  throw TrajectoryError(field, os.str());
}

}  // namespace psplab::trajectory_checks
