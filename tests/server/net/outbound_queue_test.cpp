#include "server/net/outbound_queue.hpp"

#include <gtest/gtest.h>

namespace psplab::net {
namespace {

OutboundMessage message(const std::string& text, OutboundMessage::Kind kind) {
  return {std::make_shared<const std::string>(text), kind, false};
}
using Kind = OutboundMessage::Kind;

TEST(OutboundQueue, FirstPushStartsTheWrite) {
  OutboundQueue q(2, 4);
  EXPECT_TRUE(q.push(message("a", Kind::state)).start_write);
  EXPECT_FALSE(q.push(message("b", Kind::state)).start_write);
  EXPECT_EQ(*q.front().payload, "a");
  EXPECT_TRUE(q.pop());
  EXPECT_EQ(*q.front().payload, "b");
  EXPECT_FALSE(q.pop());
  EXPECT_TRUE(q.empty());
}

TEST(OutboundQueue, DropsOldestWaitingStateFramesNeverTheOneInFlightNorEvents) {
  OutboundQueue q(2, 8);
  q.push(message("s1", Kind::state));  // in flight
  q.push(message("s2", Kind::state));
  q.push(message("e1", Kind::event));
  q.push(message("s3", Kind::state));
  const auto r = q.push(message("s4", Kind::state));
  EXPECT_EQ(r.dropped, 1u);  // s2 went
  std::vector<std::string> order;
  do order.push_back(*q.front().payload);
  while (q.pop());
  EXPECT_EQ(order, (std::vector<std::string>{"s1", "e1", "s3", "s4"}));
}

TEST(OutboundQueue, ALaneKeepsItsNewestFrameInPlaceBesideTheOtherLanes) {
  OutboundQueue q(1, 8);
  const auto on = [](const std::string& text, std::uint32_t lane) {
    OutboundMessage m = message(text, Kind::state);
    m.lane = lane;
    return m;
  };
  q.push(on("tf1", 1));  // in flight
  q.push(on("tf2", 1));
  q.push(on("scene1", 3));
  q.push(message("e1", Kind::event));
  EXPECT_EQ(q.push(on("tf3", 1)).dropped, 1u);     // tf2 gives way, never the one in flight
  EXPECT_EQ(q.push(on("scene2", 3)).dropped, 1u);  // a lane's frame never pushes another lane's out
  std::vector<std::string> order;
  do order.push_back(*q.front().payload);
  while (q.pop());
  EXPECT_EQ(order, (std::vector<std::string>{"tf1", "tf3", "scene2", "e1"}));
}

TEST(OutboundQueue, EventBacklogOverflowAsksToClose) {
  OutboundQueue q(1, 2);
  q.push(message("e0", Kind::event));
  EXPECT_FALSE(q.push(message("e1", Kind::reply)).overflow);
  EXPECT_FALSE(q.push(message("e2", Kind::event)).overflow);
  EXPECT_TRUE(q.push(message("e3", Kind::event)).overflow);
  EXPECT_EQ(q.size(), 3u);
  q.pop();  // e1 is now in flight: room for one more
  EXPECT_FALSE(q.push(message("e4", Kind::event)).overflow);
}

TEST(OutboundQueue, BoundedUnderAFloodOfStateFrames) {
  OutboundQueue q(2, 2);
  std::size_t dropped = 0;
  for (int i = 0; i < 1000; ++i) dropped += q.push(message(std::to_string(i), Kind::state)).dropped;
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(dropped, 997u);
}

}  // namespace
}  // namespace psplab::net
