#include "server/net/history_window.hpp"

#include <gtest/gtest.h>

#include "server/live/history_recorder.hpp"
#include "server/net/api_error.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;

/// A started, paused session (rings of 1024 samples) and its history, stepped and polled by hand.
class HistoryWindowTest : public ::testing::Test {
 protected:
  void SetUp() override { session_.start(); }
  void TearDown() override {
    history_.reset();
    session_.stop();
  }

  /// Steps `steps` at once, polling the recorder every 1000 (before the ring wraps).
  void run(std::int64_t steps, bool poll = true) {
    while (steps > 0) {
      const std::int64_t n = std::min<std::int64_t>(steps, 1000);
      ASSERT_TRUE(session_.call(live::StepN{static_cast<int>(n)}).ok);
      if (poll) recorder_.poll_once();
      steps -= n;
    }
  }
  json window(double seconds, std::int64_t decimation, std::size_t limit = kMaxHistoryLimit,
              live::RobotId robot = live::kMainRobot, std::optional<std::int64_t> until = {}) {
    return history_window(session_, history_.history(), {robot, seconds, until, decimation, limit, {}});
  }

  static void expect_contiguous(const json& part) {
    const json& samples = part.at("samples");
    const std::int64_t d = part.at("decimation");
    ASSERT_FALSE(samples.empty());
    EXPECT_EQ(samples.front().at("step"), part.at("from_step"));
    EXPECT_EQ(samples.back().at("step"), part.at("to_step"));
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const std::int64_t step = samples[i].at("step");
      ASSERT_EQ(step % d, 0) << "step " << step << " at decimation " << d;
      if (i > 0) {
        ASSERT_EQ(step - samples[i - 1].at("step").get<std::int64_t>(), d) << "no gap before " << step;
      }
    }
  }

  live::LiveSession session_{test_session_config(true)};
  live::HistoryRecorder recorder_{[](const std::string&) {}};
  live::HistoryRecorder::Registration history_ = recorder_.add("main", session_);
};

TEST_F(HistoryWindowTest, AShortWindowIsOnePartAtTheAskedDecimationUpToTheNewestStep) {
  run(3000);
  run(200, false);  // not recorded yet: these come from the ring
  const json reply = window(2, 10);
  EXPECT_EQ(reply.at("next_step"), 3200);
  EXPECT_EQ(reply.at("from_step"), 3199 - 2000);
  ASSERT_EQ(reply.at("parts").size(), 1u);
  const json& part = reply.at("parts")[0];
  EXPECT_EQ(part.at("decimation"), 10);
  EXPECT_EQ(part.at("from_step"), 1200);
  EXPECT_EQ(part.at("to_step"), 3190) << "the ring's newest steps after the recorded ones, without a seam";
  expect_contiguous(part);
  const json& sample = part.at("samples")[0];
  EXPECT_EQ(sample.size(), live::kHistoryFields.size());
  EXPECT_DOUBLE_EQ(sample.at("time").get<double>(), 1.2);
  EXPECT_FALSE(sample.contains("wall_ns"));
  EXPECT_EQ(reply.at("fields").size(), live::kHistoryFields.size());
}

