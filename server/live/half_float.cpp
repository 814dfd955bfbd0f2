#include "server/live/half_float.hpp"

#include <cmath>
#include <limits>

namespace psplab::live {
namespace {

constexpr std::uint16_t kMaxFinite = 0x7bff;  ///< kHalfMax
constexpr std::uint16_t kQuietNan = 0x7e00;

std::uint16_t bits(unsigned sign, unsigned exponent, unsigned mantissa) {
  return static_cast<std::uint16_t>(sign | (exponent << 10) | mantissa);
}

}  // namespace

std::uint16_t to_half(double x) {
  const unsigned sign = std::signbit(x) ? 0x8000u : 0u;
  if (std::isnan(x)) return kQuietNan;
  const double a = std::fabs(x);
  if (a >= kHalfMax) return bits(sign, 0, kMaxFinite);
  // a = m · 2^e with m in [0.5, 1): a half keeps 11 significant bits, fewer below 2^-14 (subnormal).
  int e = 0;
  std::frexp(a, &e);
  const int shift = e < -13 ? 24 : 11 - e;                // the quantum is 2^-shift
  const double q = std::nearbyint(std::ldexp(a, shift));  // to nearest, ties to even (the default mode)
  const double rounded = std::ldexp(q, -shift);
  if (rounded > kHalfMax) return bits(sign, 0, kMaxFinite);
  if (rounded < 0x1p-14) return bits(sign, 0, static_cast<unsigned>(q));  // subnormal: q · 2^-24
  int re = 0;
  const double m = std::frexp(rounded, &re);  // rounded = m · 2^re, m in [0.5, 1)
  return bits(sign, static_cast<unsigned>(re - 1 + 15), static_cast<unsigned>(std::ldexp(m, 11)) - 1024u);
}

double from_half(std::uint16_t h) {
  const double sign = (h & 0x8000u) != 0 ? -1.0 : 1.0;
  const int exponent = (h >> 10) & 0x1f;
  const int mantissa = h & 0x3ff;
  if (exponent == 0) return sign * std::ldexp(static_cast<double>(mantissa), -24);
  if (exponent == 0x1f)
    return mantissa != 0 ? std::numeric_limits<double>::quiet_NaN() : sign * std::numeric_limits<double>::infinity();
  return sign * std::ldexp(static_cast<double>(mantissa + 1024), exponent - 25);
}

}  // namespace psplab::live
