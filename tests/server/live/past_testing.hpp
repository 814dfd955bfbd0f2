#pragma once
// A live run recorded as the session's worker records it, without threads: the loop's parts driven
// step by step, and the session's past (session_past.hpp) fed from their replies and rings. Shared
// by the tests of the past and of the replay.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "server/io/scenario.hpp"
#include "server/live/command_json.hpp"
#include "server/live/loop_parts.hpp"
#include "server/live/session_past.hpp"

namespace psplab::live::testing {

using nlohmann::json;

/// Circle + DGFNC under measured loop timing: the compute times differ at every step.
inline json measured_circle() {
  return json::parse(R"({"duration": 10, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
                         "simulation": {"loop_timing": "measured"}})");
}

/// A loop driven as the live session drives it, with the past fed as the worker feeds it.
struct RecordedRun {
  explicit RecordedRun(const json& scenario = measured_circle(), std::size_t ring = 1u << 12)
      : loop(parse_scenario(scenario, "."), scenario["trajectory"], ring, 1u << 12) {}
  void feed() {
    for (OutItem& item : loop.drain())
      if (item.command) past.take(*item.command, *loop.book->view());
    past.follow(loop.rings);
    for (std::size_t k = 0; k < loop.rings.size(); ++k) {  // every sample, kept past a ghost's removal
      std::vector<StampedSample> out;
      const RingRead read = loop.rings[k]->copy_since(next[k], out, SIZE_MAX);
      for (const StampedSample& s : out) samples[{s.robot, s.sample.step}] = s.sample;
      next[k] = read.next_step;
    }
  }
  void apply(Command c) {
    loop.apply(std::move(c));
    feed();
  }
  void apply(const char* text) { apply(parse_command(json::parse(text), {&model, "", 0})); }
  void steps(int n, int feed_every = 500) {
    for (int k = 1; k <= n; ++k) {
      ASSERT_TRUE(loop.core->step(0));
      if (k % feed_every == 0) feed();
    }
    feed();
  }
  /// The recorded sample of `robot` at `step`.
  Sample sample(RobotId robot, std::int64_t step) const {
    const auto it = samples.find({robot, step});
    if (it != samples.end()) return it->second;
    ADD_FAILURE() << "no sample of robot " << robot << " at step " << step;
    return {};
  }
  RobotModel model;
  LoopParts loop;
  SessionPast past{1e-3};
  std::map<std::pair<RobotId, std::int64_t>, Sample> samples;  ///< every sample the rings held when fed
  std::array<std::int64_t, 1 + kMaxGhosts> next{};             ///< per ring: the step to read next
};

}  // namespace psplab::live::testing
