#include "server/io/sample_fields.hpp"

#include <algorithm>

namespace psplab {

std::array<double, kSampleFieldCount> sample_values(const StampedSample& s) {
  std::array<double, kSampleFieldCount> values{};
  for (std::size_t i = 0; i < kSampleFieldCount; ++i) values[i] = kSampleFieldTable[i].get(s);
  return values;
}

std::size_t sample_field_index(std::string_view name) {
  return static_cast<std::size_t>(std::find(kSampleFieldNames.begin(), kSampleFieldNames.end(), name) -
                                  kSampleFieldNames.begin());
}

std::string sample_fields_csv_header() {
  std::string header;
  for (std::string_view name : kSampleFieldNames) header.append(header.empty() ? "" : ",").append(name);
  return header;
}

}  // namespace psplab
