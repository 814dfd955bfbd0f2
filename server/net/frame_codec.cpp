#include "server/net/frame_codec.hpp"

#include <bit>
#include <cstring>
#include <nlohmann/json.hpp>

namespace psplab::net {
namespace {

static_assert(std::endian::native == std::endian::little, "binary frames are written in native little-endian order");

double mask(const std::array<bool, 3>& bits) { return (bits[0] ? 1 : 0) + (bits[1] ? 2 : 0) + (bits[2] ? 4 : 0); }

template <class T>
void append_raw(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

std::string encode_binary(std::uint64_t seq, std::span<const RobotRows> robots) {
  std::size_t size = 16;
  for (const RobotRows& r : robots) size += 8 + r.samples.size() * kRowSize * sizeof(double);
  std::string out;
  out.reserve(size);
  out.append(kBinaryMagic);
  append_raw(out, static_cast<std::uint32_t>(robots.size()));
  append_raw(out, static_cast<double>(seq));
  for (const RobotRows& r : robots) {
    append_raw(out, r.robot);
    append_raw(out, static_cast<std::uint32_t>(r.samples.size()));
    for (const live::StampedSample& s : r.samples) {
      const auto row = sample_row(s);
      out.append(reinterpret_cast<const char*>(row.data()), row.size() * sizeof(double));
    }
  }
  return out;
}

std::string encode_json(std::uint64_t seq, std::span<const RobotRows> robots) {
  nlohmann::json list = nlohmann::json::array();
  for (const RobotRows& r : robots) {
    nlohmann::json rows = nlohmann::json::array();
    for (const live::StampedSample& s : r.samples) rows.push_back(sample_row(s));
    list.push_back({{"robot", r.robot}, {"rows", std::move(rows)}});
  }
  return nlohmann::json{{"type", "state"}, {"seq", seq}, {"robots", std::move(list)}}.dump();
}

}  // namespace

std::array<double, kRowSize> sample_row(const live::StampedSample& stamped) {
  const Sample& s = stamped.sample;
  std::array<double, kRowSize> row{};
  std::size_t i = 0;
  const auto put = [&](double v) { row[i++] = v; };
  const auto put3 = [&](const Vec3& v) { put(v.x()), put(v.y()), put(v.z()); };
  put(static_cast<double>(s.step));
  put(s.time);
  put3(s.tool_desired);
  put3(s.tool_actual);
  put(s.tool_error);
  for (const Vec3* v : {&s.angle_desired, &s.angle_actual, &s.angle_error, &s.rate_error, &s.torque, &s.u_fnn, &s.u_smc,
                        &s.surface})
    put3(*v);
  for (int r : s.rules) put(r);
  put(mask(s.saturated));
  put(mask(s.at_stop));
  put(s.disturbances);
  put(s.loop_time);
  put(s.compute_time);
  put(static_cast<double>(stamped.wall_ns));
  return row;
}

std::string encode_state_frame(FrameFormat format, std::uint64_t seq, std::span<const RobotRows> robots) {
  return format == FrameFormat::binary ? encode_binary(seq, robots) : encode_json(seq, robots);
}

}  // namespace psplab::net
