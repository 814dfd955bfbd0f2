#include "server/live/event_text.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <memory>

namespace psplab::live {
namespace {

/// An event item of `kind` numbered 7 at step 1500, t = 1.5 s.
OutItem item_of(EventKind kind) {
  OutItem item;
  item.seq = 7;
  item.kind = kind;
  item.step = 1500;
  item.time = 1.5;
  return item;
}

TEST(EventText, KeepsSeqStepAndTime) {
  const Event e = describe_event(item_of(EventKind::paused));
  EXPECT_EQ(e.seq, 7u);
  EXPECT_EQ(e.kind, EventKind::paused);
  EXPECT_EQ(e.step, 1500);
  EXPECT_DOUBLE_EQ(e.time, 1.5);
  EXPECT_EQ(e.description, "paused");
}

TEST(EventText, ARuleNamesRobotJointAndRuleCount) {
  OutItem item = item_of(EventKind::rule_added);
  item.robot = 2;
  item.joint = 1;
  item.rules = 5;
  const Event e = describe_event(item);
  EXPECT_EQ(e.description, "rule added on joint 1 of robot 2: R = 5");
  EXPECT_EQ(e.data, (nlohmann::json{{"robot", 2}, {"joint", 1}, {"rules", 5}}));
}

TEST(EventText, AFaultCarriesTheSameTextAsItsDescription) {
  OutItem item = item_of(EventKind::fault);
  item.fault = Fault::out_of_workspace;
  item.limit = Reach::tilt;
  const Event e = describe_event(item);
  EXPECT_EQ(e.data["fault"], to_string(Fault::out_of_workspace));
  EXPECT_EQ(e.data["limit"], to_string(Reach::tilt));
  EXPECT_EQ(e.data["text"], fault_text(Fault::out_of_workspace, Reach::tilt));
  EXPECT_EQ(e.description, "robot 0 stopped: " + fault_text(Fault::out_of_workspace, Reach::tilt));
}

TEST(EventText, ANonFiniteFaultHasNoLimit) {
  OutItem item = item_of(EventKind::fault);
  item.fault = Fault::non_finite;
  EXPECT_TRUE(describe_event(item).data["limit"].is_null());
}

TEST(EventText, LostEventsAreCounted) {
  OutItem item = item_of(EventKind::events_lost);
  item.id = 12;
  const Event e = describe_event(item);
  EXPECT_EQ(e.data["count"], 12);
  EXPECT_EQ(e.description, "12 events lost");
}

TEST(EventText, ASpeedChangeSaysMaxForUnlimited) {
  OutItem item = item_of(EventKind::speed_changed);
  item.command = std::make_unique<PendingCommand>();
  item.command->command = SetSpeed{std::numeric_limits<double>::infinity()};
  EXPECT_EQ(describe_event(item).data["speed"], "max");
  item.command->command = SetSpeed{2.0};
  const Event e = describe_event(item);
  EXPECT_EQ(e.data["speed"], 2.0);
  EXPECT_EQ(e.description, "speed ×2.0");
}

}  // namespace
}  // namespace psplab::live
