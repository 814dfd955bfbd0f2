#pragma once
// What `psplab bench-ws` reads of the server's messages: the row layout from the hello, and the
// production times of the samples in a state frame (decoded by server/net/frame_codec).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "server/net/frame_codec.hpp"

namespace psplab {

/// What the tool reads of a state frame row, from the hello's list of row fields.
struct RowLayout {
  std::size_t row_size = 0;            ///< numbers per row (the hello's sample_fields)
  std::optional<std::size_t> wall_ns;  ///< column of the server's steady-clock publication time [ns]
};

/// The layout the hello announces; row_size 0 when `hello` has no sample_fields list.
RowLayout layout_from_hello(const nlohmann::json& hello);

/// Whether a text message that is no valid state frame claims to be one (else: an event, a reply).
bool is_state_message(std::string_view text);

/// The production times [ns, server steady clock] of the oldest and newest sample of the main
/// robot in one frame.
struct FrameStamps {
  std::int64_t oldest = 0, newest = 0;
};

/// The stamps of the main robot's rows in a decoded frame; nullopt without a frame, without a
/// wall_ns column in the hello or without rows of the main robot.
std::optional<FrameStamps> main_robot_stamps(const std::optional<net::DecodedStateFrame>& frame,
                                             const RowLayout& layout);

}  // namespace psplab
