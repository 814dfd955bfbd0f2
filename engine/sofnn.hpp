#pragma once
// Self-organising fuzzy-neural controller with pruning (docs/model.md §5 baseline, Hsu/Lin family): the
// shared fuzzy-neural controller of fuzzy_rules.hpp (same surface, supervisor, adaptation laws and
// defaults as DGFNC; order of operations documented there) with a different structure learning,
// the kind the paper argues against.
//
// Structure learning, every step, with this step's Γ values:
//   1. significance: I_k ← I_k·exp(−τ_p) if Γ_k < Γ_prune, else I_k ← 1 (I_k = 1 for a new rule);
//   2. pruning: every rule with I_k < I_th is deleted (event rule_pruned with its index before
//      this step's deletions); the others keep their order;
//   3. growth: add a rule (m = z, σ = σ_c, ξ = 0) when max_k Γ_k < Γ_th (over the rules evaluated
//      this step, pruned ones included; 0 without rules), R < R_max after pruning, and |e| > e_th
//      (so that it does not grow at zero error).
// DGFNC's c_th and t_max do not exist here: this growth rule has no C_add and no time budget.
// With τ_p = 0.005 per step a rule that stops firing is deleted after ln(1/I_th)/τ_p ≈ 461 steps.
#include <memory>
#include <string_view>

#include "engine/fuzzy_rules.hpp"

namespace psplab {

class Sofnn final : public FuzzyNeuralController {
 public:
  /// Parameters: DGFNC's without c_th and t_max, plus tau_p, gamma_prune, i_th.
  Sofnn();
  std::string_view kind() const override { return "sofnn"; }
  std::unique_ptr<JointController> clone() const override;

 private:
  void learn_structure(const JointSignals& in, const ControlOutput& out, double max_firing) override;
};

}  // namespace psplab
