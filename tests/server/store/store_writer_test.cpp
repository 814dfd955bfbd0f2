#include "server/store/store_writer.hpp"

#include <gtest/gtest.h>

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
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("disk full"), std::string::npos) << lines[0];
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
  EXPECT_THROW(writer.call([](Store&) -> int { throw StoreError("/x/psplab.db", "disk full"); }), StoreError);
  EXPECT_EQ(writer.failures(), 0u) << "the caller has the error, not the log";
  EXPECT_TRUE(lines.empty());
  writer.call([](Store& s) { s.set_meta("void", "yes"); });
  EXPECT_EQ(store.meta("void"), "yes");
}

}  // namespace
}  // namespace psplab::store
