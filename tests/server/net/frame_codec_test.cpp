#include "server/net/frame_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "tests/server/io/sample_testing.hpp"

namespace psplab::net {
namespace {

live::StampedSample sample(std::int64_t step) {
  live::StampedSample s = testing::distinct_sample();
  s.sample.step = step;
  return s;
}

template <class T>
T read_at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

constexpr std::size_t kRowBytes = kSampleFieldCount * 8;

TEST(FrameCodec, BinaryRowsAreTheTablesValues) {
  const std::vector<live::StampedSample> main{sample(10), sample(11)}, ghost{sample(11)};
  const std::vector<RobotRows> robots{{0, main}, {2, ghost}};
  const std::string f = encode_state_frame(FrameFormat::binary, 42, robots);
  ASSERT_EQ(f.size(), 16 + 2 * 8 + 3 * kRowBytes);
  EXPECT_EQ(f.substr(0, 4), "PSF1");
  EXPECT_EQ(read_at<std::uint32_t>(f, 4), 2u);
  EXPECT_EQ(read_at<double>(f, 8), 42);
  EXPECT_EQ(read_at<std::uint32_t>(f, 16), 0u);
  EXPECT_EQ(read_at<std::uint32_t>(f, 20), 2u);
  const auto first = sample_values(main[0]);
  for (std::size_t i = 0; i < kSampleFieldCount; ++i)
    EXPECT_EQ(read_at<double>(f, 24 + i * 8), first[i]) << kSampleFieldNames[i];
  const std::size_t ghost_at = 24 + 2 * kRowBytes;
  EXPECT_EQ(read_at<std::uint32_t>(f, ghost_at), 2u);
  EXPECT_EQ(read_at<std::uint32_t>(f, ghost_at + 4), 1u);
  const std::size_t compute_time = sample_field_index("compute_time");
  EXPECT_EQ(read_at<double>(f, ghost_at + 8 + compute_time * 8), 1.0 / 3.0);  // full precision
}

TEST(FrameCodec, JsonCarriesTheSameRows) {
  const std::vector<live::StampedSample> main{sample(10)};
  const std::vector<RobotRows> robots{{0, main}};
  const auto j = nlohmann::json::parse(encode_state_frame(FrameFormat::json_text, 3, robots));
  EXPECT_EQ(j["type"], "state");
  EXPECT_EQ(j["seq"], 3);
  EXPECT_EQ(j["robots"][0]["robot"], 0);
  const auto row = sample_values(main[0]);
  ASSERT_EQ(j["robots"][0]["rows"][0].size(), kSampleFieldCount);
  for (std::size_t i = 0; i < kSampleFieldCount; ++i)
    EXPECT_EQ(j["robots"][0]["rows"][0][i].get<double>(), row[i]) << kSampleFieldNames[i];
}

TEST(FrameCodec, DecodesWhatItEncodesInBothFormats) {
  const std::vector<live::StampedSample> main{sample(10), sample(11)}, ghost{sample(11)};
  const std::vector<RobotRows> robots{{0, main}, {3, ghost}, {1, {}}};
  for (FrameFormat format : {FrameFormat::binary, FrameFormat::json_text}) {
    const auto decoded = decode_state_frame(format, encode_state_frame(format, 42, robots), kSampleFieldCount);
    ASSERT_TRUE(decoded);
    EXPECT_EQ(decoded->seq, 42u);
    ASSERT_EQ(decoded->robots.size(), 3u);
    for (std::size_t r = 0; r < robots.size(); ++r) {
      const DecodedRows& rows = decoded->robots[r];
      EXPECT_EQ(rows.robot, robots[r].robot);
      ASSERT_EQ(rows.count(), robots[r].samples.size());
      for (std::size_t k = 0; k < rows.count(); ++k) {
        const auto values = sample_values(robots[r].samples[k]);
        for (std::size_t i = 0; i < kSampleFieldCount; ++i) EXPECT_EQ(rows.at(k, i), values[i]) << kSampleFieldNames[i];
      }
    }
  }
}

TEST(FrameCodec, DecodingRefusesWhatIsNotAFrameOfThatRowSize) {
  const std::vector<live::StampedSample> main{sample(10)};
  const std::vector<RobotRows> robots{{0, main}};
  const std::string binary = encode_state_frame(FrameFormat::binary, 1, robots);
  const auto refused = [](const std::string& frame, std::size_t row_size = kSampleFieldCount) {
    return !decode_state_frame(FrameFormat::binary, frame, row_size);
  };
  EXPECT_TRUE(refused(binary, kSampleFieldCount - 1));
  EXPECT_TRUE(refused(binary, 0));
  EXPECT_TRUE(refused(binary.substr(0, binary.size() - 8))) << "truncated";
  EXPECT_TRUE(refused(binary + "12345678")) << "longer than its rows";
  EXPECT_TRUE(refused("PSF2" + binary.substr(4)));
  EXPECT_TRUE(refused("PSF1"));
  std::string huge = binary;
  const std::uint32_t rows = 0xffffffff;
  std::memcpy(huge.data() + 20, &rows, sizeof rows);
  EXPECT_TRUE(refused(huge)) << "more rows than bytes";
  std::string bad_seq = binary;
  const double nan = std::nan("");
  std::memcpy(bad_seq.data() + 8, &nan, sizeof nan);
  EXPECT_TRUE(refused(bad_seq));

  const auto frame = nlohmann::json::parse(encode_state_frame(FrameFormat::json_text, 1, robots));
  const auto json_refused = [](const nlohmann::json& message, std::size_t row_size = kSampleFieldCount) {
    return !decode_state_frame(FrameFormat::json_text, message.dump(), row_size);
  };
  EXPECT_FALSE(json_refused(frame));
  EXPECT_TRUE(json_refused(frame, kSampleFieldCount + 1));
  auto event = frame;
  event["type"] = "event";
  EXPECT_TRUE(json_refused(event));
  auto text_cell = frame;
  text_cell["robots"][0]["rows"][0][0] = "7";
  EXPECT_TRUE(json_refused(text_cell));
  auto no_robot = frame;
  no_robot["robots"][0].erase("robot");
  EXPECT_TRUE(json_refused(no_robot));
  EXPECT_TRUE(json_refused(nlohmann::json::array()));
  EXPECT_FALSE(decode_state_frame(FrameFormat::json_text, "{not json", kSampleFieldCount));
}

}  // namespace
}  // namespace psplab::net
