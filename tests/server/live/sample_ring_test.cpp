#include "server/live/sample_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace psplab::live {
namespace {

/// A sample whose every field is derived from its step, so a torn copy is detectable.
Sample sample_for(std::int64_t step) {
  Sample s;
  s.step = step;
  const double x = static_cast<double>(step);
  s.time = x * 1e-3;
  s.tool_desired = Vec3::Constant(x);
  s.tool_actual = Vec3::Constant(-x);
  s.tool_error = 2 * x;
  s.torque = Vec3(x, x + 1, x + 2);
  s.surface = Vec3::Constant(3 * x);
  s.rules = {static_cast<int>(step), static_cast<int>(step), static_cast<int>(step)};
  s.compute_time = x;
  return s;
}

bool consistent(const StampedSample& s) {
  const double x = static_cast<double>(s.sample.step);
  return s.wall_ns == s.sample.step && s.sample.time == x * 1e-3 && s.sample.tool_desired == Vec3::Constant(x) &&
         s.sample.tool_actual == Vec3::Constant(-x) && s.sample.tool_error == 2 * x &&
         s.sample.torque == Vec3(x, x + 1, x + 2) && s.sample.surface == Vec3::Constant(3 * x) &&
         s.sample.rules[2] == static_cast<int>(s.sample.step) && s.sample.compute_time == x;
}

TEST(SampleRing, CopiesTheRunSinceAStep) {
  SampleRing ring(8);
  EXPECT_FALSE(ring.latest());
  ring.begin_run(kMainRobot, 0);
  for (std::int64_t k = 0; k < 5; ++k) ring.push(sample_for(k), k);
  std::vector<StampedSample> out;
  RingRead r = ring.copy_since(2, out, 100);
  EXPECT_EQ(r.copied, 3u);
  EXPECT_EQ(r.next_step, 5);
  EXPECT_EQ(r.missed, 0u);
  EXPECT_EQ(out.front().sample.step, 2);
  EXPECT_EQ(ring.latest()->sample.step, 4);
  out.clear();
  EXPECT_EQ(ring.copy_since(0, out, 2).copied, 2u);  // at most max
  out.clear();
  EXPECT_EQ(ring.copy_since(9, out, 100).copied, 0u);  // nothing newer yet
}

TEST(SampleRing, AReaderThatFellBehindLearnsHowMuchItMissed) {
  SampleRing ring(8);
  ring.begin_run(kMainRobot, 0);
  for (std::int64_t k = 0; k < 20; ++k) ring.push(sample_for(k), k);
  std::vector<StampedSample> out;
  const RingRead r = ring.copy_since(0, out, 100);
  EXPECT_EQ(r.missed, 12u);
  EXPECT_EQ(r.copied, 8u);
  EXPECT_EQ(out.front().sample.step, 12);
}

TEST(SampleRing, ANewRunHidesTheOldOneAndMayStartLate) {
  SampleRing ring(16);
  ring.begin_run(kMainRobot, 0);
  for (std::int64_t k = 0; k < 5; ++k) ring.push(sample_for(k), k);
  ring.begin_run(2, 100);  // a ghost that joins at step 100
  EXPECT_FALSE(ring.latest());
  EXPECT_EQ(ring.robot(), 2);
  for (std::int64_t k = 100; k < 103; ++k) ring.push(sample_for(k), k);
  std::vector<StampedSample> out;
  EXPECT_EQ(ring.copy_since(0, out, 100).copied, 3u);
  EXPECT_EQ(out.front().sample.step, 100);
  EXPECT_EQ(out.front().robot, 2);
  out.clear();
  EXPECT_EQ(ring.copy_since(102, out, 100).copied, 1u);
}

TEST(SampleRing, ReadersSeeOnlyWholeSamplesUnderAConcurrentWriter) {
  SampleRing ring(64);  // small, so the writer laps the readers often
  ring.begin_run(kMainRobot, 0);
  constexpr std::int64_t kSteps = 200000;
  std::atomic<bool> done{false};
  std::atomic<long> torn{0}, read{0}, disorder{0};
  std::atomic<int> readers{0};
  // The writer keeps going until both readers are running and have copied plenty, then some.
  std::thread writer([&] {
    while (readers.load() < 2) std::this_thread::yield();
    for (std::int64_t k = 0; k < kSteps || (read.load() < 10000 && k < 100 * kSteps); ++k) ring.push(sample_for(k), k);
    done = true;
  });
  auto reader = [&] {
    ++readers;
    std::vector<StampedSample> out;
    std::int64_t next = 0;
    while (!done.load()) {
      out.clear();
      const RingRead r = ring.copy_since(next, out, 32);
      for (std::size_t i = 0; i < out.size(); ++i) {
        torn += !consistent(out[i]);
        disorder += i > 0 && out[i].sample.step <= out[i - 1].sample.step;
      }
      read += static_cast<long>(out.size());
      next = r.next_step;
      if (const auto latest = ring.latest()) torn += !consistent(*latest);
    }
  };
  std::thread r1(reader), r2(reader);
  writer.join();
  r1.join();
  r2.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(disorder.load(), 0);
  EXPECT_GT(read.load(), 0);
}

TEST(SampleRing, EveryReadNamesItsRunSoAReaderSeesAResetEvenPastItsStep) {
  SampleRing ring(64);
  std::vector<StampedSample> out;
  EXPECT_EQ(ring.copy_since(0, out, 10).run, 0u) << "no run yet";
  ring.begin_run(kMainRobot, 0);
  for (std::int64_t k = 0; k < 10; ++k) ring.push(sample_for(k), k);
  const RingRead before = ring.copy_since(5, out, 100);
  EXPECT_EQ(before.run, 1u);
  ring.begin_run(kMainRobot, 0);  // a reset that then ran past step 10
  for (std::int64_t k = 0; k < 20; ++k) ring.push(sample_for(k), k);
  out.clear();
  const RingRead after = ring.copy_since(before.next_step, out, 100);
  EXPECT_EQ(after.run, 2u) << "the steps alone would not tell";
  EXPECT_EQ(out.front().sample.step, 10);
  ring.begin_run(3, 40);
  EXPECT_EQ(ring.copy_since(0, out, 100).run, 3u);
}

TEST(SampleRing, CapacityMustBeAPowerOfTwo) {
  EXPECT_THROW(SampleRing(12), std::invalid_argument);
  EXPECT_THROW(SampleRing(1), std::invalid_argument);
}

}  // namespace
}  // namespace psplab::live
