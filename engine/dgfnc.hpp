#pragma once
// Dynamic Growing Fuzzy-Neural Controller (docs/model.md §5, paper §III): the shared fuzzy-neural
// controller of fuzzy_rules.hpp (surface, supervisor, rule base, adaptation; order of operations
// documented there) with the paper's growth rule and no pruning.
//
// Growth (eq. 12–17), every step, with this step's Γ values and the rule count before adding:
//   C_R = 1 − R/R_max,  C_t = 1 − loop_time/t_max,  C_e = |e|/E_th,
//   C_Γ = 1 if max_k Γ_k < Γ_th else 0 (with R = 0, max Γ = 0 so C_Γ = 1);
//   add a rule (m = z, σ = σ_c, ξ = 0) when C_add = C_R·C_t·C_e·C_Γ > C_th.
// R = R_max gives C_R = 0 and loop_time ≥ t_max gives C_t ≤ 0, which both block growth because the
// other factors are ≥ 0 and C_th ≥ 0; r_max cannot be set below R, so R never exceeds R_max.
#include <array>
#include <memory>
#include <string_view>

#include "engine/fuzzy_rules.hpp"

namespace psplab {

/// The `paper` preset: the paper's constants, the gains psplab first shipped (k1, k2, D1, φ, η_ξ,
/// which the paper does not give) and every robust modification off. Pinned here, so that it stays the
/// paper's controller whatever the defaults become.
inline constexpr std::array<ParamSetting, 19> kDgfncPaperSettings{{{"k1", 40},
                                                                   {"k2", 400},
                                                                   {"D1", 0.01},
                                                                   {"phi", 2.0},
                                                                   {"boundary_layer", 1},
                                                                   {"eta_xi", 0.5},
                                                                   {"eta_m", 0.015},
                                                                   {"sigma_c", 2},
                                                                   {"gamma_th", 0.1},
                                                                   {"e_th", 1e-5},
                                                                   {"c_th", 0.02},
                                                                   {"t_max", 0.9e-3},
                                                                   {"r_max", 25},
                                                                   {"h", 1},
                                                                   {"xi_max", 0},
                                                                   {"centre_max", 0},
                                                                   {"e_leakage", 0},
                                                                   {"dead_zone", 0},
                                                                   {"anti_windup", 0}}};

class Dgfnc final : public FuzzyNeuralController {
 public:
  /// Parameters: k1, k2, D1, phi, boundary_layer, eta_xi, eta_m, sigma_c, gamma_th, e_th, c_th,
  /// t_max, r_max, h, torque_max, and the robust adaptation xi_max, centre_max, e_leakage, dead_zone,
  /// anti_windup.
  Dgfnc();
  std::string_view kind() const override { return "dgfnc"; }
  std::unique_ptr<JointController> clone() const override;

 private:
  void learn_structure(const JointSignals& in, const ControlOutput& out, double max_firing) override;
};

}  // namespace psplab
