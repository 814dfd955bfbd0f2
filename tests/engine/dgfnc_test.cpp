// DGFNC: growth factors of eq. 13–17, new rules, adaptation gradients (finite differences and a
// one-motor plant), R_max, warm start, point tracking, no pruning, supervisor and h.
#include "engine/dgfnc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "tests/engine/controller_testing.hpp"

namespace psplab {
namespace {

using test_support::expect_bit_identical;
using test_support::hold_point;
using test_support::JointPlant;
using test_support::varied_signals;

constexpr double kPeriod = 1e-3;

// Inputs z = (e, ė) with the plant at rest at Θ = 0.
JointSignals at(double error, double error_rate, double loop_time = 0) {
  return {.angle_ref = error, .rate_ref = error_rate, .period = kPeriod, .loop_time = loop_time};
}

FuzzyRule rule_at(double centre_e, double centre_rate, double weight = 0, double width = 2) {
  return {.centre = {centre_e, centre_rate}, .width = {width, width}, .weight = weight};
}

// Rules so far from any input used here that they never fire (Γ underflows to 0).
FuzzyRule silent_rule(int k) { return rule_at(100.0 + k, 1e3); }

// Number of rules after one update of a fresh DGFNC with `rules` loaded.
std::size_t rules_after(const JointSignals& in, std::vector<FuzzyRule> rules = {}, double r_max = 25) {
  Dgfnc dgfnc;
  dgfnc.set_param("r_max", r_max);
  dgfnc.load_rules({.rules = std::move(rules)});
  dgfnc.update(in);
  return dgfnc.rules().size();
}

TEST(DgfncGrowth, NewRuleSitsAtZWithSigmaCAndZeroWeight) {
  Dgfnc dgfnc;
  dgfnc.set_param("sigma_c", 0.7);
  dgfnc.update(at(0.01, -0.3));
  ASSERT_EQ(dgfnc.rules().size(), 1U);
  const FuzzyRule& rule = dgfnc.rules()[0];
  EXPECT_EQ(rule.centre, (std::array<double, 2>{0.01, -0.3}));
  EXPECT_EQ(rule.width, (std::array<double, 2>{0.7, 0.7}));
  EXPECT_EQ(rule.weight, 0);
  EXPECT_EQ(rule.firing, 1);
  ASSERT_EQ(dgfnc.events().size(), 1U);
  EXPECT_EQ(dgfnc.events()[0].kind, ControllerEventKind::rule_added);
  EXPECT_EQ(dgfnc.events()[0].rule, 0);
}

TEST(DgfncGrowth, ErrorFactorSwitchesAtEThTimesCTh) {
  // R = 0, loop_time = 0, no rules: C_R = C_t = C_Γ = 1, so C_add = |e|/E_th against C_th.
  const double threshold = 1e-5 * 0.02;
  EXPECT_EQ(rules_after(at(0.9 * threshold, 0)), 0U);
  EXPECT_EQ(rules_after(at(1.1 * threshold, 0)), 1U);
  EXPECT_EQ(rules_after(at(-1.1 * threshold, 0)), 1U);
  EXPECT_EQ(rules_after(at(0, 5.0)), 0U) << "C_e depends on e only";
}

TEST(DgfncGrowth, RuleCountFactorBlocksAtRMax) {
  const JointSignals big_error = at(0.01, 0);
  EXPECT_EQ(rules_after(big_error, {silent_rule(0), silent_rule(1)}, 3), 3U);
  EXPECT_EQ(rules_after(big_error, {silent_rule(0), silent_rule(1), silent_rule(2)}, 3), 3U);
  // C_R scales C_add: at R/R_max = 1/2 growth needs C_e > 2·C_th.
  const double error_for = 1e-5 * 0.02;  // C_e = C_th at this |e|
  EXPECT_EQ(rules_after(at(1.9 * error_for, 0), {silent_rule(0)}, 2), 1U) << "C_add = 0.95 C_th";
  EXPECT_EQ(rules_after(at(2.1 * error_for, 0), {silent_rule(0)}, 2), 2U) << "C_add = 1.05 C_th";
}

TEST(DgfncGrowth, LoopTimeFactorBlocksAtTMax) {
  const double t_max = 0.9e-3;
  EXPECT_EQ(rules_after(at(0.01, 0, 0.99 * t_max)), 1U);
  EXPECT_EQ(rules_after(at(0.01, 0, t_max)), 0U) << "C_t = 0";
  EXPECT_EQ(rules_after(at(0.01, 0, 1.5 * t_max)), 0U) << "C_t < 0";
  // C_e = 2·C_th: growth needs C_t > 1/2.
  const double error = 2 * 1e-5 * 0.02;
  EXPECT_EQ(rules_after(at(error, 0, 0.45 * t_max)), 1U);
  EXPECT_EQ(rules_after(at(error, 0, 0.55 * t_max)), 0U);
}

TEST(DgfncGrowth, FiringFactorBlocksWhereRulesCover) {
  // One rule offset in ė by d from z fires Γ = exp(−d²/σ²); choose Γ just above / below Γ_th.
  const auto offset_for = [](double firing) { return 2.0 * std::sqrt(-std::log(firing)); };
  const JointSignals in = at(0.01, 0.5);
  EXPECT_EQ(rules_after(in, {rule_at(0.01, 0.5 + offset_for(0.105))}), 1U) << "Γ_max = 0.105 >= Γ_th";
  EXPECT_EQ(rules_after(in, {rule_at(0.01, 0.5 + offset_for(0.095))}), 2U) << "Γ_max = 0.095 < Γ_th";
}

TEST(DgfncGrowth, NeverExceedsRMax) {
  Dgfnc dgfnc;
  dgfnc.set_param("r_max", 5);
  int added = 0;
  for (int i = 0; i < 3000; ++i) {
    const double phase = 0.37 * i;
    dgfnc.update(at(0.2 * std::sin(phase), 40 * std::cos(1.7 * phase)));
    for (const ControllerEvent& event : dgfnc.events()) added += event.kind == ControllerEventKind::rule_added;
    ASSERT_LE(dgfnc.rules().size(), 5U) << "step " << i;
  }
  EXPECT_EQ(dgfnc.rules().size(), 5U);
  EXPECT_EQ(added, 5);
}

TEST(DgfncGrowth, RMaxCannotDropBelowTheRuleCount) {
  Dgfnc dgfnc;
  dgfnc.load_rules({.rules = {silent_rule(0), silent_rule(1), silent_rule(2)}});
  try {
    dgfnc.set_param("r_max", 2);
    FAIL() << "r_max below R accepted";
  } catch (const ParamError& error) {
    EXPECT_EQ(error.field(), "r_max");
    EXPECT_NE(std::string(error.what()).find(">= 3"), std::string::npos) << error.what();
  }
  dgfnc.set_param("r_max", 3);
  EXPECT_EQ(dgfnc.param("r_max"), 3);
}

// Three rules around z = (0.05, 0.4) with different widths and weights of both signs.
const std::vector<FuzzyRule> kProbeRules{
    {.centre = {0.01, 0.2}, .width = {2.0, 2.0}, .weight = 0.004},
    {.centre = {-0.5, 1.5}, .width = {0.8, 3.0}, .weight = -0.002},
    {.centre = {0.3, -1.0}, .width = {1.5, 2.5}, .weight = 0.01},
};
const JointSignals kProbeInput = at(0.05, 0.4);

// u_fnn at kProbeInput for a rule set, without adaptation or growth.
double fnn_output(const std::vector<FuzzyRule>& rules) {
  Dgfnc dgfnc;
  dgfnc.set_param("eta_xi", 0);
  dgfnc.set_param("eta_m", 0);
  dgfnc.load_rules({.rules = rules});
  return dgfnc.update(kProbeInput).u_fnn;
}

// Central finite difference of u_fnn with respect to one number of one rule.
double fnn_derivative(std::size_t k, double FuzzyRule::*member) {
  constexpr double kStep = 1e-6;
  std::vector<FuzzyRule> plus = kProbeRules;
  std::vector<FuzzyRule> minus = kProbeRules;
  plus[k].*member += kStep;
  minus[k].*member -= kStep;
  return (fnn_output(plus) - fnn_output(minus)) / (2 * kStep);
}
double fnn_centre_derivative(std::size_t k, std::size_t i) {
  constexpr double kStep = 1e-6;
  std::vector<FuzzyRule> plus = kProbeRules;
  std::vector<FuzzyRule> minus = kProbeRules;
  plus[k].centre[i] += kStep;
  minus[k].centre[i] -= kStep;
  return (fnn_output(plus) - fnn_output(minus)) / (2 * kStep);
}

TEST(DgfncAdaptation, GradientsMatchFiniteDifferences) {
  Dgfnc dgfnc;
  dgfnc.set_param("eta_xi", 0);
  dgfnc.set_param("eta_m", 0);
  dgfnc.load_rules({.rules = kProbeRules});
  dgfnc.update(kProbeInput);
  const std::array<double, 2> z{kProbeInput.angle_ref, kProbeInput.rate_ref};
  for (std::size_t k = 0; k < kProbeRules.size(); ++k) {
    const FuzzyRule& rule = kProbeRules[k];
    const double firing = dgfnc.rules()[k].firing;
    EXPECT_NEAR(fnn_derivative(k, &FuzzyRule::weight), firing, 1e-8) << "rule " << k;
    for (std::size_t i = 0; i < 2; ++i) {
      const double analytic = rule.weight * firing * 2 * (z[i] - rule.centre[i]) / (rule.width[i] * rule.width[i]);
      EXPECT_NEAR(fnn_centre_derivative(k, i), analytic, 1e-9) << "rule " << k << " input " << i;
    }
  }
}

TEST(DgfncAdaptation, StepIsPeriodTimesEtaTimesSTimesGradient) {
  Dgfnc dgfnc;
  dgfnc.set_param("eta_xi", 10);
  dgfnc.set_param("eta_m", 20);
  dgfnc.load_rules({.rules = kProbeRules});
  const double s = dgfnc.update(kProbeInput).s;
  ASSERT_GT(std::abs(s), 1.0);
  for (std::size_t k = 0; k < kProbeRules.size(); ++k) {
    const FuzzyRule& before = kProbeRules[k];
    const FuzzyRule& after = dgfnc.rules()[k];
    const double weight_step = kPeriod * 10 * s * fnn_derivative(k, &FuzzyRule::weight);
    EXPECT_NEAR(after.weight - before.weight, weight_step, 1e-7 * std::abs(weight_step)) << "rule " << k;
    for (std::size_t i = 0; i < 2; ++i) {
      const double centre_step = kPeriod * 20 * s * fnn_centre_derivative(k, i);
      EXPECT_NEAR(after.centre[i] - before.centre[i], centre_step, 1e-6 * std::abs(centre_step))
          << "rule " << k << " input " << i;
    }
    EXPECT_EQ(after.width, before.width) << "σ is not adapted";
  }
}

// s² at the third step of a closed loop on the one-motor plant, which is the first step whose s
// feels the adaptation of the first step (through the second step's torque).
double third_surface_squared(JointController& controller, double angle_ref) {
  JointPlant plant;
  for (int step = 0; step < 2; ++step) plant.step(controller.update(plant.signals(angle_ref, kPeriod)).torque, kPeriod);
  const double s = controller.update(plant.signals(angle_ref, kPeriod)).s;
  return s * s;
}

TEST(DgfncAdaptation, OneStepOfAdaptationLowersTheNextSurface) {
  // One rule holding the plant's gravity load, near z; only ξ or only m adapts.
  for (const double angle_ref : {0.01, -0.01}) {
    for (const std::string_view adapted : {"eta_xi", "eta_m"}) {
      SCOPED_TRACE(std::string(adapted) + " with Θ_ref = " + std::to_string(angle_ref));
      Dgfnc learning;  // the paper's law, without projection
      for (const auto& [name, value] : preset_values("dgfnc", "paper")) learning.set_param(name, value);
      learning.set_param("eta_xi", 0);
      learning.set_param("eta_m", 0);
      learning.set_param(adapted, 1.0);
      learning.load_rules({.rules = {rule_at(angle_ref + 0.5, 0.8, JointPlant::kGravityTorque)}});
      const auto frozen = learning.clone();
      frozen->set_param(adapted, 0);
      EXPECT_LT(third_surface_squared(learning, angle_ref), third_surface_squared(*frozen, angle_ref));
    }
  }
}

TEST(DgfncWarmStart, ExportLoadRoundTripsBitExact) {
  Dgfnc trained;
  JointPlant plant;
  for (int step = 0; step < 1500; ++step) plant.step(trained.update(plant.signals(0.1, kPeriod)).torque, kPeriod);
  const RuleSet saved = trained.export_rules();
  ASSERT_FALSE(saved.rules.empty());
  ASSERT_NE(saved.integral, 0);
  Dgfnc restored;
  restored.load_rules(saved);
  for (int i = 0; i < 2000; ++i) {
    expect_bit_identical(trained.update(varied_signals(i)), restored.update(varied_signals(i)));
    ASSERT_FALSE(::testing::Test::HasFailure()) << "step " << i;
  }
  const RuleSet a = trained.export_rules();
  const RuleSet b = restored.export_rules();
  ASSERT_EQ(a.rules.size(), b.rules.size());
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.integral), std::bit_cast<std::uint64_t>(b.integral));
  for (std::size_t k = 0; k < a.rules.size(); ++k) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.rules[k].weight), std::bit_cast<std::uint64_t>(b.rules[k].weight));
    EXPECT_EQ(a.rules[k].centre, b.rules[k].centre);
  }
}

