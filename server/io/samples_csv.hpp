#pragma once
// The samples CSV (columns in the README): written by `psplab run` (samples.csv) and by the
// server's GET /api/v1/history?format=csv, so a live session and a headless run compare line by line.
#include <ostream>

#include "engine/simulation.hpp"

namespace psplab {

/// Digits per number: enough to read every double back exactly (max_digits10).
inline constexpr int kSamplesCsvPrecision = 17;

/// The header line; also sets `out`'s precision to kSamplesCsvPrecision.
void write_samples_csv_header(std::ostream& out);
/// One row per sample.
void write_samples_csv_row(std::ostream& out, const Sample& s);

}  // namespace psplab
