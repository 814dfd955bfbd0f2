#include "server/live/command_json.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

const RobotModel& model() {
  static const RobotModel m;
  return m;
}
ActionContext context() { return {&model(), "", 0}; }

Command parse(const char* text) { return parse_command(json::parse(text), context()); }

/// The refused field and message of a command ("" if it parsed).
std::pair<std::string, std::string> refusal_of(const char* text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return {e.field(), e.reason()};
  }
  return {"", ""};
}

TEST(CommandJson, EveryOpParses) {
  EXPECT_TRUE(std::holds_alternative<Pause>(parse(R"({"op": "pause"})")));
  EXPECT_TRUE(std::holds_alternative<Resume>(parse(R"({"op": "resume"})")));
  EXPECT_TRUE(std::holds_alternative<Reset>(parse(R"({"op": "reset"})")));
  EXPECT_EQ(std::get<StepN>(parse(R"({"op": "step"})")).steps, 1);
  EXPECT_EQ(std::get<StepN>(parse(R"({"op": "step", "steps": 250})")).steps, 250);
  EXPECT_EQ(std::get<SetSpeed>(parse(R"({"op": "speed", "speed": 0.5})")).factor, 0.5);
  EXPECT_EQ(std::get<SetSpeed>(parse(R"({"op": "speed", "speed": "max"})")).factor, kUnlimitedSpeed);
  const auto ghost =
      std::get<AddGhost>(parse(R"({"op": "add_ghost", "controller": {"kind": "pid", "params": {"kp": 0.3}}})"));
  EXPECT_EQ(ghost.kind, "pid");
  ASSERT_EQ(ghost.params.size(), 1u);
  EXPECT_EQ(ghost.params[0], (std::pair<std::string, double>{"kp", 0.3}));
  EXPECT_EQ(std::get<RemoveGhost>(parse(R"({"op": "remove_ghost", "robot": 2})")).robot, 2);
  EXPECT_EQ(std::get<GetController>(parse(R"({"op": "get_controller", "robot": 1})")).robot, 1);
  EXPECT_EQ(std::get<GetRules>(parse(R"({"op": "get_rules"})")).robot, kMainRobot);
  EXPECT_EQ(std::get<ExportSnapshot>(parse(R"({"op": "export_snapshot"})")).robot, kMainRobot);
  EXPECT_TRUE(std::holds_alternative<ExportScenario>(parse(R"({"op": "export_scenario"})")));
  for (std::string_view op : command_ops()) EXPECT_FALSE(op.empty());
}

TEST(CommandJson, ChangesBecomeTimelineActions) {
  const auto traj = std::get<ApplyActions>(parse(R"({"op": "trajectory", "kind": "circle", "radius": 0.02})"));
  ASSERT_EQ(traj.actions.size(), 1u);
  EXPECT_EQ(traj.actions[0].key, "trajectory");
  EXPECT_EQ(traj.actions[0].value["radius"], 0.02);  // the body as given, without "op"
  EXPECT_FALSE(traj.actions[0].value.contains("op"));
  EXPECT_EQ(std::get<SetTrajectory>(traj.actions[0].changes[0]).transition, kDefaultRampIn);

  const auto ctl = std::get<ApplyActions>(
      parse(R"({"op": "controller", "kind": "pid", "params": {"kp": 0.2, "kd": 0.004}, "robot": 3})"));
  EXPECT_EQ(ctl.robot, 3);
  ASSERT_EQ(ctl.actions[0].changes.size(), 3u);
  EXPECT_EQ(std::get<SetController>(ctl.actions[0].changes[0]).kind, "pid");
  EXPECT_FALSE(ctl.actions[0].value.contains("robot"));

  const auto joint = std::get<ApplyActions>(parse(R"({"op": "controller", "params": {"k1": 30}, "joint": 2})"));
  EXPECT_EQ(std::get<SetControllerParam>(joint.actions[0].changes[0]).joint, 2);

  const auto d = std::get<ApplyActions>(
      parse(R"({"op": "disturbance", "channel": "tool_force", "profile": "step", "force": [1, 2, 3]})"));
  EXPECT_EQ(std::get<AddDisturbance>(d.actions[0].changes[0]).disturbance.start, 0.0);  // live: from now
  EXPECT_TRUE(d.actions[0].perturbs);
  EXPECT_EQ(std::get<RemoveDisturbance>(
                std::get<ApplyActions>(parse(R"({"op": "remove_disturbance", "id": 7})")).actions[0].changes[0])
                .id,
            7u);
  EXPECT_TRUE(std::holds_alternative<ClearDisturbances>(
      std::get<ApplyActions>(parse(R"({"op": "clear_disturbances"})")).actions[0].changes[0]));

  const auto many = std::get<ApplyActions>(
      parse(R"({"op": "apply", "payload": 2, "fault": [1, 0.5, 1], "noise": {"angle_std": 1e-4}})"));
  EXPECT_EQ(many.actions.size(), 3u);

  const json rules = json::parse(
      R"([{"rules": [{"centre": [0, 0], "width": [0.1, 1], "weight": 0.01}]}, {"rules": []}, {"rules": []}])");
  const auto snap = std::get<ApplyActions>(parse_command("snapshot", rules, context()));
  EXPECT_EQ(std::get<LoadRules>(snap.actions[0].changes[0]).rules[0].rules.size(), 1u);
  const auto snap_robot =
      std::get<ApplyActions>(parse_command("snapshot", {{"rules", rules}, {"robot", 1}}, context()));
  EXPECT_EQ(snap_robot.robot, 1);
}

