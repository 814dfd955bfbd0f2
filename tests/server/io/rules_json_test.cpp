#include "server/io/rules_json.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

TEST(RulesJson, RuleSetsRoundTrip) {
  std::array<RuleSet, 3> sets;
  sets[1].integral = 0.25;
  sets[1].rules.push_back({{0.1, -2.0}, {2.0, 2.0}, 0.013, 0.0, 1.0});
  const auto back = parse_rule_sets(rule_sets_to_json(sets), "rules");
  EXPECT_EQ(back[1].integral, 0.25);
  ASSERT_EQ(back[1].rules.size(), 1u);
  EXPECT_EQ(back[1].rules[0].centre[1], -2.0);
  EXPECT_EQ(back[1].rules[0].weight, 0.013);
  EXPECT_THROW(parse_rule_sets(json::array(), "rules"), InputError);
}

TEST(RulesJson, FiringIsWrittenOnRequestAndReadBack) {
  RuleSet set{{{.centre = {0.1, -2.0}, .width = {2.0, 2.0}, .weight = 0.013, .firing = 0.75, .significance = 0.5}},
              0.25};
  EXPECT_FALSE(rule_set_to_json(set, RuleFiring::omitted)["rules"][0].contains("firing"));
  const RuleSet back = parse_rule_set(rule_set_to_json(set, RuleFiring::written), "set");
  EXPECT_EQ(back, set);
  EXPECT_EQ(parse_rule_set(rule_set_to_json(set, RuleFiring::omitted), "set").rules[0].firing, 0.0);
  json bad = rule_set_to_json(set, RuleFiring::written);
  bad["rules"][0]["firing"] = 1.5;
  EXPECT_THROW(parse_rule_set(bad, "set"), InputError);
}

TEST(RulesJson, BadRulesNameTheField) {
  json sets =
      json::parse(R"([{"rules": []}, {"rules": [{"centre": [0, 1], "width": [2], "weight": 0}]}, {"rules": []}])");
  try {
    parse_rule_sets(sets, "rules");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "rules[1].rules[0].width");
  }
}

TEST(RulesJson, RefusesWhatNoControllerWouldLoad) {
  // Found by the fuzz target: these parsed, then load_rules threw ParamError.
  auto field_of = [](const char* rule) {
    const json sets = json::parse(std::string(R"([{"rules": [)") + rule + R"(]}, {"rules": []}, {"rules": []}])");
    try {
      parse_rule_sets(sets, "rules");
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string();
  };
  EXPECT_EQ(field_of(R"({"centre": [0, 0], "width": [0, 1], "weight": 0})"), "rules[0].rules[0].width");
  EXPECT_EQ(field_of(R"({"centre": [0, 0], "width": [1, -1], "weight": 0})"), "rules[0].rules[0].width");
  EXPECT_EQ(field_of(R"({"centre": [0, 0], "width": [1, 1], "weight": 0, "significance": 0})"),
            "rules[0].rules[0].significance");
  EXPECT_EQ(field_of(R"({"centre": [0, 0], "width": [1, 1], "weight": 0, "significance": 1})"), "");
  json many =
      json::array({json{{"rules", json::array()}}, json{{"rules", json::array()}}, json{{"rules", json::array()}}});
  for (int r = 0; r < 201; ++r) many[0]["rules"].push_back({{"centre", {0, 0}}, {"width", {1, 1}}, {"weight", 0}});
  EXPECT_THROW(parse_rule_sets(many, "rules"), InputError);
}

}  // namespace
}  // namespace psplab
