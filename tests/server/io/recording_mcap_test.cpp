#include "server/io/recording_mcap.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "tests/server/io/mcap_testing.hpp"

namespace psplab {
namespace {

using testing::mcap_records;
using testing::McapBytes;

/// Two robots, 2.5 s at 1 ms each, and one event.
McapBytes two_robots(const RobotModel& model) {
  std::ostringstream out;
  const std::vector<std::string_view> fields{"step", "time", "tau_1"};
  RecordingWriter w(out, model, fields);
  w.add_robot(0, {{"decimation", "1 from step 0"}});
  w.add_robot(2, {{"decimation", "1 from step 0"}});
  for (int k = 0; k < 2500; ++k)
    for (const int robot : {0, 2}) {
      StampedSample s;
      s.robot = robot;
      s.sample.step = k;
      s.sample.time = k * 1e-3;
      s.sample.angle_actual = Vec3::Constant(model.params().home * model.screw_ratio());
      w.add_sample(s);
    }
  w.add_event(1.2, 2, "change_applied", "k1 = 9");
  w.finish();
  return {out.str()};
}

TEST(RecordingWriter, EveryRobotHasItsChannelsAndTheEventsOne) {
  const RobotModel model;
  const McapBytes f = two_robots(model);
  std::vector<std::string> topics;
  for (const auto& r : mcap_records(f, f.summary_start(), f.u(f.footer() + 17, 8)))
    if (r.op == 0x04) topics.push_back(f.str(r.at + 4));
  EXPECT_EQ(topics, (std::vector<std::string>{"/psplab/events", "/tf", "/joints", "/scene", "/psplab/sample",
                                              "/ghost/2/tf", "/ghost/2/joints", "/ghost/2/scene", "/ghost/2/sample"}));
}

TEST(RecordingWriter, APerSampleMessageOnEachChannelAndASceneASecond) {
  const RobotModel model;
  const McapBytes f = two_robots(model);
  for (const auto& r : mcap_records(f, f.summary_start(), f.u(f.footer() + 17, 8))) {
    if (r.op != 0x0B) continue;  // statistics: messages, then per channel (after 42 bytes and a u32)
    EXPECT_EQ(f.u(r.at, 8), 2u * (3 * 2500 + 3) + 1);
    const std::size_t counts = r.at + 46;
    const std::vector<std::uint64_t> expected{1, 2500, 2500, 3, 2500, 2500, 2500, 3, 2500};  // scenes at 0, 1, 2 s
    for (std::size_t c = 0; c < expected.size(); ++c) {
      EXPECT_EQ(f.u(counts + 10 * c, 2), c);
      EXPECT_EQ(f.u(counts + 10 * c + 2, 8), expected[c]) << "channel " << c;
    }
    EXPECT_EQ(f.u(r.at + 34, 8), 2'499'000'000u) << "the last log time: simulated";
  }
}

TEST(RecordingWriter, RefusesASampleOfARobotNotAdded) {
  const RobotModel model;
  std::ostringstream out;
  RecordingWriter w(out, model, std::vector<std::string_view>{"step"});
  StampedSample s;
  s.robot = 1;
  EXPECT_THROW(w.add_sample(s), std::logic_error);
}

}  // namespace
}  // namespace psplab
