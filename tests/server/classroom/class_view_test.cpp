// The teacher's view of the class without a transport: each session's figures, the list main first,
// and the one class message every class socket gets.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "server/classroom/classroom.hpp"
#include "tests/server/classroom/classroom_testing.hpp"

namespace psplab::classroom {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

class ClassViewTest : public ::testing::Test {
 protected:
  testing::ClassBench bench_;
  Classroom& room_ = bench_.room;
};

TEST_F(ClassViewTest, ASessionIsDescribedByItsFigures) {
  ASSERT_TRUE(bench_.submit(Caller::teacher(), "main", "add_ghost", {{"controller", {{"kind", "pid"}}}}).ok);
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(room_.describe(room_.get("main"))["tool_error_rms_mm"].is_null()) << "nothing recorded yet";
  bench_.recorder.poll_once();  // the figures come from the session's history
  const json main = room_.describe(room_.get("main"));
  EXPECT_EQ(main["id"], "main");
  EXPECT_EQ(main["name"], "teacher");
  EXPECT_EQ(main["clients"], 0) << "nothing attached";
  EXPECT_GT(main["step"].get<std::int64_t>(), 0);
  EXPECT_GT(main["time"].get<double>(), 0);
  EXPECT_EQ(main["paused"], false);
  EXPECT_TRUE(main["tool_error_rms_mm"].is_number());
  EXPECT_EQ(main["rules"].size(), 3u);
  EXPECT_EQ(main["controller"]["kind"], "dgfnc");
  EXPECT_EQ(main["ghosts"], 1);
  EXPECT_TRUE(main["fault"].is_null());
  EXPECT_FALSE(main.contains("path"));
  const json with_path = room_.describe(room_.get("main"), true);
  ASSERT_TRUE(with_path["path"].is_array());
  EXPECT_FALSE(with_path["path"].empty());
  EXPECT_LE(with_path["path"].size(), 40u) << "the last 4 s as 40 points at most";
  EXPECT_EQ(with_path["path"][0].size(), 2u) << "[x, y]";
}

TEST_F(ClassViewTest, TheListAndTheClassMessageHoldEverySessionMainFirst) {
  const Created ada = bench_.fork("Ada"), bob = bench_.fork("Bob");
  const json list = room_.list();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0]["id"], "main");
  EXPECT_EQ(list[1]["id"], ada.id);
  EXPECT_EQ(list[2]["name"], "Bob");
  EXPECT_FALSE(list[1].contains("path"));
  room_.lock_gains(Caller::teacher(), true);
  const json message = json::parse(room_.class_message());
  EXPECT_EQ(message["type"], "class");
  EXPECT_EQ(message["gains_locked"], true);
  ASSERT_EQ(message["sessions"].size(), 3u);
  EXPECT_EQ(message["sessions"][2]["id"], bob.id);
  for (const json& s : message["sessions"]) EXPECT_TRUE(s["path"].is_array()) << s["id"];
  EXPECT_EQ(message.dump().find(ada.token), std::string::npos) << "never a token";
}

}  // namespace
}  // namespace psplab::classroom
