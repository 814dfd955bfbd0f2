#include "server/io/scenario_ghosts.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"
#include "server/io/scenario.hpp"

namespace psplab {
namespace {

using nlohmann::json;

std::string refused_field(const char* ghosts) {
  try {
    parse_scenario_ghosts(json::parse(ghosts), "ghosts");
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

TEST(ScenarioGhosts, EachGhostIsAControllerChoice) {
  const auto ghosts = parse_scenario_ghosts(
      json::parse(R"([{"controller": {"kind": "pid", "params": {"kp": 0.3}}}, {"controller": {"kind": "smc"}}])"),
      "ghosts");
  ASSERT_EQ(ghosts.size(), 2u);
  EXPECT_EQ(ghosts[0].kind, "pid");
  EXPECT_EQ(ghosts[0].params, (std::vector<std::pair<std::string, double>>{{"kp", 0.3}}));
  EXPECT_EQ(ghosts[1].kind, "smc");
  EXPECT_TRUE(ghosts[1].params.empty());
}

TEST(ScenarioGhosts, BadGhostsAreRefusedNamingTheField) {
  EXPECT_EQ(refused_field(R"({"controller": {"kind": "pid"}})"), "ghosts");
  EXPECT_EQ(refused_field(R"([{"kind": "pid"}])"), "ghosts[0].kind");
  EXPECT_EQ(refused_field(R"([{}])"), "ghosts[0].controller");
  EXPECT_EQ(refused_field(R"([{"controller": {"kind": "pid", "params": {"kp": -1}}}])"),
            "ghosts[0].controller.params.kp");
  EXPECT_EQ(refused_field(R"([{"controller": {"kind": "pid"}}, {"controller": {"kind": "lqr"}}])"),
            "ghosts[1].controller.kind");
  EXPECT_EQ(refused_field(
                R"([{"controller": {"kind": "pid"}}, {"controller": {"kind": "pid"}}, {"controller": {"kind": "pid"}},
                             {"controller": {"kind": "pid"}}])"),
            "ghosts");
}

TEST(ScenarioGhosts, AScenarioFileNamesItsGhostsAndTitle) {
  const Scenario s =
      parse_scenario(json::parse(R"({"duration": 1, "title": "Two robots", "trajectory": {"kind": "circle"},
      "controller": {"kind": "dgfnc"}, "ghosts": [{"controller": {"kind": "pid"}}]})"),
                     ".");
  EXPECT_EQ(s.title, "Two robots");
  ASSERT_EQ(s.ghosts.size(), 1u);
  EXPECT_EQ(s.ghosts[0].kind, "pid");
}

}  // namespace
}  // namespace psplab
