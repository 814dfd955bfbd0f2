// The robust adaptation of the shared fuzzy-neural law (engine/fuzzy_rules.hpp): each modification
// against its formula, starting from the paper preset (every modification off), and anti-windup of
// the integral and the weights while the command is clipped.
#include "engine/fuzzy_rules.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/dgfnc.hpp"

namespace psplab {
namespace {

constexpr double kPeriod = 1e-3;

JointSignals at(double error, double error_rate) {
  return {.angle_ref = error, .rate_ref = error_rate, .period = kPeriod};
}

/// A DGFNC with one rule at the origin of weight `weight`, the paper's law, no growth.
Dgfnc one_rule(double weight, double width = 2) {
  Dgfnc dgfnc;
  for (const auto& [name, value] : preset_values("dgfnc", "paper")) dgfnc.set_param(name, value);
  dgfnc.set_param("r_max", 1);
  dgfnc.load_rules({.rules = {{.centre = {0, 0}, .width = {width, width}, .weight = weight}}});
  return dgfnc;
}

TEST(RobustAdaptation, WeightProjectionKeepsEveryWeightInBounds) {
  Dgfnc dgfnc = one_rule(0.018);
  dgfnc.set_param("eta_xi", 100);
  dgfnc.set_param("xi_max", 0.02);
  for (int i = 0; i < 50; ++i) dgfnc.update(at(0.5, 1.0));  // s > 0 drives ξ up
  EXPECT_EQ(dgfnc.rules()[0].weight, 0.02);
  for (int i = 0; i < 200; ++i) dgfnc.update(at(-0.5, -1.0));
  EXPECT_EQ(dgfnc.rules()[0].weight, -0.02);
}

TEST(RobustAdaptation, CentreProjectionKeepsCentresWithinBoundWidths) {
  Dgfnc dgfnc = one_rule(0.01, 0.5);
  dgfnc.set_param("eta_m", 1e3);
  dgfnc.set_param("centre_max", 0.2);  // |m_i| ≤ 0.1
  for (int i = 0; i < 200; ++i) dgfnc.update(at(0.3, 0.3));
  for (const double m : dgfnc.rules()[0].centre) {
    EXPECT_LE(std::abs(m), 0.1 + 1e-15);
  }
  EXPECT_GT(std::abs(dgfnc.rules()[0].centre[0]), 0.09) << "the centres did move up to the bound";
}

TEST(RobustAdaptation, ELeakageAddsMinusEtaGammaNuAbsSXi) {
  const double weight = 0.02, nu = 30;
  Dgfnc plain = one_rule(weight), leaky = one_rule(weight);
  leaky.set_param("e_leakage", nu);
  for (const JointSignals& in : {at(0.1, -5.0), at(-0.2, 1.0)}) {
    Dgfnc a = plain, b = leaky;
    const ControlOutput out = a.update(in);
    b.update(in);
    const double firing = a.rules()[0].firing;
    const double leak = kPeriod * a.param("eta_xi") * firing * nu * std::abs(out.s) * weight;
    EXPECT_NEAR(a.rules()[0].weight - b.rules()[0].weight, leak, 1e-15);
    EXPECT_GT(leak, 0);
  }
}

TEST(RobustAdaptation, DeadZoneFreezesWeightsAndCentresInsideOnly) {
  Dgfnc dgfnc = one_rule(0.01);
  dgfnc.set_param("dead_zone", 0.5);
  const ControlOutput inside = dgfnc.update(at(0.001, 0.2));
  ASSERT_LE(std::abs(inside.s), 0.5);
  EXPECT_EQ(dgfnc.rules()[0].weight, 0.01);
  EXPECT_EQ(dgfnc.rules()[0].centre[0], 0.0);
  const ControlOutput outside = dgfnc.update(at(0.05, 1.0));
  ASSERT_GT(std::abs(outside.s), 0.5);
  EXPECT_GT(dgfnc.rules()[0].weight, 0.01);
}

TEST(RobustAdaptation, AntiWindupHoldsIntegralAndWeightsInTheClippingDirection) {
  Dgfnc free_running = one_rule(0.01), held = one_rule(0.01);
  for (Dgfnc* d : {&free_running, &held}) d->set_param("torque_max", 0.001);
  held.set_param("anti_windup", 1);
  for (int i = 0; i < 10; ++i) {  // behind the reference: s > 0, command clipped at +torque_max
    free_running.update(at(0.1, 1.0));
    held.update(at(0.1, 1.0));
  }
  ASSERT_EQ(held.last_clip(), 1);
  EXPECT_NEAR(held.export_rules().integral, 0.1 * kPeriod, 1e-15) << "only the first, unclipped step integrates";
  EXPECT_NEAR(free_running.export_rules().integral, 10 * 0.1 * kPeriod, 1e-15);
  EXPECT_LT(held.rules()[0].weight, free_running.rules()[0].weight);
  const double weight = held.rules()[0].weight;
  held.update(at(-0.1, -1.0));  // back out of the clip: both move again
  EXPECT_NEAR(held.export_rules().integral, 0.0, 1e-15);
  EXPECT_LT(held.rules()[0].weight, weight);
}

// The rule base's state (a checkpoint): the warm-start set stays apart from the learned rules.
TEST(FuzzyRuleState, KeepsTheWarmStartSetApartFromTheLearnedRules) {
  Dgfnc learner = one_rule(0.01);
  learner.set_param("r_max", 25);
  const RuleSet warm = learner.export_rules();
  for (int i = 0; i < 50; ++i) learner.update(at(0.01 * std::sin(0.3 * i), 10.0 * std::cos(0.7 * i)));
  ASSERT_GT(learner.rules().size(), warm.rules.size()) << "the inputs should grow rules";
  const ControllerState state = learner.state();
  EXPECT_EQ(state.initial, warm);
  EXPECT_EQ(state.learned, learner.export_rules());
  const auto rebuilt = make_controller(state);
  rebuilt->reset();
  EXPECT_EQ(rebuilt->export_rules(), warm);
}

TEST(FuzzyRuleState, RulesBeyondTheStatesRMaxAreRefused) {
  Dgfnc learner = one_rule(0.01);
  learner.set_param("r_max", 25);
  for (int i = 0; i < 50; ++i) learner.update(at(0.01 * std::sin(0.3 * i), 10.0 * std::cos(0.7 * i)));
  ControllerState state = learner.state();
  for (auto& [name, value] : state.params)
    if (name == "r_max") value = 1;
  try {
    make_controller(state);
    FAIL() << "accepted " << state.learned.rules.size() << " rules with r_max = 1";
  } catch (const ParamError& error) {
    EXPECT_EQ(error.field(), "learned.rules");
  }
}

}  // namespace
}  // namespace psplab
