#pragma once
// Fuzzy rule sets of the three joints ↔ JSON (rules.json of a run, warm-start files).
#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/controller.hpp"

namespace psplab {

/// [{"integral": …, "rules": [{"centre": [m1, m2], "width": [σ1, σ2], "weight": ξ, "significance": I}]} ×3];
/// throws InputError naming the field.
std::array<RuleSet, 3> parse_rule_sets(const nlohmann::json& j, const std::string& path);
nlohmann::json rule_sets_to_json(const std::array<RuleSet, 3>& sets);

}  // namespace psplab
