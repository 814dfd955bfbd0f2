#pragma once
// A small live session for the net unit tests: the circle with DGFNC, no real-time priority,
// small rings.
#include "server/live/live_session.hpp"

namespace psplab::net {

inline live::LiveConfig test_session_config(bool start_paused = false) {
  live::LiveConfig c;
  c.scenario = {{"duration", 1},
                {"trajectory", {{"kind", "circle"}, {"centre", {0, 0, 0.4}}, {"radius", 0.03}, {"period", 4}}},
                {"controller", {{"kind", "dgfnc"}}}};
  c.realtime_priority = false;
  c.start_paused = start_paused;
  c.sample_capacity = 1024;
  return c;
}

}  // namespace psplab::net
