#pragma once
// Fuzzy rule sets of the three joints ↔ JSON (rules.json of a run, warm-start files, checkpoints).
#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/controller.hpp"

namespace psplab {

/// Whether each rule's firing Γ_k of the last update is written: a rules.json file (what a warm start
/// loads) leaves it out, a checkpoint and GET /controller/rules keep it.
enum class RuleFiring { omitted, written };

/// {"integral": …, "rules": [{"centre": [m1, m2], "width": [σ1, σ2], "weight": ξ, "firing"?: Γ,
/// "significance": I}]}; "integral" (default 0), "firing" (in [0, 1], default 0) and "significance"
/// (in (0, 1], default 1) may be left out. Throws InputError naming the field.
RuleSet parse_rule_set(const nlohmann::json& j, const std::string& path);
nlohmann::json rule_set_to_json(const RuleSet& set, RuleFiring firing);

/// [rule set ×3], one per joint; throws InputError naming the field.
std::array<RuleSet, 3> parse_rule_sets(const nlohmann::json& j, const std::string& path);
nlohmann::json rule_sets_to_json(const std::array<RuleSet, 3>& sets, RuleFiring firing = RuleFiring::omitted);

}  // namespace psplab
