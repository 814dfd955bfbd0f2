#pragma once
// IEEE 754 binary16 ("half") numbers for the history recorder's compact rows (history_row.hpp):
// 11 significant bits (a relative step of at most 2^-11 ≈ 4.9e-4), normal from 6.1e-5 to 65504,
// subnormal below in steps of 2^-24 ≈ 6e-8.
#include <cstdint>

namespace psplab::live {

/// Largest finite half: values beyond ±kHalfMax are stored as ±kHalfMax (never as infinity).
inline constexpr double kHalfMax = 65504.0;

/// The half nearest to `x` (ties to even); beyond ±kHalfMax (infinities included) the largest
/// finite half of its sign; NaN stays NaN.
std::uint16_t to_half(double x);
/// The half's value, exactly.
double from_half(std::uint16_t h);

}  // namespace psplab::live
