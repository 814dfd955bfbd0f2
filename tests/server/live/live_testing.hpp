#pragma once
// Shared fixtures of the live-session tests: a small scenario, a paused session, bitwise sample
// comparison.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <thread>

#include <nlohmann/json.hpp>

#include "server/live/command_json.hpp"
#include "server/live/live_session.hpp"
#include "tests/engine/sample_expect.hpp"

namespace psplab::live::testing {

/// Built with ThreadSanitizer or AddressSanitizer (presets tsan and debug): a step takes many
/// times as long, so a test of timing (how close, how many per period) checks there only what
/// does not depend on speed.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

/// Circle + DGFNC with modelled loop timing (bit-reproducible).
inline nlohmann::json circle_scenario() {
  return nlohmann::json::parse(R"({"trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
                                   "simulation": {"loop_timing": "modelled"}})");
}

/// A paused, as-fast-as-possible session of `scenario` with small rings (not started).
inline LiveConfig paused_config(nlohmann::json scenario = circle_scenario()) {
  LiveConfig c;
  c.scenario = std::move(scenario);
  c.loop_timing = LoopTiming::modelled;
  c.speed = kUnlimitedSpeed;
  c.start_paused = true;
  c.sample_capacity = 1u << 12;
  c.realtime_priority = false;
  return c;
}

/// Parses a command for `session` from {"op": …} JSON text.
inline Command command(const LiveSession& session, const char* text) {
  return parse_command(nlohmann::json::parse(text), session.action_context());
}

/// call() that must succeed.
inline Reply ok(LiveSession& session, Command c) {
  Reply r = session.call(std::move(c));
  EXPECT_TRUE(r.ok) << r.error.field << ": " << r.error.message;
  return r;
}

/// Whether running `session` reaches `step` within 20 s (a test asserts it rather than hang on a
/// session that stopped stepping).
inline bool reaches_step(const LiveSession& session, std::int64_t step) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (session.state().step < step) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

using sample_expect::expect_same_sample;

}  // namespace psplab::live::testing