TEST_F(HistoryWindowTest, OlderThanTheFineTierComesDecimatedAndJoinsWithoutAGap) {
  run(70'000);  // 70 s: the ring holds 1 s, the fine tier 61 s
  const json reply = window(65, 10);
  ASSERT_EQ(reply.at("parts").size(), 2u);
  const json& coarse = reply.at("parts")[0];
  const json& fine = reply.at("parts")[1];
  EXPECT_EQ(coarse.at("decimation"), 100) << "the coarse tier's stride";
  EXPECT_EQ(fine.at("decimation"), 10);
  expect_contiguous(coarse);
  expect_contiguous(fine);
  EXPECT_EQ(coarse.at("from_step"), 5000) << "65 s back from step 69 999";
  EXPECT_EQ(fine.at("from_step"), 70'000 - 61'000);
  EXPECT_EQ(fine.at("from_step").get<std::int64_t>() - coarse.at("to_step").get<std::int64_t>(), 100)
      << "the coarse part ends one coarse step before the fine one begins";
  EXPECT_EQ(fine.at("to_step"), 69'990);
  EXPECT_EQ(window(600, 1000).at("parts")[0].at("from_step"), 0) << "a window older than the run: from its start";
}

TEST_F(HistoryWindowTest, UntilEndsTheWindowAtAStep) {
  run(5000);
  run(300, false);
  const json reply = window(1, 10, kMaxHistoryLimit, live::kMainRobot, 3000);
  EXPECT_EQ(reply.at("from_step"), 2000);
  EXPECT_EQ(reply.at("next_step"), 3001);
  ASSERT_EQ(reply.at("parts").size(), 1u);
  EXPECT_EQ(reply.at("parts")[0].at("to_step"), 3000) << "up to the step given, not the newest";
  expect_contiguous(reply.at("parts")[0]);
  const json ring = window(0.1, 10, kMaxHistoryLimit, live::kMainRobot, 5200);
  EXPECT_EQ(ring.at("parts")[0].at("to_step"), 5200) << "a step the recorder has not read: from the ring";
  EXPECT_EQ(window(1, 10, kMaxHistoryLimit, live::kMainRobot, 1'000'000).at("next_step"), 5300)
      << "a step past the newest: up to the newest";
}

TEST_F(HistoryWindowTest, MoreSamplesThanTheLimitIsRefusedNamingIt) {
  run(5000);
  try {
    window(4, 1, 1000);
    FAIL() << "4001 samples, limit 1000";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_EQ(e.field(), "query.limit");
    EXPECT_NE(std::string(e.what()).find("4001 samples"), std::string::npos) << e.what();
  }
  EXPECT_EQ(window(4, 4, 1000).at("parts")[0].at("samples").size(), 1000u) << "steps 1000, 1004, …, 4996";
}

TEST_F(HistoryWindowTest, NamedFieldsAreTheOnlyOnesWrittenBesideStepAndRobot) {
  run(100);
  const json reply =
      history_window(session_, history_.history(), {live::kMainRobot, 1, std::nullopt, 1, 1000, {"tool_error"}});
  EXPECT_EQ(reply.at("fields"), json::parse(R"(["step", "tool_error", "robot"])"));
  EXPECT_EQ(reply.at("parts")[0].at("samples")[0].size(), 3u);
}

TEST_F(HistoryWindowTest, ARunThatStartedSinceTheLastPollComesFromTheRingAlone) {
  run(4000);
  ASSERT_TRUE(session_.call(live::Reset{}).ok);
  run(500, false);
  const json reply = window(10, 1);
  ASSERT_EQ(reply.at("parts").size(), 1u);
  const json& part = reply.at("parts")[0];
  EXPECT_EQ(part.at("from_step"), 0) << "the new run, none of the old one's rows";
  EXPECT_EQ(part.at("to_step"), 499);
  expect_contiguous(part);
}

TEST_F(HistoryWindowTest, AGhostNotPolledYetComesFromTheRing) {
  run(1000);
  ASSERT_TRUE(session_.call(live::AddGhost{"pid", {}}).ok);
  run(300, false);
  const json reply = window(1, 1, kMaxHistoryLimit, 1);
  ASSERT_EQ(reply.at("parts").size(), 1u);
  EXPECT_EQ(reply.at("parts")[0].at("from_step"), 1000);
  EXPECT_EQ(reply.at("parts")[0].at("samples")[0].at("robot"), 1);
}

TEST_F(HistoryWindowTest, BeforeAnyStepTheReplyHasNoParts) {
  const json reply = window(10, 1);
  EXPECT_TRUE(reply.at("parts").empty());
  EXPECT_EQ(reply.at("next_step"), 0);
}

}  // namespace
}  // namespace psplab::net
