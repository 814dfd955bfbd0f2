#include "server/io/rules_json.hpp"

#include "engine/fuzzy_rules.hpp"
#include "server/io/json_input.hpp"

namespace psplab {

using nlohmann::json;

RuleSet parse_rule_set(const json& j, const std::string& path) {
  RuleSet set;
  require_keys(j, path, {"integral", "rules"});
  optional_field(j, "integral", path, [&](const json& v, const std::string& f) { set.integral = read_number(v, f); });
  const json& rules = required_field(j, "rules", path);
  if (!rules.is_array()) throw InputError(path + ".rules", "must be an array");
  if (rules.size() > static_cast<std::size_t>(kRMaxParam.spec.max))
    throw InputError(path + ".rules",
                     "at most " + std::to_string(static_cast<int>(kRMaxParam.spec.max)) + " rules (the largest r_max)");
  for (std::size_t r = 0; r < rules.size(); ++r) {
    const std::string rp = path + ".rules[" + std::to_string(r) + "]";
    require_keys(rules[r], rp, {"centre", "width", "weight", "firing", "significance"});
    FuzzyRule rule;
    for (const char* key : {"centre", "width"}) {
      const json& v = required_field(rules[r], key, rp);
      if (!v.is_array() || v.size() != 2) throw InputError(rp + "." + key, "must be an array of 2 numbers");
      auto& target = std::string(key) == "centre" ? rule.centre : rule.width;
      target = {read_number(v[0], rp + "." + key + "[0]"), read_number(v[1], rp + "." + key + "[1]")};
      if (std::string(key) == "width" && !(target[0] > 0 && target[1] > 0))
        throw InputError(rp + ".width", "each width must be > 0");
    }
    rule.weight = read_number(required_field(rules[r], "weight", rp), rp + ".weight");
    optional_field(rules[r], "firing", rp,
                   [&](const json& v, const std::string& f) { rule.firing = read_number(v, f, 0, 1); });
    optional_field(rules[r], "significance", rp, [&](const json& v, const std::string& f) {
      rule.significance = read_number(v, f, 0, 1);
      if (rule.significance == 0) throw InputError(f, "must be in (0, 1], got 0");
    });
    set.rules.push_back(rule);
  }
  return set;
}

json rule_set_to_json(const RuleSet& set, RuleFiring firing) {
  json rules = json::array();
  for (const FuzzyRule& r : set.rules) {
    json rule = {{"centre", r.centre}, {"width", r.width}, {"weight", r.weight}, {"significance", r.significance}};
    if (firing == RuleFiring::written) rule["firing"] = r.firing;
    rules.push_back(std::move(rule));
  }
  return {{"integral", set.integral}, {"rules", rules}};
}

std::array<RuleSet, 3> parse_rule_sets(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) throw InputError(path, "must be an array of 3 rule sets (one per joint)");
  std::array<RuleSet, 3> sets;
  for (std::size_t k = 0; k < 3; ++k) sets[k] = parse_rule_set(j[k], path + "[" + std::to_string(k) + "]");
  return sets;
}

json rule_sets_to_json(const std::array<RuleSet, 3>& sets, RuleFiring firing) {
  json out = json::array();
  for (const RuleSet& s : sets) out.push_back(rule_set_to_json(s, firing));
  return out;
}

}  // namespace psplab
