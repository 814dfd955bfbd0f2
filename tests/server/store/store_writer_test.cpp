#include "server/store/store_writer.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "tests/server/store/store_testing.hpp"

namespace psplab::store {
namespace {

TEST(StoreWriter, RunsJobsInOrderAndFlushWaitsForThem) {
  testing::TempFolder dir;
  Store store(dir.path());
  std::vector<std::string> lines;
  StoreWriter writer(store, [&](const std::string& line) { lines.push_back(line); });
  for (int k = 0; k < 100; ++k) writer.post([k](Store& s) { s.set_meta("k", std::to_string(k)); });
  writer.flush();
  EXPECT_EQ(store.meta("k"), "99");
  EXPECT_TRUE(lines.empty());
}

TEST(StoreWriter, AFailingJobIsLoggedAndTheNextOnesRun) {
  testing::TempFolder dir;
  Store store(dir.path());
  std::vector<std::string> lines;
  StoreWriter writer(store, [&](const std::string& line) { lines.push_back(line); });
  writer.post([](Store&) { throw StoreError("/x/psplab.db", "disk full"); });
  writer.post([](Store& s) { s.set_meta("after", "yes"); });
  writer.flush();
  EXPECT_EQ(writer.failures(), 1u);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("disk full"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("succeed again"), std::string::npos) << lines[1];
  EXPECT_EQ(store.meta("after"), "yes");
}

TEST(StoreWriter, StoppingRunsWhatIsStillQueued) {
  testing::TempFolder dir;
  Store store(dir.path());
  {
    StoreWriter writer(store, [](const std::string&) {});
    for (int k = 0; k < 50; ++k) writer.post([k](Store& s) { s.set_meta("k", std::to_string(k)); });
  }
  EXPECT_EQ(store.meta("k"), "49");
}

TEST(StoreWriter, CallRunsAfterThePostedJobsAndReturnsOrRethrows) {
  testing::TempFolder dir;
  Store store(dir.path());
  std::vector<std::string> lines;
  StoreWriter writer(store, [&](const std::string& line) { lines.push_back(line); });
  for (int k = 0; k < 20; ++k) writer.post([k](Store& s) { s.set_meta("k", std::to_string(k)); });
  EXPECT_EQ(writer.call([](Store& s) { return s.meta("k"); }), "19");
  EXPECT_THROW(writer.call([](Store&) -> int { throw std::invalid_argument("no such entry"); }), std::invalid_argument);
  EXPECT_EQ(writer.failures(), 0u) << "the caller has its own error, not the log";
  EXPECT_TRUE(lines.empty());
  EXPECT_THROW(writer.call([](Store&) -> int { throw StoreError("/x/psplab.db", "disk full", true); }), StoreError);
  writer.flush();  // the caller has the error first, then the writer counts it
  EXPECT_EQ(writer.failures(), 1u) << "the store failed: counted and logged as well";
  EXPECT_EQ(lines.size(), 1u);
  writer.call([](Store& s) { s.set_meta("void", "yes"); });
  EXPECT_EQ(store.meta("void"), "yes");
}

TEST(StoreWriter, FailingUntilAPostedWriteSucceedsAndARunOfFailuresLogsOnce) {
  testing::TempFolder dir;
  Store store(dir.path());
  std::vector<std::string> lines;
  StoreWriter writer(store, [&](const std::string& line) { lines.push_back(line); });
  EXPECT_FALSE(writer.failing());
  for (int k = 0; k < 30; ++k) writer.post([](Store&) { throw StoreError("/x/psplab.db", "disk full", true); });
  writer.flush();
  EXPECT_TRUE(writer.failing());
  EXPECT_EQ(writer.failures(), 30u);
  EXPECT_EQ(lines.size(), 1u) << "the same failure again within " << kFailureLogPeriod.count() << " s is counted only";
  writer.call([](Store& s) { return s.meta("k"); });
  EXPECT_TRUE(writer.failing()) << "a call may only have read";
  writer.post([](Store& s) { s.set_meta("k", "1"); });
  writer.flush();
  EXPECT_FALSE(writer.failing());
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[1].find("succeed again"), std::string::npos) << lines[1];
}

}  // namespace
}  // namespace psplab::store
