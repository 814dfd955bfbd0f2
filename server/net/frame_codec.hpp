#pragma once
// State frames (docs/protocol.md "State frames"): the samples of every robot since the group's
// previous frame, one row per sample of the sample field table's values (server/io/sample_fields.hpp,
// kSampleFieldCount numbers in table order, the hello's `sample_fields`), in one of two encodings:
//   binary (default): little-endian; "PSF1", u32 robot count, f64 seq, then per robot
//                     u32 robot id, u32 row count, rows × kSampleFieldCount f64 (8-byte aligned);
//   json:             {"type":"state","seq":…,"robots":[{"robot":id,"rows":[[…],…]},…]}.
// Both carry the full double precision; a frame is built once and shared by all its clients.
// decode_state_frame() reads both back, for the clients of this code base (tools/bench_ws).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "server/io/sample_fields.hpp"
#include "server/live/sample_ring.hpp"

namespace psplab::net {

/// The samples of one robot in a frame.
struct RobotRows {
  std::uint32_t robot = 0;  ///< 0 = main robot, k = ghost k
  std::span<const live::StampedSample> samples;
};

/// Wire encodings of state frames.
enum class FrameFormat { binary, json_text };

/// Builds a state frame with sequence number `seq`.
std::string encode_state_frame(FrameFormat format, std::uint64_t seq, std::span<const RobotRows> robots);

/// Magic of binary state frames.
inline constexpr std::string_view kBinaryMagic = "PSF1";

/// The rows of one robot in a decoded state frame.
struct DecodedRows {
  std::uint32_t robot = 0;     ///< 0 = main robot, k = ghost k
  std::size_t row_size = 0;    ///< numbers per row (the hello's sample_fields.size())
  std::vector<double> values;  ///< the rows one after the other, row_size numbers each

  /// Rows held.
  std::size_t count() const { return row_size ? values.size() / row_size : 0; }
  /// Column `column` of row `row` (the column of a name: its index in the hello's sample_fields).
  double at(std::size_t row, std::size_t column) const { return values[row * row_size + column]; }
};

/// A state frame read back: its sequence number and the rows of each robot, in the frame's order.
struct DecodedStateFrame {
  std::uint64_t seq = 0;
  std::vector<DecodedRows> robots;
};

/// Reads a state frame in `format` (a binary message, or a text message for json) whose rows have
/// `row_size` numbers; nullopt unless the message is exactly such a frame (binary: magic, counts and
/// length agree; json: a "state" message, every row `row_size` numbers).
std::optional<DecodedStateFrame> decode_state_frame(FrameFormat format, std::string_view message, std::size_t row_size);

}  // namespace psplab::net
