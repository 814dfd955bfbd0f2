#pragma once
// The Gaussian fuzzy-neural controller that DGFNC and SOFNN share (docs/model.md §5, paper eq. 2–3, 18–19):
// the same sliding surface, supervisor, rule base and adaptation laws; the kinds differ only in
// structure learning (learn_structure()).
//
// Per rule k over z = (e, ė):  Γ_k = Π_i exp(−(z_i − m_ik)²/σ_ik²)  (computed as one exp of the sum),
//   u_fnn = Σ_k ξ_k Γ_k,  u = (u_fnn + u_H)/h,  u_H = hitting_control(s).
// Adaptation, explicit Euler with the control period, from the parameters that made this step's output:
//   ξ_k += period·η_ξ·s·Γ_k,   m_ik += period·η_m·s·ξ_k·Γ_k·2(z_i − m_ik)/σ_ik²   (σ not adapted).
// These are period·η·s·∂u_fnn/∂param: with s > 0 (the output is behind the reference) they raise u.
// Robust modifications (all off at 0): no adaptation while |s| ≤ dead_zone, or (anti_windup) while the
// last command was clipped in the direction s pushes; the weight law gains the e-modification term
// −η_ξ·Γ_k·ν·|s|·ξ_k; then ξ_k and m_ik are projected onto |ξ_k| ≤ xi_max and |m_ik| ≤ centre_max·σ_ik.
//
// Order of one update:
//   1. e, ė, ∫e dt (integral first) — JointController::update;
//   2. s = ė + k1·e + k2·∫e dt;
//   3. one pass over the rules: Γ_k, its contribution ξ_k·Γ_k to u_fnn, then the Euler step of
//      ξ_k and m_k (which reads the pre-step ξ_k). The output only uses pre-step values, so this is
//      exactly "output, then adaptation", done in one pass;
//   4. u_fnn/h and u_H/h reported, torque saturated (JointController::update);
//   5. structure learning with this step's Γ values (learn_structure): a new rule is appended with
//      m = z, σ = σ_c, ξ = 0 and Γ = 1 (its firing at z), and is adapted from the next step on.
#include <array>
#include <span>
#include <vector>

#include "engine/controller.hpp"

