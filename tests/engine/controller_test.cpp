// The common interface: factory, parameter tables and validation, saturation, events,
// determinism and cloning, for every kind.
#include "engine/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>

#include "tests/engine/controller_testing.hpp"

namespace psplab {
namespace {

using test_support::expect_bit_identical;
using test_support::varied_signals;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The ParamError thrown by set_param(name, value).
ParamError set_param_error(JointController& controller, std::string_view name, double value) {
  try {
    controller.set_param(name, value);
  } catch (const ParamError& error) {
    return error;
  }
  ADD_FAILURE() << controller.kind() << "." << name << " accepted " << value;
  return ParamError("", "");
}

class ControllerKind : public ::testing::TestWithParam<std::string_view> {
 protected:
  std::unique_ptr<JointController> controller_ = make_controller(GetParam());
};

INSTANTIATE_TEST_SUITE_P(Controller, ControllerKind, ::testing::ValuesIn(controller_kinds()),
                         [](const ::testing::TestParamInfo<std::string_view>& kind) {
                           return std::string(kind.param);
                         });

TEST(ControllerFactory, MakesEveryListedKindAndNoOther) {
  const std::vector<std::string_view> kinds(controller_kinds().begin(), controller_kinds().end());
  EXPECT_EQ(kinds, (std::vector<std::string_view>{"dgfnc", "pid", "smc", "sofnn"}));
  for (const std::string_view kind : kinds) EXPECT_EQ(make_controller(kind)->kind(), kind);
  try {
    make_controller("lqr");
    FAIL() << "unknown kind accepted";
  } catch (const ParamError& error) {
    EXPECT_EQ(error.field(), "kind");
    EXPECT_TRUE(contains(error.what(), "'lqr'")) << error.what();
    EXPECT_TRUE(contains(error.what(), "dgfnc, pid, smc, sofnn")) << error.what();
  }
}

TEST_P(ControllerKind, EverySpecIsDocumentedAndStartsAtItsDefault) {
  std::set<std::string_view> names;
  for (const ParamSpec& spec : controller_->param_specs()) {
    SCOPED_TRACE(std::string(spec.name));
    EXPECT_TRUE(names.insert(spec.name).second) << "duplicate name";
    EXPECT_FALSE(spec.unit.empty());
    EXPECT_FALSE(spec.meaning.empty());
    EXPECT_LT(spec.min, spec.max);
    EXPECT_TRUE(spec.min_exclusive ? spec.default_value > spec.min : spec.default_value >= spec.min);
    EXPECT_TRUE(spec.max_exclusive ? spec.default_value < spec.max : spec.default_value <= spec.max);
    if (spec.integer) {
      EXPECT_EQ(std::trunc(spec.default_value), spec.default_value);
    }
    EXPECT_EQ(controller_->param(spec.name), spec.default_value);
  }
  EXPECT_TRUE(names.contains("torque_max"));
  EXPECT_EQ(controller_->param("torque_max"), 0.5);
}

TEST_P(ControllerKind, SetParamStoresValuesInRange) {
  for (const ParamSpec& spec : controller_->param_specs()) {
    const double inside = spec.integer ? spec.max : 0.5 * (spec.min + spec.max);
    controller_->set_param(spec.name, inside);
    EXPECT_EQ(controller_->param(spec.name), inside) << spec.name;
  }
}

TEST_P(ControllerKind, SetParamRejectsBadValuesNamingFieldAndLimit) {
  for (const ParamSpec& spec : controller_->param_specs()) {
    SCOPED_TRACE(std::string(spec.name));
    const std::string name(spec.name);
    const double before = controller_->param(spec.name);
    const double span = spec.max - spec.min;
    for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity(), spec.max + span, spec.min - span}) {
      const ParamError error = set_param_error(*controller_, spec.name, bad);
      EXPECT_EQ(error.field(), name);
      EXPECT_TRUE(contains(error.what(), name + ": must be")) << error.what();
      EXPECT_TRUE(contains(error.what(), ", got ")) << error.what();
    }
    if (spec.min_exclusive) {
      const ParamError error = set_param_error(*controller_, spec.name, spec.min);
      EXPECT_TRUE(contains(error.what(), "(")) << error.what();
    }
    EXPECT_EQ(controller_->param(spec.name), before) << "a refused value was stored";
  }
}

