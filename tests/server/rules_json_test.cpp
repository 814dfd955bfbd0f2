#include "server/rules_json.hpp"

#include <gtest/gtest.h>

#include "server/json_input.hpp"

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

TEST(RulesJson, BadRulesNameTheField) {
  json sets = json::parse(R"([{"rules": []}, {"rules": [{"centre": [0, 1], "width": [2], "weight": 0}]}, {"rules": []}])");
  try {
    parse_rule_sets(sets, "rules");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "rules[1].rules[0].width");
  }
}

}  // namespace
}  // namespace psplab
