#pragma once
// Reading an MCAP file back by the specification's layout (https://mcap.dev/spec), for the tests of
// the writer and of the recordings: little-endian fields and the records of a byte range.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace psplab::testing {

/// A file's bytes with little-endian reads at an offset.
struct McapBytes {
  std::string data;
  std::uint64_t u(std::size_t at, int n) const {
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<std::uint8_t>(data.at(at + i));
    return v;
  }
  /// The string (u32 length, bytes) at `at`.
  std::string str(std::size_t at) const { return data.substr(at + 4, u(at, 4)); }
  /// [offset] of the footer record: before the trailing magic, 9 + 8 + 8 + 4 bytes long.
  std::size_t footer() const { return data.size() - 8 - 29; }
  std::uint64_t summary_start() const { return u(footer() + 9, 8); }
};

struct McapRecord {
  std::uint8_t op;
  std::size_t at;      ///< the content's offset
  std::size_t length;  ///< the content's length
};

/// The records from `at` to `end` (which must end on a record's end).
inline std::vector<McapRecord> mcap_records(const McapBytes& b, std::size_t at, std::size_t end) {
  std::vector<McapRecord> list;
  while (at < end) {
    const auto length = static_cast<std::size_t>(b.u(at + 1, 8));
    list.push_back({static_cast<std::uint8_t>(b.data[at]), at + 9, length});
    at += 9 + length;
  }
  EXPECT_EQ(at, end);
  return list;
}

}  // namespace psplab::testing