TEST(ControllerParams, MessageStatesTheRange) {
  const auto dgfnc = make_controller("dgfnc");
  EXPECT_STREQ(set_param_error(*dgfnc, "k1", 0).what(), "k1: must be a number in (0, 10000], got 0");
  EXPECT_STREQ(set_param_error(*dgfnc, "gamma_th", 1.5).what(), "gamma_th: must be a number in [0, 1], got 1.5");
  EXPECT_STREQ(set_param_error(*dgfnc, "r_max", 2.5).what(), "r_max: must be an integer in [1, 200], got 2.5");
  EXPECT_STREQ(set_param_error(*make_controller("sofnn"), "i_th", 1).what(), "i_th: must be a number in (0, 1), got 1");
}

TEST_P(ControllerKind, IntegerParamsRejectFractions) {
  for (const ParamSpec& spec : controller_->param_specs()) {
    if (!spec.integer) continue;
    const ParamError error = set_param_error(*controller_, spec.name, spec.min + 0.5);
    EXPECT_EQ(error.field(), spec.name);
    EXPECT_TRUE(contains(error.what(), "integer")) << error.what();
    controller_->set_param(spec.name, spec.min + 1);
    EXPECT_EQ(controller_->param(spec.name), spec.min + 1);
  }
}

TEST_P(ControllerKind, UnknownParamIsRefusedByName) {
  const std::string expected = "gain: unknown parameter for controller '" + std::string(GetParam()) + "'";
  try {
    controller_->param("gain");
    FAIL() << "param() of an unknown name returned";
  } catch (const ParamError& error) {
    EXPECT_EQ(error.field(), "gain");
    EXPECT_EQ(error.what(), expected);
    EXPECT_EQ("gain: " + error.reason(), expected) << "a FieldError: field and reason";
  }
  EXPECT_EQ(set_param_error(*controller_, "gain", 1).what(), expected);
}

TEST(ControllerParams, EachKindHasItsOwnTable) {
  const auto names = [](std::string_view kind) {
    std::vector<std::string_view> result;
    for (const ParamSpec& spec : make_controller(kind)->param_specs()) result.push_back(spec.name);
    return result;
  };
  using Names = std::vector<std::string_view>;
  EXPECT_EQ(names("pid"), (Names{"kp", "ki", "kd", "torque_max"}));
  EXPECT_EQ(names("smc"), (Names{"k1", "k2", "D1", "phi", "boundary_layer", "torque_max"}));
  EXPECT_EQ(names("dgfnc"),
            (Names{"k1",         "k2",       "D1",         "phi",       "boundary_layer", "eta_xi",     "eta_m",
                   "sigma_c",    "gamma_th", "e_th",       "c_th",      "t_max",          "r_max",      "h",
                   "torque_max", "xi_max",   "centre_max", "e_leakage", "dead_zone",      "anti_windup"}));
  EXPECT_EQ(names("sofnn"), (Names{"k1", "k2", "D1", "phi", "boundary_layer", "eta_xi", "eta_m", "sigma_c", "gamma_th",
                                   "e_th", "r_max", "h", "tau_p", "gamma_prune", "i_th", "torque_max"}));
}

TEST_P(ControllerKind, ReportsErrorsOfTheStep) {
  const ControlOutput out =
      controller_->update({.angle_ref = 0.3, .rate_ref = -1.0, .angle = 0.1, .rate = 0.5, .period = 1e-3});
  EXPECT_DOUBLE_EQ(out.error, 0.2);
  EXPECT_DOUBLE_EQ(out.error_rate, -1.5);
  EXPECT_DOUBLE_EQ(controller_->export_rules().integral, 0.2 * 1e-3);
}

TEST_P(ControllerKind, SaturatesAtTorqueMaxWithAnEvent) {
  controller_->set_param("torque_max", 1e-3);
  // A large positive error: every kind commands more than 1e-3 N·m.
  const JointSignals far{.angle_ref = 5.0, .period = 1e-3};
  const ControlOutput out = controller_->update(far);
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.torque, 1e-3);
  EXPECT_GT(out.u_fnn + out.u_smc, 1e-3);
  const auto events = controller_->events();
  EXPECT_TRUE(std::any_of(events.begin(), events.end(), [](const ControllerEvent& event) {
    return event.kind == ControllerEventKind::saturated && event.rule == -1;
  }));
  const ControlOutput low = controller_->update({.angle_ref = -5.0, .period = 1e-3});
  EXPECT_TRUE(low.saturated);
  EXPECT_EQ(low.torque, -1e-3);
}

TEST_P(ControllerKind, EventsAreThoseOfTheLastUpdateOnly) {
  controller_->set_param("torque_max", 1e-3);
  controller_->update({.angle_ref = 5.0, .period = 1e-3});
  EXPECT_FALSE(controller_->events().empty());
  controller_->set_param("torque_max", 100);
  const ControlOutput out = controller_->update({.angle_ref = 5.0, .angle = 5.0, .period = 1e-3});
  EXPECT_FALSE(out.saturated);
  EXPECT_TRUE(controller_->events().empty());
}