TEST(DgfncWarmStart, ResetReturnsToTheLoadedSet) {
  const RuleSet loaded{.rules = kProbeRules, .integral = -0.02};
  Dgfnc dgfnc;
  dgfnc.load_rules(loaded);
  for (int i = 0; i < 1000; ++i) dgfnc.update(varied_signals(i));
  ASSERT_NE(dgfnc.rules()[0].weight, loaded.rules[0].weight);
  dgfnc.reset();
  const RuleSet after = dgfnc.export_rules();
  EXPECT_EQ(after.integral, loaded.integral);
  ASSERT_EQ(after.rules.size(), loaded.rules.size());
  for (std::size_t k = 0; k < loaded.rules.size(); ++k) {
    EXPECT_EQ(after.rules[k].centre, loaded.rules[k].centre);
    EXPECT_EQ(after.rules[k].width, loaded.rules[k].width);
    EXPECT_EQ(after.rules[k].weight, loaded.rules[k].weight);
  }
}

TEST(DgfncWarmStart, InvalidSetsAreRefusedAndChangeNothing) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::string field;
    RuleSet set;
  };
  const auto one = [](FuzzyRule rule) { return RuleSet{.rules = {rule}}; };
  FuzzyRule valid = rule_at(0, 0, 0.01);
  std::vector<Case> cases{
      {"rules", RuleSet{.rules = std::vector<FuzzyRule>(26, valid)}},
      {"rules[0].centre", one({.centre = {nan, 0}, .width = {1, 1}})},
      {"rules[0].width", one({.centre = {0, 0}, .width = {1, 0}})},
      {"rules[0].width", one({.centre = {0, 0}, .width = {-1, 1}})},
      {"rules[0].width", one({.centre = {0, 0}, .width = {inf, 1}})},
      {"rules[0].weight", one({.centre = {0, 0}, .width = {1, 1}, .weight = inf})},
      {"rules[0].firing", one({.centre = {0, 0}, .width = {1, 1}, .firing = 1.5})},
      {"rules[0].significance", one({.centre = {0, 0}, .width = {1, 1}, .significance = 0})},
      {"integral", RuleSet{.rules = {valid}, .integral = nan}},
  };
  FuzzyRule bad_second = valid;
  bad_second.centre[1] = inf;
  cases.push_back({"rules[1].centre", RuleSet{.rules = {valid, bad_second}}});
  Dgfnc dgfnc;
  dgfnc.load_rules({.rules = kProbeRules, .integral = 0.5});
  for (const Case& bad : cases) {
    try {
      dgfnc.load_rules(bad.set);
      ADD_FAILURE() << bad.field << " accepted";
    } catch (const ParamError& error) {
      EXPECT_EQ(error.field(), bad.field) << error.what();
    }
    EXPECT_EQ(dgfnc.rules().size(), kProbeRules.size());
    EXPECT_EQ(dgfnc.export_rules().integral, 0.5);
  }
  dgfnc.reset();
  EXPECT_EQ(dgfnc.rules().size(), kProbeRules.size()) << "a refused set became the reset state";
}