TEST(CommandJson, EveryErrorNamesTheFieldAndTheLimit) {
  using P = std::pair<std::string, std::string>;
  EXPECT_EQ(refusal_of(R"([1])").first, "");
  EXPECT_NE(refusal_of(R"([1])").second.find("object"), std::string::npos);
  EXPECT_EQ(refusal_of(R"({"steps": 1})").first, "op");
  EXPECT_EQ(refusal_of(R"({"op": 3})").first, "op");
  EXPECT_EQ(refusal_of(R"({"op": "explode"})").first, "op");
  EXPECT_NE(refusal_of(R"({"op": "explode"})").second.find("one of: apply"), std::string::npos);
  EXPECT_EQ(refusal_of(R"({"op": "pause", "x": 1})").first, "x");
  EXPECT_EQ(refusal_of(R"({"op": "step", "steps": 0})"), (P{"steps", "must be a whole number in [1, 100000], got 0"}));
  EXPECT_EQ(refusal_of(R"({"op": "step", "steps": 1.5})").first, "steps");
  EXPECT_EQ(refusal_of(R"({"op": "step", "steps": 200000})").first, "steps");
  EXPECT_EQ(refusal_of(R"({"op": "speed", "speed": 11})"), (P{"speed", "must be in [0.1, 10], got 11"}));
  EXPECT_EQ(refusal_of(R"({"op": "speed", "speed": "fast"})").first, "speed");
  EXPECT_EQ(refusal_of(R"({"op": "speed"})").first, "speed");
  EXPECT_EQ(refusal_of(R"({"op": "add_ghost"})").first, "controller");
  EXPECT_EQ(refusal_of(R"({"op": "add_ghost", "controller": {"kind": "lqr"}})").first, "controller.kind");
  EXPECT_EQ(refusal_of(R"({"op": "add_ghost", "controller": {"kind": "pid", "params": {"kp": -1}}})").first,
            "controller.params.kp");
  EXPECT_EQ(refusal_of(R"({"op": "remove_ghost", "robot": 0})").first, "robot");
  EXPECT_EQ(refusal_of(R"({"op": "get_rules", "robot": -1})").first, "robot");
  EXPECT_EQ(refusal_of(R"({"op": "apply"})").first, "");
  EXPECT_EQ(refusal_of(R"({"op": "apply", "explode": 1})").first, "explode");
  EXPECT_EQ(refusal_of(R"({"op": "apply", "payload": 21})"), (P{"payload", "must be in [0, 20], got 21"}));
  EXPECT_EQ(refusal_of(R"({"op": "apply", "fault": [1, 2, 1]})").first, "fault[1]");
  EXPECT_EQ(refusal_of(R"({"op": "apply", "friction": {"viscous": 2, "coulomb": 0}})").first, "friction.viscous");
  EXPECT_EQ(refusal_of(R"({"op": "apply", "noise": {"angle_std": -1}})").first, "noise.angle_std");
  EXPECT_EQ(refusal_of(R"({"op": "apply", "clear_disturbances": 3})").first, "clear_disturbances");
  EXPECT_EQ(refusal_of(R"({"op": "remove_disturbance", "id": 0})").first, "id");
  EXPECT_EQ(refusal_of(R"({"op": "remove_disturbance", "id": 1.5})").first, "id");
  EXPECT_EQ(refusal_of(R"({"op": "remove_disturbance"})").first, "id");
  EXPECT_EQ(refusal_of(R"({"op": "trajectory", "kind": "spiral"})").first, "kind");
  EXPECT_EQ(refusal_of(R"({"op": "trajectory", "kind": "circle", "radius": -1})").first, "radius");
  const P unreachable = refusal_of(R"({"op": "trajectory", "kind": "circle", "radius": 0.15})");
  EXPECT_EQ(unreachable.first, "");
  EXPECT_NE(unreachable.second.find("leaves the workspace first at t = "), std::string::npos) << unreachable.second;
  EXPECT_EQ(refusal_of(R"({"op": "controller"})").first, "");
  EXPECT_EQ(refusal_of(R"({"op": "controller", "kind": "pid", "joint": 1})").first, "joint");
  EXPECT_EQ(refusal_of(R"({"op": "controller", "params": {"k1": 1}, "joint": 3})").first, "joint");
  EXPECT_EQ(refusal_of(R"({"op": "controller", "kind": "pid", "params": {"k1": 1}})").first, "params.k1");
  EXPECT_EQ(refusal_of(R"({"op": "controller", "params": {"k1": "x"}})").first, "params.k1");
  EXPECT_EQ(refusal_of(R"({"op": "controller", "gains": {}})").first, "gains");
  EXPECT_EQ(refusal_of(R"({"op": "snapshot", "rules": [1]})").first, "rules");
  EXPECT_EQ(refusal_of(R"({"op": "disturbance", "channel": "tool_force", "profile": "impulse"})").first, "force");
  EXPECT_EQ(refusal_of(R"({"op": "disturbance", "channel": "sky", "profile": "impulse"})").first, "channel");
}

TEST(CommandJson, ErrorCodesMapToHttpStatuses) {
  EXPECT_EQ(http_status(ErrorCode::invalid), 400);
  EXPECT_EQ(http_status(ErrorCode::not_found), 404);
  EXPECT_EQ(http_status(ErrorCode::conflict), 409);
  EXPECT_EQ(http_status(ErrorCode::busy), 429);
  EXPECT_EQ(http_status(ErrorCode::stopped), 503);
  EXPECT_EQ(to_json(CommandError{ErrorCode::conflict, "steps", "only while paused"}),
            json({{"code", "conflict"}, {"message", "only while paused"}, {"field", "steps"}}));
}

}  // namespace
}  // namespace psplab::live
