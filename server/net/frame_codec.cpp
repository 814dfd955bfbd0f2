#include "server/net/frame_codec.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

namespace psplab::net {
namespace {

static_assert(std::endian::native == std::endian::little, "binary frames are read and written in native order");

constexpr std::size_t kHeaderBytes = 16;      ///< magic, robot count, seq
constexpr std::size_t kRobotHeaderBytes = 8;  ///< robot id, row count

template <class T>
void append_raw(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

template <class T>
T read_raw(std::string_view bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

std::string encode_binary(std::uint64_t seq, std::span<const RobotRows> robots) {
  std::size_t size = kHeaderBytes;
  for (const RobotRows& r : robots) size += kRobotHeaderBytes + r.samples.size() * kSampleFieldCount * sizeof(double);
  std::string out;
  out.reserve(size);
  out.append(kBinaryMagic);
  append_raw(out, static_cast<std::uint32_t>(robots.size()));
  append_raw(out, static_cast<double>(seq));
  for (const RobotRows& r : robots) {
    append_raw(out, r.robot);
    append_raw(out, static_cast<std::uint32_t>(r.samples.size()));
    for (const live::StampedSample& s : r.samples) {
      const auto row = sample_values(s);
      out.append(reinterpret_cast<const char*>(row.data()), row.size() * sizeof(double));
    }
  }
  return out;
}

std::string encode_json(std::uint64_t seq, std::span<const RobotRows> robots) {
  nlohmann::json list = nlohmann::json::array();
  for (const RobotRows& r : robots) {
    nlohmann::json rows = nlohmann::json::array();
    for (const live::StampedSample& s : r.samples) rows.push_back(sample_values(s));
    list.push_back({{"robot", r.robot}, {"rows", std::move(rows)}});
  }
  return nlohmann::json{{"type", "state"}, {"seq", seq}, {"robots", std::move(list)}}.dump();
}

/// The rows of one robot of a JSON frame, or nullopt when a row is not `row_size` numbers.
std::optional<DecodedRows> json_rows(const nlohmann::json& robot, std::size_t row_size) {
  if (!robot.is_object() || !robot.contains("robot") || !robot["robot"].is_number_unsigned() ||
      robot["robot"].get<std::uint64_t>() > UINT32_MAX || !robot.contains("rows") || !robot["rows"].is_array())
    return std::nullopt;
  DecodedRows r{robot["robot"].get<std::uint32_t>(), row_size, {}};
  r.values.reserve(robot["rows"].size() * row_size);
  for (const nlohmann::json& row : robot["rows"]) {
    if (!row.is_array() || row.size() != row_size) return std::nullopt;
    for (const nlohmann::json& v : row) {
      if (!v.is_number()) return std::nullopt;
      r.values.push_back(v.get<double>());
    }
  }
  return r;
}

/// A binary frame: the header, then per robot its id, row count and rows, to the last byte.
std::optional<DecodedStateFrame> decode_binary(std::string_view frame, std::size_t row_size) {
  if (frame.size() < kHeaderBytes || frame.substr(0, kBinaryMagic.size()) != kBinaryMagic) return std::nullopt;
  const auto robots = read_raw<std::uint32_t>(frame, 4);
  const auto seq = read_raw<double>(frame, 8);
  if (!(seq >= 0 && seq <= 0x1p53)) return std::nullopt;  // a whole number the double holds exactly
  DecodedStateFrame decoded{static_cast<std::uint64_t>(seq), {}};
  const std::size_t row_bytes = row_size * sizeof(double);
  std::size_t at = kHeaderBytes;
  for (std::uint32_t k = 0; k < robots; ++k) {
    if (frame.size() - at < kRobotHeaderBytes) return std::nullopt;
    DecodedRows r{read_raw<std::uint32_t>(frame, at), row_size, {}};
    const auto rows = read_raw<std::uint32_t>(frame, at + 4);
    at += kRobotHeaderBytes;
    if (rows > (frame.size() - at) / row_bytes) return std::nullopt;
    r.values.resize(rows * row_size);
    if (rows) std::memcpy(r.values.data(), frame.data() + at, rows * row_bytes);  // an empty vector's data may be null
    at += rows * row_bytes;
    decoded.robots.push_back(std::move(r));
  }
  if (at != frame.size()) return std::nullopt;
  return decoded;
}

/// A JSON frame: {"type": "state", "seq", "robots": [{"robot", "rows"}]}.
std::optional<DecodedStateFrame> decode_json(std::string_view text, std::size_t row_size) {
  const nlohmann::json message = nlohmann::json::parse(text, nullptr, false);
  if (!message.is_object() || !message.contains("type") || message["type"] != "state" || !message.contains("seq") ||
      !message["seq"].is_number_unsigned() || !message.contains("robots") || !message["robots"].is_array())
    return std::nullopt;
  DecodedStateFrame decoded{message["seq"].get<std::uint64_t>(), {}};
  for (const nlohmann::json& robot : message["robots"]) {
    auto rows = json_rows(robot, row_size);
    if (!rows) return std::nullopt;
    decoded.robots.push_back(std::move(*rows));
  }
  return decoded;
}

}  // namespace

std::string encode_state_frame(FrameFormat format, std::uint64_t seq, std::span<const RobotRows> robots) {
  return format == FrameFormat::binary ? encode_binary(seq, robots) : encode_json(seq, robots);
}

std::optional<DecodedStateFrame> decode_state_frame(FrameFormat format, std::string_view message,
                                                    std::size_t row_size) {
  if (row_size == 0) return std::nullopt;
  return format == FrameFormat::binary ? decode_binary(message, row_size) : decode_json(message, row_size);
}

}  // namespace psplab::net
