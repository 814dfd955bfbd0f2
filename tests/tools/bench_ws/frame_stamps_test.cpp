#include "tools/bench_ws/frame_stamps.hpp"

#include <gtest/gtest.h>

#include <string_view>
#include <vector>

#include "server/io/sample_fields.hpp"

namespace psplab {
namespace {

using nlohmann::json;

TEST(FrameStamps, TheLayoutComesFromTheHellosFieldList) {
  const RowLayout layout = layout_from_hello(json{{"sample_fields", {"step", "time", "wall_ns", "robot"}}});
  EXPECT_EQ(layout.row_size, 4u);
  ASSERT_TRUE(layout.wall_ns);
  EXPECT_EQ(*layout.wall_ns, 2u);
  EXPECT_FALSE(layout_from_hello(json{{"sample_fields", {"step"}}}).wall_ns);
  EXPECT_EQ(layout_from_hello(json{{"type", "event"}}).row_size, 0u);
  EXPECT_EQ(layout_from_hello(json("hello")).row_size, 0u);
}

TEST(FrameStamps, StateMessagesAreToldFromEventsAndReplies) {
  EXPECT_TRUE(is_state_message(R"({"type": "state", "seq": 1})"));
  EXPECT_FALSE(is_state_message(R"({"type": "event"})"));
  EXPECT_FALSE(is_state_message("not json"));
}

/// A sample of `robot` published at `wall_ns` [ns].
StampedSample stamped(std::uint32_t robot, std::int64_t wall_ns) {
  StampedSample s;
  s.robot = static_cast<int>(robot);
  s.wall_ns = wall_ns;
  return s;
}

/// The layout of the server's own rows, as its hello announces them.
RowLayout server_layout() {
  json fields = json::array();
  for (std::string_view name : kSampleFieldNames) fields.push_back(name);
  return layout_from_hello(json{{"sample_fields", fields}});
}

TEST(FrameStamps, OldestAndNewestStampOfTheMainRobotsRows) {
  const std::vector<StampedSample> ghost = {stamped(1, 5'000'000'000)};
  const std::vector<StampedSample> main = {stamped(0, 7'000'000'000), stamped(0, 8'000'000'000)};
  const std::vector<net::RobotRows> robots = {{1, ghost}, {0, main}};
  const RowLayout layout = server_layout();
  for (net::FrameFormat format : {net::FrameFormat::binary, net::FrameFormat::json_text}) {
    const std::string message = net::encode_state_frame(format, 9, robots);
    const auto stamps = main_robot_stamps(net::decode_state_frame(format, message, layout.row_size), layout);
    ASSERT_TRUE(stamps);
    EXPECT_EQ(stamps->oldest, 7'000'000'000);
    EXPECT_EQ(stamps->newest, 8'000'000'000);
  }
}

TEST(FrameStamps, NoStampsWithoutAFrameAWallClockColumnOrMainRobotRows) {
  const std::vector<StampedSample> ghost = {stamped(1, 5'000'000'000)};
  const std::vector<net::RobotRows> only_ghost = {{1, ghost}};
  const RowLayout layout = server_layout();
  const auto frame = net::decode_state_frame(
      net::FrameFormat::binary, net::encode_state_frame(net::FrameFormat::binary, 1, only_ghost), layout.row_size);
  ASSERT_TRUE(frame);
  EXPECT_FALSE(main_robot_stamps(frame, layout));
  const std::vector<StampedSample> main = {stamped(0, 1)};
  const std::vector<net::RobotRows> with_main = {{0, main}};
  const auto main_frame = net::decode_state_frame(
      net::FrameFormat::binary, net::encode_state_frame(net::FrameFormat::binary, 2, with_main), layout.row_size);
  EXPECT_TRUE(main_robot_stamps(main_frame, layout));
  EXPECT_FALSE(main_robot_stamps(main_frame, RowLayout{layout.row_size, std::nullopt}));
  EXPECT_FALSE(main_robot_stamps(std::nullopt, layout));
}

}  // namespace
}  // namespace psplab