TEST_P(ControllerKind, SameInputsGiveBitIdenticalOutputs) {
  const auto twin = make_controller(GetParam());
  for (int i = 0; i < 3000; ++i) {
    expect_bit_identical(controller_->update(varied_signals(i)), twin->update(varied_signals(i)));
    if (::testing::Test::HasFailure()) FAIL() << "outputs differ at step " << i;
  }
}

TEST_P(ControllerKind, CloneContinuesIdenticallyAndIndependently) {
  for (int i = 0; i < 500; ++i) controller_->update(varied_signals(i));
  const auto copy = controller_->clone();
  EXPECT_EQ(copy->kind(), GetParam());
  for (int i = 500; i < 1000; ++i) {
    expect_bit_identical(controller_->update(varied_signals(i)), copy->update(varied_signals(i)));
  }
  copy->set_param("torque_max", 0.25);
  EXPECT_EQ(controller_->param("torque_max"), 0.5);
}

TEST_P(ControllerKind, StateRebuildsAControllerThatContinuesBitForBit) {
  controller_->set_param("torque_max", 0.002);  // clips now and then: the last clip is part of the state
  if (GetParam() == "dgfnc") controller_->set_param("anti_windup", 1);
  int i = 0;
  for (; i < 700 || controller_->last_clip() == 0; ++i) {
    ASSERT_LT(i, 5000) << "the command never clipped";
    controller_->update(varied_signals(i));
  }
  const ControllerState state = controller_->state();
  EXPECT_EQ(state.kind, GetParam());
  EXPECT_EQ(state.params.size(), controller_->param_specs().size());
  const auto rebuilt = make_controller(state);
  EXPECT_EQ(rebuilt->state(), state);
  for (const int end = i + 700; i < end; ++i) {
    expect_bit_identical(controller_->update(varied_signals(i)), rebuilt->update(varied_signals(i)));
    if (::testing::Test::HasFailure()) FAIL() << "outputs differ at step " << i;
  }
  EXPECT_EQ(rebuilt->state(), controller_->state());
  rebuilt->reset();
  controller_->reset();
  EXPECT_EQ(rebuilt->state(), controller_->state());
}

TEST_P(ControllerKind, StateWithBadDataIsRefusedNamingTheField) {
  for (int i = 0; i < 300; ++i) controller_->update(varied_signals(i));
  const ControllerState good = controller_->state();
  const auto field_of = [](const ControllerState& state) {
    try {
      make_controller(state);
    } catch (const ParamError& error) {
      return error.field();
    }
    return std::string("accepted");
  };
  ControllerState bad = good;
  bad.kind = "lqr";
  EXPECT_EQ(field_of(bad), "kind");
  bad = good;
  bad.params.erase(bad.params.begin());
  EXPECT_EQ(field_of(bad), "params." + good.params.front().first);
  bad = good;
  bad.params.push_back(good.params.back());
  EXPECT_EQ(field_of(bad), "params." + good.params.back().first);
  bad = good;
  bad.params.emplace_back("lambda", 1.0);
  EXPECT_EQ(field_of(bad), "params.lambda");
  bad = good;
  bad.params.back().second = -1.0;
  EXPECT_EQ(field_of(bad), "params." + good.params.back().first);
  bad = good;
  bad.initial.integral = std::nan("");
  EXPECT_EQ(field_of(bad), "initial.integral");
  bad = good;
  bad.learned.rules.push_back({.centre = {0, 0}, .width = {0, 1}});
  const bool has_rules = GetParam() == "dgfnc" || GetParam() == "sofnn";
  EXPECT_EQ(field_of(bad),
            has_rules ? "learned.rules[" + std::to_string(good.learned.rules.size()) + "].width" : "learned.rules");
  bad = good;
  bad.last_clip = 2;
  EXPECT_EQ(field_of(bad), "last_clip");
  bad = good;
  bad.events.push_back({ControllerEventKind::rule_added, -2});
  EXPECT_EQ(field_of(bad), "events[" + std::to_string(good.events.size()) + "].rule");
  EXPECT_EQ(field_of(good), "accepted");
}

TEST_P(ControllerKind, ResetRestartsFromTheInitialState) {
  const auto fresh = make_controller(GetParam());
  for (int i = 0; i < 800; ++i) controller_->update(varied_signals(i));
  controller_->reset();
  EXPECT_TRUE(controller_->events().empty());
  EXPECT_TRUE(controller_->rules().empty());
  EXPECT_EQ(controller_->export_rules().integral, 0);
  for (int i = 0; i < 200; ++i) {
    expect_bit_identical(controller_->update(varied_signals(i)), fresh->update(varied_signals(i)));
  }
}

