#include "server/live/event.hpp"

#include <gtest/gtest.h>

namespace psplab::live {
namespace {

TEST(Event, SerialisesEveryField) {
  Event e;
  e.seq = 7;
  e.kind = EventKind::rule_added;
  e.step = 120;
  e.time = 0.12;
  e.description = "rule added";
  e.data = {{"joint", 1}};
  EXPECT_EQ(to_json(e), nlohmann::json::parse(R"({"seq": 7, "kind": "rule_added", "step": 120, "time": 0.12,
                                                  "description": "rule added", "data": {"joint": 1}})"));
  for (EventKind k :
       {EventKind::change_applied, EventKind::disturbance_started, EventKind::disturbance_ended, EventKind::rule_pruned,
        EventKind::fault, EventKind::hard_stop, EventKind::paused, EventKind::resumed, EventKind::reset,
        EventKind::speed_changed, EventKind::ghost_added, EventKind::ghost_removed, EventKind::events_lost})
    EXPECT_NE(to_string(k), "unknown");
}

}  // namespace
}  // namespace psplab::live
