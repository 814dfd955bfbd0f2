// SOFNN baseline: significance decay and reset, pruning (the rule count goes down, indices of
// the events), growth conditions, r_max against the warm-start set, and a point hold.
#include "engine/sofnn.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/engine/controller_testing.hpp"

namespace psplab {
namespace {

constexpr double kPeriod = 1e-3;

JointSignals at(double error, double error_rate) {
  return {.angle_ref = error, .rate_ref = error_rate, .period = kPeriod};
}

FuzzyRule rule_at(double centre_e, double centre_rate) {
  return {.centre = {centre_e, centre_rate}, .width = {2, 2}, .weight = 0.001};
}

// Steps after which a rule that never fires is deleted: first n with exp(−τ_p·n) < I_th.
const int kStepsToPrune = static_cast<int>(std::ceil(std::log(1 / 0.1) / 0.005));

TEST(SofnnPruning, DeletesARuleThatStopsFiring) {
  Sofnn sofnn;
  sofnn.load_rules({.rules = {rule_at(0, 0), rule_at(0, 50)}});  // the second never fires near z = 0
  for (int step = 1; step < kStepsToPrune; ++step) {
    sofnn.update(at(1e-3, 0));
    ASSERT_EQ(sofnn.rules().size(), 2U) << "step " << step;
  }
  EXPECT_NEAR(sofnn.rules()[1].significance, std::exp(-0.005 * (kStepsToPrune - 1)), 1e-12);
  EXPECT_EQ(sofnn.rules()[0].significance, 1) << "a firing rule keeps I = 1";
  sofnn.update(at(1e-3, 0));
  ASSERT_EQ(sofnn.rules().size(), 1U) << "the count goes down";
  EXPECT_NEAR(sofnn.rules()[0].centre[1], 0, 1e-6) << "the firing rule is kept";
  ASSERT_EQ(sofnn.events().size(), 1U);
  EXPECT_EQ(sofnn.events()[0].kind, ControllerEventKind::rule_pruned);
  EXPECT_EQ(sofnn.events()[0].rule, 1);
}

TEST(SofnnPruning, SignificanceResetsWhenTheRuleFiresAgain) {
  Sofnn sofnn;
  sofnn.load_rules({.rules = {rule_at(0, 0), rule_at(0, 5)}});
  for (int step = 0; step < 300; ++step) sofnn.update(at(1e-3, 0));
  EXPECT_LT(sofnn.rules()[1].significance, 0.3);
  sofnn.update(at(1e-3, 4.5));  // Γ_2 = exp(−0.25/4) ≥ Γ_prune
  EXPECT_EQ(sofnn.rules()[1].significance, 1);
}

TEST(SofnnPruning, EventsNameIndicesBeforeTheStep) {
  Sofnn sofnn;
  sofnn.set_param("tau_p", 10);  // one weak step is enough: exp(−10) < I_th
  sofnn.load_rules({.rules = {rule_at(0, 0), rule_at(0, 60), rule_at(0, 0.5), rule_at(0, -60)}});
  sofnn.update(at(1e-3, 0));
  ASSERT_EQ(sofnn.rules().size(), 2U);
  EXPECT_NEAR(sofnn.rules()[1].centre[1], 0.5, 1e-6) << "survivors keep their order";
  ASSERT_EQ(sofnn.events().size(), 2U);
  EXPECT_EQ(sofnn.events()[0].rule, 1);
  EXPECT_EQ(sofnn.events()[1].rule, 3);
}

TEST(SofnnGrowth, GrowsWhereNoRuleFiresAboveEThAndBelowRMax) {
  const auto rules_after = [](const JointSignals& in, std::vector<FuzzyRule> rules, double r_max) {
    Sofnn sofnn;
    sofnn.set_param("r_max", r_max);
    sofnn.load_rules({.rules = std::move(rules)});
    sofnn.update(in);
    return sofnn.rules().size();
  };
  EXPECT_EQ(rules_after(at(2e-5, 0), {}, 25), 1U);
  EXPECT_EQ(rules_after(at(0.5e-5, 0), {}, 25), 0U) << "|e| <= e_th";
  EXPECT_EQ(rules_after(at(0.01, 0), {rule_at(0.01, 3.0)}, 25), 1U) << "Γ = 0.105 >= Γ_th";
  EXPECT_EQ(rules_after(at(0.01, 0), {rule_at(0.01, 3.1)}, 25), 2U) << "Γ = 0.090 < Γ_th";
  EXPECT_EQ(rules_after(at(0.01, 0), {rule_at(0.01, 3.1)}, 1), 1U) << "R = R_max";
}

TEST(SofnnGrowth, NewRuleStartsFullySignificant) {
  Sofnn sofnn;
  sofnn.update(at(0.01, -0.2));
  ASSERT_EQ(sofnn.rules().size(), 1U);
  const FuzzyRule& rule = sofnn.rules()[0];
  EXPECT_EQ(rule.centre, (std::array<double, 2>{0.01, -0.2}));
  EXPECT_EQ(rule.width, (std::array<double, 2>{2, 2}));
  EXPECT_EQ(rule.weight, 0);
  EXPECT_EQ(rule.significance, 1);
  EXPECT_EQ(sofnn.events()[0].kind, ControllerEventKind::rule_added);
}

TEST(SofnnGrowth, RMaxCannotDropBelowTheWarmStartSet) {
  Sofnn sofnn;
  sofnn.set_param("tau_p", 10);
  sofnn.load_rules({.rules = {rule_at(0, 0), rule_at(0, 60), rule_at(0, -60)}});
  sofnn.update(at(1e-3, 0));
  ASSERT_EQ(sofnn.rules().size(), 1U);
  EXPECT_THROW(sofnn.set_param("r_max", 2), ParamError) << "reset() would bring back 3 rules";
  sofnn.reset();
  EXPECT_EQ(sofnn.rules().size(), 3U);
}

TEST(SofnnTracking, HoldsAPointAgainstGravity) {
  Sofnn sofnn;
  const auto result = test_support::hold_point(sofnn, 0.1, 3.0);
  EXPECT_LT(result.late_max_error, 1e-6) << "rad over the last second";
  EXPECT_LT(result.max_error, 0.2);
}

}  // namespace
}  // namespace psplab
