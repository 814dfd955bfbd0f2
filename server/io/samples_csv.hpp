#pragma once
// The samples CSV: a header line of the sample field names (sample_fields.hpp), then one line of
// their values per sample. Written by `psplab run` (samples.csv) and by the server's
// GET /api/v1/history?format=csv, so a live session and a headless run compare line by line.
#include <ostream>

#include "server/io/sample_fields.hpp"

namespace psplab {

/// Digits per number: enough to read every double back exactly (max_digits10).
inline constexpr int kSamplesCsvPrecision = 17;

/// The header line; also sets `out`'s precision to kSamplesCsvPrecision.
void write_samples_csv_header(std::ostream& out);
/// One row per sample: every field of the table, in its order.
void write_samples_csv_row(std::ostream& out, const StampedSample& s);

}  // namespace psplab