namespace psplab {

inline constexpr ParamField kEtaXiParam{{.name = "eta_xi",
                                         .unit = "N·m/(rad/s)/s",
                                         .min = 0,
                                         .max = 1e3,
                                         .default_value = 0.5,
                                         .meaning = "learning rate of the rule weights: dξ/dt = eta_xi·s·Γ"},
                                        &ControllerParams::eta_xi};
inline constexpr ParamField kEtaMParam{{.name = "eta_m",
                                        .unit = "z_i²/(N·m·rad)",
                                        .min = 0,
                                        .max = 1e3,
                                        .default_value = 0.015,
                                        .meaning = "learning rate of the rule centres: dm/dt = eta_m·s·ξ·Γ·2(z−m)/σ²"},
                                       &ControllerParams::eta_m};
inline constexpr ParamField kSigmaCParam{{.name = "sigma_c",
                                          .unit = "rad, rad/s",
                                          .min = 0,
                                          .max = 1e3,
                                          .default_value = 2,
                                          .meaning = "width of a new rule's membership functions, both inputs",
                                          .min_exclusive = true},
                                         &ControllerParams::sigma_c};
inline constexpr ParamField kGammaThParam{{.name = "gamma_th",
                                           .unit = "-",
                                           .min = 0,
                                           .max = 1,
                                           .default_value = 0.1,
                                           .meaning = "a rule is added only where the strongest firing is below this"},
                                          &ControllerParams::gamma_th};
inline constexpr ParamField kEThParam{
    {.name = "e_th",
     .unit = "rad",
     .min = 0,
     .max = 1e3,
     .default_value = 1e-5,
     .meaning = "error scale of growth (DGFNC: C_e = |e|/e_th; SOFNN: no growth while |e| <= e_th)",
     .min_exclusive = true},
    &ControllerParams::e_th};
inline constexpr ParamField kRMaxParam{{.name = "r_max",
                                        .unit = "-",
                                        .min = 1,
                                        .max = 200,
                                        .default_value = 25,
                                        .meaning = "most rules the controller may hold",
                                        .integer = true},
                                       &ControllerParams::r_max};
inline constexpr ParamField kHParam{{.name = "h",
                                     .unit = "-",
                                     .min = 0,
                                     .max = 1e3,
                                     .default_value = 1,
                                     .meaning = "input gain of the plant model: u = (u_fnn + u_H)/h",
                                     .min_exclusive = true},
                                    &ControllerParams::h};

// Robust adaptation (the standard modifications of adaptive control; docs/dgfnc-interaction.md). Each
// switches off at 0, which is the paper's law; DGFNC's table lists them, SOFNN's does not (always off).
// DGFNC's defaults turn on only the weight projection, the one the interaction sweeps show to matter.
inline constexpr ParamField kXiMaxParam{
    {.name = "xi_max",
     .unit = "N·m",
     .min = 0,
     .max = 100,
     .default_value = 0.05,
     .meaning =
         "projection: every rule weight stays in [-xi_max, xi_max] (0: off); default twice the hold torque at 2 kg"},
    &ControllerParams::xi_max};
inline constexpr ParamField kCentreMaxParam{
    {.name = "centre_max",
     .unit = "σ",
     .min = 0,
     .max = 1e3,
     .default_value = 0,
     .meaning = "projection: every rule centre stays in |m| <= centre_max·σ of its rule (0: off)"},
    &ControllerParams::centre_max};
inline constexpr ParamField kELeakageParam{
    {.name = "e_leakage",
     .unit = "1/(N·m)",
     .min = 0,
     .max = 1e4,
     .default_value = 0,
     .meaning =
         "e-modification: dξ/dt = eta_xi·Γ·(s − e_leakage·|s|·ξ) pulls weights back while |s| is large (0: off)"},
    &ControllerParams::e_leakage};
inline constexpr ParamField kDeadZoneParam{
    {.name = "dead_zone",
     .unit = "rad/s",
     .min = 0,
     .max = 1e3,
     .default_value = 0,
     .meaning = "no adaptation of weights or centres while |s| <= dead_zone (0: off)"},
    &ControllerParams::dead_zone};
inline constexpr ParamField kAntiWindupParam{
    {.name = "anti_windup",
     .unit = "-",
     .min = 0,
     .max = 1,
     .default_value = 0,
     .meaning = "1: while the torque is clipped, the integral and the weights stop growing in the clipping direction",
     .integer = true},
    &ControllerParams::anti_windup};

/// Common part of DGFNC and SOFNN (see the file comment for the order of operations).
/// Rules whose exponent Σ(z_i − m_ik)²/σ_ik² exceeds this fire with Γ < 2e-22: they are taken as
/// silent (Γ = 0, no exp call, no adaptation). Their contribution to u would be below 1e-22 N·m, far
/// below the round-off of a torque, so the control law is unchanged; the update cost then grows
/// with the rules near z, not with R.
inline constexpr double kSilentExponent = 50.0;

class FuzzyNeuralController : public JointController {
 public:
  std::span<const FuzzyRule> rules() const final { return rules_; }
  RuleSet export_rules() const final { return {rules_, integral()}; }
  ControllerState state() const final;
  void reset() final;

 protected:
  template <std::size_t N>
  explicit FuzzyNeuralController(const ParamTable<N>& table) : JointController(table) {
    rules_.reserve(static_cast<std::size_t>(params().r_max));
  }

  /// Structure learning after this step's output and adaptation; every rule's `firing` holds its
  /// Γ_k of this step and `max_firing` their maximum (0 without rules).
  virtual void learn_structure(const JointSignals& in, const ControlOutput& out, double max_firing) = 0;

  /// Appends a rule at z = (e, ė) of `out` with width σ_c, ξ = 0, Γ = 1, I = 1; emits rule_added.
  void add_rule(const ControlOutput& out);
  /// The rule base, for pruning.
  std::vector<FuzzyRule>& mutable_rules() { return rules_; }

 private:
  void control(const JointSignals& in, ControlOutput& out) final;
  /// r_max may not drop below the current rule count or the warm-start set's.
  void check_param(const ParamSpec& spec, double value) const final;
  /// At most r_max rules, every number finite, widths > 0, firing in [0, 1], significance in (0, 1].
  void check_rules(std::span<const FuzzyRule> rules) const final;
  void take_rules(const RuleSet& current, const RuleSet& initial) final;

  std::vector<FuzzyRule> rules_;          // reserved to r_max: no allocation while updating
  std::vector<FuzzyRule> initial_rules_;  // the warm-start set reset() returns to
};

}  // namespace psplab
