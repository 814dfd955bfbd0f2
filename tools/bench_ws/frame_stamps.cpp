#include "tools/bench_ws/frame_stamps.hpp"

namespace psplab {

using nlohmann::json;

RowLayout layout_from_hello(const json& hello) {
  RowLayout layout;
  if (!hello.is_object() || !hello.contains("sample_fields") || !hello["sample_fields"].is_array()) return layout;
  const json& fields = hello["sample_fields"];
  layout.row_size = fields.size();
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i] == "wall_ns") layout.wall_ns = i;
  return layout;
}

bool is_state_message(std::string_view text) {
  const json j = json::parse(text, nullptr, false);
  return j.is_object() && j.contains("type") && j["type"] == "state";
}

std::optional<FrameStamps> main_robot_stamps(const std::optional<net::DecodedStateFrame>& frame,
                                             const RowLayout& layout) {
  if (!frame || !layout.wall_ns) return std::nullopt;
  for (const net::DecodedRows& r : frame->robots) {
    if (r.robot != 0) continue;
    if (r.count() == 0) return std::nullopt;
    const auto stamp = [&](std::size_t row) { return static_cast<std::int64_t>(r.at(row, *layout.wall_ns)); };
    return FrameStamps{stamp(0), stamp(r.count() - 1)};
  }
  return std::nullopt;
}

}  // namespace psplab
