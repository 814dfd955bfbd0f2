#include "server/io/samples_csv.hpp"

namespace psplab {

void write_samples_csv_header(std::ostream& out) {
  out.precision(kSamplesCsvPrecision);
  out << sample_fields_csv_header() << '\n';
}

void write_samples_csv_row(std::ostream& out, const StampedSample& s) {
  const auto values = sample_values(s);
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? "," : "") << values[i];
  out << '\n';
}

}  // namespace psplab
