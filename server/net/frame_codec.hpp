#pragma once
// State frames (docs/protocol.md "state frames"): the samples of every robot since the group's
// previous frame, one row of kSampleFields numbers per sample, in one of two encodings:
//   binary (default): little-endian; "PSF1", u32 robot count, f64 seq, then per robot
//                     u32 robot id, u32 row count, rows × kSampleFields f64 (8-byte aligned);
//   json:             {"type":"state","seq":…,"robots":[{"robot":id,"rows":[[…],…]},…]}.
// Both carry the full double precision; a frame is built once and shared by all its clients.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "server/live/sample_ring.hpp"

namespace psplab::net {

/// Column names of one row, in order (units in docs/protocol.md).
inline constexpr std::array<std::string_view, 42> kSampleFields = {
    "step",          "time",          "tool_des_x",    "tool_des_y",    "tool_des_z",    "tool_x",
    "tool_y",        "tool_z",        "tool_error",    "theta_ref_1",   "theta_ref_2",   "theta_ref_3",
    "theta_1",       "theta_2",       "theta_3",       "e_1",           "e_2",           "e_3",
    "edot_1",        "edot_2",        "edot_3",        "tau_1",         "tau_2",         "tau_3",
    "u_fnn_1",       "u_fnn_2",       "u_fnn_3",       "u_smc_1",       "u_smc_2",       "u_smc_3",
    "s_1",           "s_2",           "s_3",           "rules_1",       "rules_2",       "rules_3",
    "saturated",     "at_stop",       "disturbances",  "loop_time",     "compute_time",  "wall_ns"};
inline constexpr std::size_t kRowSize = kSampleFields.size();

/// One row of a sample (saturated and at_stop as bit masks: bit j for joint j + 1; wall_ns the
/// publication time on the server's steady clock, CLOCK_MONOTONIC, for latency measurements).
std::array<double, kRowSize> sample_row(const live::StampedSample& s);

/// The samples of one robot in a frame.
struct RobotRows {
  std::uint32_t robot = 0;  ///< 0 = main robot, k = ghost k
  std::span<const live::StampedSample> samples;
};

/// Wire encodings of state frames.
enum class FrameFormat { binary, json };

/// Builds a state frame with sequence number `seq`.
std::string encode_state_frame(FrameFormat format, std::uint64_t seq, std::span<const RobotRows> robots);

/// Magic of binary state frames.
inline constexpr std::string_view kBinaryMagic = "PSF1";

}  // namespace psplab::net