TEST_P(ControllerKind, WarmStartIntegralIsLoadedAndValidated) {
  controller_->load_rules({.rules = {}, .integral = 0.25});
  EXPECT_EQ(controller_->export_rules().integral, 0.25);
  controller_->update({.angle_ref = 0.1, .period = 1e-3});
  controller_->reset();
  EXPECT_EQ(controller_->export_rules().integral, 0.25);
  try {
    controller_->load_rules({.rules = {}, .integral = std::nan("")});
    FAIL() << "NaN integral accepted";
  } catch (const ParamError& error) {
    EXPECT_EQ(error.field(), "integral");
  }
  EXPECT_EQ(controller_->export_rules().integral, 0.25);
}

TEST(ControllerWarmStart, KindsWithoutRulesRefuseRules) {
  for (const std::string_view kind : {"pid", "smc"}) {
    const auto controller = make_controller(kind);
    RuleSet set;
    set.rules.push_back({.centre = {0, 0}, .width = {1, 1}});
    try {
      controller->load_rules(set);
      FAIL() << kind << " accepted rules";
    } catch (const ParamError& error) {
      EXPECT_EQ(error.field(), "rules");
    }
    EXPECT_TRUE(controller->rules().empty());
    EXPECT_TRUE(controller->export_rules().rules.empty());
  }
}

}  // namespace
}  // namespace psplab

namespace psplab {
namespace {

TEST_P(ControllerKind, DefaultPresetIsEveryDefaultAndEveryPresetIsInRange) {
  const auto presets = controller_presets(GetParam());
  ASSERT_FALSE(presets.empty());
  EXPECT_EQ(presets[0].name, "default");
  const auto defaults = preset_values(GetParam(), "default");
  std::vector<ParamSpec> specs;  // every parameter but the motor's limit
  for (const ParamSpec& spec : controller_->param_specs())
    if (spec.name != "torque_max") specs.push_back(spec);
  ASSERT_EQ(defaults.size(), specs.size());
  for (std::size_t i = 0; i < defaults.size(); ++i) {
    EXPECT_EQ(defaults[i].first, specs[i].name);
    EXPECT_EQ(defaults[i].second, specs[i].default_value);
  }
  for (const ControllerPreset& preset : presets) {
    EXPECT_FALSE(preset.meaning.empty()) << preset.name;
    const auto probe = make_controller(GetParam());
    for (const auto& [name, value] : preset_values(GetParam(), preset.name)) probe->set_param(name, value);
    for (const ParamSetting& s : preset.settings)
      EXPECT_EQ(probe->param(s.name), s.value) << preset.name << " " << s.name;
  }
}

TEST(ControllerPresets, PaperPinsEveryDgfncParameterWithEveryModificationOff) {
  const auto paper = preset_values("dgfnc", "paper");
  const auto specs = make_controller("dgfnc")->param_specs();
  ASSERT_EQ(paper.size(), specs.size() - 1);
  std::map<std::string, double> values(paper.begin(), paper.end());
  EXPECT_FALSE(values.contains("torque_max")) << "the motor's limit comes from the robot model";
  for (const ParamSpec& spec : specs) {
    if (spec.name == "torque_max") continue;
    const auto& settings = controller_presets("dgfnc")[1].settings;
    EXPECT_TRUE(
        std::any_of(settings.begin(), settings.end(), [&](const ParamSetting& s) { return s.name == spec.name; }))
        << spec.name << " is not pinned by the paper preset";
  }
  EXPECT_EQ(values.at("k1"), 40);
  EXPECT_EQ(values.at("k2"), 400);
  EXPECT_EQ(values.at("D1"), 0.01);
  EXPECT_EQ(values.at("eta_xi"), 0.5);
  EXPECT_EQ(values.at("sigma_c"), 2);
  EXPECT_EQ(values.at("r_max"), 25);
  for (const char* name : {"xi_max", "centre_max", "e_leakage", "dead_zone", "anti_windup"})
    EXPECT_EQ(values.at(name), 0) << name;
}

TEST(ControllerPresets, UnknownPresetNamesTheKnownOnes) {
  try {
    preset_values("dgfnc", "fast");
    FAIL() << "unknown preset accepted";
  } catch (const ParamError& error) {
    EXPECT_EQ(error.field(), "preset");
    EXPECT_TRUE(contains(error.what(), "'fast'")) << error.what();
    EXPECT_TRUE(contains(error.what(), "default, paper")) << error.what();
  }
  EXPECT_THROW(preset_values("pid", "paper"), ParamError);
  EXPECT_THROW(controller_presets("lqr"), ParamError);
}

}  // namespace
}  // namespace psplab
