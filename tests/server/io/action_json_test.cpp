#include "server/io/action_json.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

const RobotModel& model() {
  static const RobotModel m;
  return m;
}

Action parse(const char* key, const char* value, std::string kind = "dgfnc") {
  return parse_action(key, json::parse(value), key, {&model(), std::move(kind), 1.5});
}

std::string field_of(const char* key, const char* value, std::string kind = "dgfnc") {
  try {
    parse(key, value, std::move(kind));
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

TEST(ActionJson, EveryActionParses) {
  EXPECT_EQ(std::get<SetPayload>(parse("payload", "2").changes[0]).mass, 2);
  EXPECT_EQ(
      std::get<AddDisturbance>(
          parse("disturbance", R"({"channel": "tool_force", "profile": "impulse", "force": [1, 0, 0]})").changes[0])
          .disturbance.start,
      1.5);  // the context's start time
  EXPECT_EQ(std::get<RemoveDisturbance>(parse("remove_disturbance", "3").changes[0]).id, 3u);
  EXPECT_TRUE(std::holds_alternative<ClearDisturbances>(parse("clear_disturbances", "true").changes[0]));
  EXPECT_EQ(std::get<SetFriction>(parse("friction", R"({"viscous": 0.1, "coulomb": 0.2})").changes[0]).coulomb, 0.2);
  EXPECT_EQ(std::get<SetFault>(parse("fault", "[1, 0.5, 1]").changes[0]).factor[1], 0.5);
  EXPECT_EQ(std::get<SetSensorNoise>(parse("noise", R"({"rate_std": 0.1})").changes[0]).noise.rate_std, 0.1);
  const auto traj = std::get<SetTrajectory>(parse("trajectory", R"({"kind": "point", "ramp_in": 0.2})").changes[0]);
  EXPECT_EQ(traj.transition, 0.2);
  EXPECT_EQ(std::get<SetController>(parse("controller", R"("pid")").changes[0]).kind, "pid");
  const Action c = parse("controller", R"({"kind": "smc", "params": {"D1": 0.02}})");
  ASSERT_EQ(c.changes.size(), 2u);
  EXPECT_EQ(std::get<SetControllerParam>(c.changes[1]).joint, -1);
  EXPECT_EQ(
      std::get<SetControllerParam>(parse("controller_param", R"({"name": "k1", "value": 5, "joint": 0})").changes[0])
          .joint,
      0);
  const Action rules = parse("rules", R"([{"rules": []}, {"rules": [], "integral": 0.1}, {"rules": []}])");
  EXPECT_EQ(std::get<LoadRules>(rules.changes[0]).rules[1].integral, 0.1);
  EXPECT_EQ(rules.value[1]["integral"], 0.1);  // the value as given
  EXPECT_TRUE(parse("fault", "[1, 1, 1]").perturbs);
  EXPECT_FALSE(parse("noise", "{}").perturbs);
  EXPECT_EQ(action_keys().size(), 11u);
}

TEST(ActionJson, ControllerActionsAreTheOnesThatTargetOneRobot) {
  EXPECT_TRUE(is_controller_action(parse("controller", R"({"kind": "pid"})")));
  EXPECT_TRUE(is_controller_action(parse("controller_param", R"({"name": "D1", "value": 0.02})")));
  EXPECT_FALSE(is_controller_action(parse("payload", "1")));
}

TEST(ActionJson, ErrorsNameTheField) {
  EXPECT_EQ(field_of("explode", "1"), "explode");
  EXPECT_EQ(field_of("payload", "-1"), "payload");
  EXPECT_EQ(field_of("fault", "[1, 1, -0.5]"), "fault[2]");
  EXPECT_EQ(field_of("remove_disturbance", "0"), "remove_disturbance");
  EXPECT_EQ(field_of("clear_disturbances", "false"), "clear_disturbances");
  EXPECT_EQ(field_of("controller", R"("lqr")"), "controller");
  EXPECT_EQ(field_of("controller", R"({"kind": "pid", "params": {"kp": 1e9}})"), "controller.params.kp");
  EXPECT_EQ(field_of("controller", R"({"params": {"kp": 1}})", "dgfnc"),
            "controller.params.kp");                                      // checked against the kind in effect
  EXPECT_EQ(field_of("controller", R"({"params": {"kp": 1}})", ""), "");  // unknown kind: checked when applied
  EXPECT_EQ(field_of("controller_param", R"({"name": "k1", "value": 1, "joint": 0.5})"), "controller_param.joint");
  EXPECT_EQ(field_of("rules", "[]"), "rules");
  EXPECT_EQ(field_of("trajectory", R"({"kind": "circle", "radius": 0.15})"), "trajectory");  // unreachable
}

TEST(ActionJson, ControllerChoiceChecksTheKindsParams) {
  const ControllerChoice c =
      parse_controller_choice(json::parse(R"({"kind": "pid", "params": {"kp": 0.2}})"), "controller");
  EXPECT_EQ(c.kind, "pid");
  EXPECT_EQ(c.params.size(), 1u);
  EXPECT_THROW(parse_controller_choice(json::parse(R"({"kind": "pid", "params": {"k1": 1}})"), "controller"),
               InputError);
  EXPECT_THROW(parse_controller_choice(json::parse(R"({"params": {}})"), "controller"), InputError);
}

}  // namespace
}  // namespace psplab
