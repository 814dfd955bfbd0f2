// The worker's books against a real loop (LoopParts: the core applies, the book writes what the
// worker would): disturbance views, change descriptions, reply bodies, views only on changes.
#include "server/live/session_book.hpp"

#include <gtest/gtest.h>

#include "server/live/command_json.hpp"
#include "server/live/loop_parts.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

struct BookRig : LoopParts {
  BookRig() : LoopParts(scenario(), testing::circle_scenario()["trajectory"], 1u << 10, 1u << 12) {}
  static Scenario scenario() {
    json j = testing::circle_scenario();
    j["duration"] = 10;
    return parse_scenario(j, ".");
  }
  /// Applies `text` and returns its command as the worker has it.
  std::unique_ptr<PendingCommand> run(const char* text) {
    static const RobotModel model;
    LoopParts::apply(parse_command(json::parse(text), {&model, "", 0}));
    for (OutItem& item : drain())
      if (item.command) return std::move(item.command);
    return nullptr;
  }
  void steps(int n) {
    for (int k = 0; k < n; ++k) core->step(k);
  }
};

TEST(SessionBook, DisturbanceViewsFollowAddRemoveAndClearAtTheirTime) {
  BookRig rig;
  auto p =
      rig.run(R"({"op": "apply", "disturbance": {"channel": "tool_force", "profile": "step", "force": [0.01, 0, 0]}})");
  ASSERT_TRUE(p->reply.ok);
  EXPECT_EQ(p->reply.body["disturbance_ids"], json::array({1}));
  rig.steps(2);
  rig.run(R"({"op": "apply", "disturbance": {"channel": "tool_force", "profile": "impulse", "force": [1, 0, 0],
                                              "duration": 0.005}})");
  rig.steps(3);
  p = rig.run(R"({"op": "apply", "remove_disturbance": 1})");
  ASSERT_TRUE(p->reply.ok) << p->reply.error.message;
  const double removed_at = p->reply.time;
  const auto& d = *p->view->disturbances;
  ASSERT_EQ(d.size(), 2u);
  EXPECT_TRUE(d[0].removed);
  EXPECT_EQ(d[0].end, removed_at);
  EXPECT_EQ(d[0].value["force"], json::array({0.01, 0, 0})) << "the value as given";
  EXPECT_FALSE(d[1].removed);
  EXPECT_DOUBLE_EQ(d[1].start, 0.002);
  EXPECT_DOUBLE_EQ(d[1].end, 0.007);
  rig.steps(10);  // the impulse ends on its own: not removed
  p = rig.run(R"({"op": "apply", "clear_disturbances": true})");
  ASSERT_TRUE(p->reply.ok) << p->reply.error.message;
  EXPECT_FALSE(p->view->disturbances->at(1).removed) << "it had ended before the clear";
  EXPECT_EQ(p->what, std::vector<std::string>{"disturbances cleared"});
}

TEST(SessionBook, DescribesEachChangeAndTheBlendOfATrajectory) {
  BookRig rig;
  auto p = rig.run(R"({"op": "controller", "params": {"k1": 40, "k2": 3}})");
  EXPECT_EQ(p->what, (std::vector<std::string>{"param k1 = 40", "param k2 = 3"}));
  p = rig.run(R"({"op": "trajectory", "kind": "circle", "radius": 0.03, "ramp_in": 0.5})");
  ASSERT_TRUE(p->reply.ok) << p->reply.error.message;
  ASSERT_EQ(p->what.size(), 1u);
  EXPECT_NE(p->what[0].find("trajectory circle, joined over"), std::string::npos) << p->what[0];
  EXPECT_EQ((*p->view->trajectory)["radius"], 0.03);
}

TEST(SessionBook, ReadsAnswerFromTheSnapshotWithoutANewView) {
  BookRig rig;
  const std::uint64_t version = rig.book->view()->version;
  auto p = rig.run(R"({"op": "get_controller"})");
  ASSERT_TRUE(p->reply.ok);
  EXPECT_FALSE(p->view);
  EXPECT_EQ(rig.book->view()->version, version);
  EXPECT_EQ(p->reply.body["kind"], "dgfnc");
  EXPECT_EQ(p->reply.body["params"].size(), 3u);
  p = rig.run(R"({"op": "controller", "params": {"k1": 41}})");
  EXPECT_GT(p->view->version, version);
  EXPECT_EQ(p->view->robots[0].controller.params[0][0], std::make_pair(std::string("k1"), 41.0));
}

}  // namespace
}  // namespace psplab::live