TEST(DgfncTracking, HoldsAPointAgainstGravity) {
  Dgfnc dgfnc;
  const auto result = hold_point(dgfnc, 0.1, 3.0);
  EXPECT_LT(result.late_max_error, 1e-6) << "rad over the last second";
  EXPECT_LT(result.max_error, 0.2) << "initial sag and step";
  EXPECT_GE(dgfnc.rules().size(), 1U);
}

TEST(DgfncStructure, NeverPrunesARuleThatStopsFiring) {
  Dgfnc dgfnc;
  dgfnc.load_rules({.rules = {rule_at(0, 0), rule_at(0, 50)}});
  for (int i = 0; i < 5000; ++i) {
    dgfnc.update(at(1e-3 * std::sin(0.01 * i), 0));
    for (const ControllerEvent& event : dgfnc.events()) ASSERT_NE(event.kind, ControllerEventKind::rule_pruned);
  }
  EXPECT_EQ(dgfnc.rules().size(), 2U);
  std::size_t count = 0;
  for (int i = 0; i < 5000; ++i) {
    dgfnc.update(varied_signals(i));
    ASSERT_GE(dgfnc.rules().size(), count) << "R went down at step " << i;
    count = dgfnc.rules().size();
  }
}

TEST(DgfncSupervisor, BoundaryLayerAndSign) {
  Dgfnc dgfnc;
  dgfnc.set_param("c_th", 1e9);  // no growth: only the supervisor acts
  const double d1 = dgfnc.param("D1"), phi = dgfnc.param("phi");
  const ControlOutput linear = dgfnc.update(at(0, 0.5));
  ASSERT_LT(std::abs(linear.s), phi);
  EXPECT_DOUBLE_EQ(linear.u_smc, d1 * linear.s / phi);
  EXPECT_EQ(linear.u_fnn, 0);
  EXPECT_EQ(linear.torque, linear.u_smc);
  EXPECT_DOUBLE_EQ(dgfnc.update(at(0, 2 * phi)).u_smc, d1) << "|s| > φ";
  dgfnc.set_param("boundary_layer", 0);
  EXPECT_EQ(dgfnc.update(at(0, 0.01)).u_smc, d1);
  EXPECT_EQ(dgfnc.update(at(0, -0.5)).u_smc, -d1);
}

TEST(DgfncOutput, InputGainHScalesBothParts) {
  Dgfnc unit_gain;
  unit_gain.load_rules({.rules = kProbeRules});
  const auto double_gain = unit_gain.clone();
  double_gain->set_param("h", 2);
  const ControlOutput a = unit_gain.update(kProbeInput);
  const ControlOutput b = double_gain->update(kProbeInput);
  EXPECT_DOUBLE_EQ(b.u_fnn, a.u_fnn / 2);
  EXPECT_DOUBLE_EQ(b.u_smc, a.u_smc / 2);
  EXPECT_DOUBLE_EQ(b.torque, a.torque / 2);
}

}  // namespace
}  // namespace psplab
