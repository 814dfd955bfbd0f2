#include "engine/fuzzy_rules.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/sliding_mode.hpp"

namespace psplab {

namespace {

// Throws ParamError naming rules[index].member unless `ok`.
void require(bool ok, std::size_t index, std::string_view member, std::string_view condition) {
  if (ok) return;
  const std::string field = "rules[" + std::to_string(index) + "]." + std::string(member);
  throw ParamError(field, "must be " + std::string(condition));
}

// Projection onto the bounds of the robust adaptation (a bound of 0 is off).
void project(FuzzyRule& rule, const ControllerParams& p) {
  if (p.xi_max > 0) rule.weight = std::clamp(rule.weight, -p.xi_max, p.xi_max);
  if (p.centre_max > 0) {
    for (std::size_t i = 0; i < 2; ++i) {
      const double bound = p.centre_max * rule.width[i];
      rule.centre[i] = std::clamp(rule.centre[i], -bound, bound);
    }
  }
}

bool all_finite(const std::array<double, 2>& values) { return std::isfinite(values[0]) && std::isfinite(values[1]); }

}  // namespace

void FuzzyNeuralController::check_rules(std::span<const FuzzyRule> rules) const {
  const auto r_max = static_cast<std::size_t>(params().r_max);
  if (rules.size() > r_max) {
    throw ParamError("rules",
                     "at most r_max = " + std::to_string(r_max) + " rules, got " + std::to_string(rules.size()));
  }
  for (std::size_t k = 0; k < rules.size(); ++k) {
    const FuzzyRule& rule = rules[k];
    require(all_finite(rule.centre), k, "centre", "finite");
    require(all_finite(rule.width) && rule.width[0] > 0 && rule.width[1] > 0, k, "width", "finite and > 0");
    require(std::isfinite(rule.weight), k, "weight", "finite");
    require(rule.firing >= 0 && rule.firing <= 1, k, "firing", "in [0, 1]");
    require(rule.significance > 0 && rule.significance <= 1, k, "significance", "in (0, 1]");
  }
}

void FuzzyNeuralController::take_rules(const RuleSet& current, const RuleSet& initial) {
  JointController::take_rules(current, initial);
  initial_rules_ = initial.rules;
  rules_.reserve(static_cast<std::size_t>(params().r_max));  // growth up to r_max allocates nothing
  rules_ = current.rules;
}

ControllerState FuzzyNeuralController::state() const {
  ControllerState s = JointController::state();
  s.initial.rules = initial_rules_;
  return s;
}

void FuzzyNeuralController::reset() {
  JointController::reset();
  rules_ = initial_rules_;
}

void FuzzyNeuralController::check_param(const ParamSpec& spec, double value) const {
  if (spec.name != kRMaxParam.spec.name) return;
  const std::size_t needed = std::max(rules_.size(), initial_rules_.size());
  if (value < static_cast<double>(needed)) {
    throw ParamError(std::string(spec.name),
                     "must be >= " + std::to_string(needed) + ", the rules held (current or warm-start set)");
  }
}

void FuzzyNeuralController::add_rule(const ControlOutput& out) {
  rules_.reserve(static_cast<std::size_t>(params().r_max));  // no-op unless r_max grew or after a clone
  const double sigma = params().sigma_c;
  rules_.push_back(
      {.centre = {out.error, out.error_rate}, .width = {sigma, sigma}, .weight = 0, .firing = 1, .significance = 1});
  emit(ControllerEventKind::rule_added, static_cast<int>(rules_.size()) - 1);
}

void FuzzyNeuralController::control(const JointSignals& in, ControlOutput& out) {
  const ControllerParams& p = params();
  const std::array<double, 2> z{out.error, out.error_rate};
  out.s = surface(out, p.k1, p.k2);
  const bool clipped_deeper = p.anti_windup != 0 && out.s * last_clip() > 0;
  const bool adapts = std::abs(out.s) > p.dead_zone && !clipped_deeper;
  const double gain = adapts ? in.period : 0.0;
  const double weight_rate = gain * p.eta_xi * out.s;                        // ξ_k += weight_rate·Γ_k
  const double leak_rate = gain * p.eta_xi * p.e_leakage * std::abs(out.s);  // ξ_k −= leak_rate·Γ_k·ξ_k
  const double centre_rate = gain * p.eta_m * out.s;  // m_ik += centre_rate·ξ_k·Γ_k·2(z_i−m_ik)/σ²
  double u_fnn = 0;
  double max_firing = 0;
  for (FuzzyRule& rule : rules_) {
    const std::array<double, 2> offset{z[0] - rule.centre[0], z[1] - rule.centre[1]};
    const std::array<double, 2> width_sq{rule.width[0] * rule.width[0], rule.width[1] * rule.width[1]};
    // Silence test without a division: Σ o_i²/σ_i² ≥ limit  ⇔  o_0²σ_1² + o_1²σ_0² ≥ limit·σ_0²σ_1².
    const double weighted = offset[0] * offset[0] * width_sq[1] + offset[1] * offset[1] * width_sq[0];
    const double product = width_sq[0] * width_sq[1];
    if (weighted >= kSilentExponent * product) {
      rule.firing = 0.0;  // a silent rule neither contributes nor adapts
      continue;
    }
    const double inverse_product = 1.0 / product;  // 1/σ_0² = σ_1²/(σ_0²σ_1²), and so on: one division
    const double firing = std::exp(-weighted * inverse_product);
    rule.firing = firing;
    u_fnn += rule.weight * firing;
    max_firing = std::max(max_firing, firing);
    const double centre_step = 2 * centre_rate * rule.weight * firing;  // pre-step ξ_k
    rule.weight += (weight_rate - leak_rate * rule.weight) * firing;
    rule.centre[0] += centre_step * offset[0] * (width_sq[1] * inverse_product);  // ·(z_i − m_ik)/σ_ik²
    rule.centre[1] += centre_step * offset[1] * (width_sq[0] * inverse_product);
    project(rule, p);
  }
  out.u_fnn = u_fnn / p.h;
  out.u_smc = hitting_control(out.s, p) / p.h;
  learn_structure(in, out, max_firing);
}

}  // namespace psplab
