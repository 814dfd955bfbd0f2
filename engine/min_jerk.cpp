#include "engine/min_jerk.hpp"

namespace psplab {

MinJerkSample min_jerk(double x) {
  if (x <= 0.0) return {0.0, 0.0, 0.0, 0.0};
  if (x >= 1.0) return {1.0, 0.0, 0.0, x - 0.5};
  const double x2 = x * x;
  const double x3 = x2 * x;
  return {
      x3 * (10.0 + x * (-15.0 + 6.0 * x)),
      x2 * (30.0 + x * (-60.0 + 30.0 * x)),
      x * (60.0 + x * (-180.0 + 120.0 * x)),
      x3 * x * (2.5 + x * (-3.0 + x)),
  };
}

}  // namespace psplab
