#include "server/net/frame_codec.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>

namespace psplab::net {
namespace {

live::StampedSample sample(std::int64_t step) {
  live::StampedSample s;
  s.wall_ns = 123456789;
  s.sample.step = step;
  s.sample.time = static_cast<double>(step) * 1e-3;
  s.sample.tool_actual = Vec3(0.1, 0.2, 0.3);
  s.sample.rules = {1, 2, 3};
  s.sample.saturated = {true, false, true};
  s.sample.compute_time = 1.0 / 3.0;
  return s;
}

template <class T>
T read_at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

TEST(FrameCodec, RowFollowsTheFieldList) {
  const auto row = sample_row(sample(7));
  ASSERT_EQ(row.size(), kSampleFields.size());
  const auto at = [&](std::string_view name) {
    return row[static_cast<std::size_t>(std::find(kSampleFields.begin(), kSampleFields.end(), name) - kSampleFields.begin())];
  };
  EXPECT_EQ(at("step"), 7);
  EXPECT_EQ(at("tool_y"), 0.2);
  EXPECT_EQ(at("rules_3"), 3);
  EXPECT_EQ(at("saturated"), 5);  // joints 1 and 3
  EXPECT_EQ(at("compute_time"), 1.0 / 3.0);
  EXPECT_EQ(at("wall_ns"), 123456789);
}

TEST(FrameCodec, BinaryLayout) {
  const std::vector<live::StampedSample> main{sample(10), sample(11)}, ghost{sample(11)};
  const std::vector<RobotRows> robots{{0, main}, {2, ghost}};
  const std::string f = encode_state_frame(FrameFormat::binary, 42, robots);
  ASSERT_EQ(f.size(), 16 + 2 * 8 + 3 * kRowSize * 8);
  EXPECT_EQ(f.substr(0, 4), "PSF1");
  EXPECT_EQ(read_at<std::uint32_t>(f, 4), 2u);
  EXPECT_EQ(read_at<double>(f, 8), 42);
  EXPECT_EQ(read_at<std::uint32_t>(f, 16), 0u);
  EXPECT_EQ(read_at<std::uint32_t>(f, 20), 2u);
  EXPECT_EQ(read_at<double>(f, 24), 10);  // first row's step
  const std::size_t ghost_at = 24 + 2 * kRowSize * 8;
  EXPECT_EQ(read_at<std::uint32_t>(f, ghost_at), 2u);
  EXPECT_EQ(read_at<std::uint32_t>(f, ghost_at + 4), 1u);
  EXPECT_EQ(read_at<double>(f, ghost_at + 8 + 40 * 8), 1.0 / 3.0);  // compute_time at full precision
}

TEST(FrameCodec, JsonCarriesTheSameRows) {
  const std::vector<live::StampedSample> main{sample(10)};
  const std::vector<RobotRows> robots{{0, main}};
  const auto j = nlohmann::json::parse(encode_state_frame(FrameFormat::json, 3, robots));
  EXPECT_EQ(j["type"], "state");
  EXPECT_EQ(j["seq"], 3);
  EXPECT_EQ(j["robots"][0]["robot"], 0);
  const auto row = sample_row(main[0]);
  ASSERT_EQ(j["robots"][0]["rows"][0].size(), kRowSize);
  for (std::size_t i = 0; i < kRowSize; ++i) EXPECT_EQ(j["robots"][0]["rows"][0][i].get<double>(), row[i]) << kSampleFields[i];
}

}  // namespace
}  // namespace psplab::net
