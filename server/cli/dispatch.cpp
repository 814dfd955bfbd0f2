#include "server/cli/dispatch.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/dynamics.hpp"
#include "tools/bench_ws/bench_ws.hpp"
#include "server/io/cli_options.hpp"
#include "server/cli/report.hpp"
#include "server/cli/serve.hpp"
#include "server/cli/sweep.hpp"
#include "server/cli/sweep_merge.hpp"
#include "server/batch/ghost_runs.hpp"
#include "server/io/json_input.hpp"
#include "server/io/params_json.hpp"
#include "server/io/robot_json.hpp"
#include "server/batch/scenario_run.hpp"

namespace psplab {
namespace {

using nlohmann::json;

constexpr int kExitInput = 2;
constexpr int kExitUnreachable = 3;
constexpr int kExitInternal = 4;

// Bounds of command-line vectors: far outside any 3-PSP workspace, well inside double range.
constexpr double kPositionLimit = 10.0;  // m (actuator positions, tool points)
constexpr double kRateLimit = 100.0;     // m/s
constexpr double kTorqueLimit = 1000.0;  // N·m

constexpr const char* kUsage =
    "usage: psplab <command> [options]\n"
    "  fk --d D1,D2,D3                          forward kinematics of actuator positions [m]\n"
    "  ik --tool X,Y,Z [--from D1,D2,D3]        tool-space inverse kinematics (Newton from --from, default home)\n"
    "  dynamics --d D --dd V --tau T [--payload KG]  M, bias, friction, accelerations, energy\n"
    "  run SCENARIO.json [--out DIR] [--preset NAME]\n"
    "                                           headless closed-loop run: samples.csv and summary.json\n"
    "                                           (and each of its ghosts' in DIR/ghost-K, summaries under \"ghosts\");\n"
    "                                           --preset: the controller's preset (dgfnc: default, paper)\n"
    "  sweep SWEEP.json --out DIR [--jobs N] [--shard I/N | --shards N]\n"
    "                                           a grid or random sweep over scenario fields, one JSON row per run\n"
    "  sweep SWEEP.json --scenario K            the scenario of run K (to rerun it with `psplab run`)\n"
    "  sweep-merge DIR... [--out FILE] [--rank METRIC [--descending] [--top N]]\n"
    "                                           join a sweep's shards in run order, or rank its runs\n"
    "  report [--out docs/results] [--quick]    run the experiments, write the Markdown report with figures\n"
    "  params                                   every controller parameter (unit, range, default, meaning),\n"
    "                                           the robot defaults and the trajectory kinds\n"
    "  bench-ws [--mode ws|state] [--port P] [--clients N] [--rate HZ] [--duration S] [--server-pid PID]\n"
    "                                           load a running `psplab serve`: frames, latency, jitter, CPU\n"
    "common option: --robot FILE.json          robot parameter overrides (RobotParams names, SI units)\n";

/// The lines of `usage` (a list of "  name …" entries with indented continuation lines) that describe
/// `command`, as its own usage text; empty when the list has no such command.
std::string command_usage(const std::string& usage, const std::string& command) {
  std::string text;
  bool in_entry = false;
  std::size_t start = 0;
  while (start < usage.size()) {
    const std::size_t end = std::min(usage.find('\n', start), usage.size());
    const std::string line = usage.substr(start, end - start);
    start = end + 1;
    const bool head = line.size() > 2 && line.compare(0, 2, "  ") == 0 && line[2] != ' ';
    if (head) in_entry = line.compare(2, command.size() + 1, command + " ") == 0 || line.substr(2) == command;
    else if (line.compare(0, 4, "    ") != 0) in_entry = false;
    if (in_entry) text += line + "\n";
  }
  if (text.empty()) return text;
  const bool robot_option = command == "fk" || command == "ik" || command == "dynamics";
  return "usage: psplab\n" + text + (robot_option ? "common option: --robot FILE.json          robot parameter overrides\n" : "");
}

json matrix_json(const Mat3& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

RobotModel robot_option(const CliOptions& opts) {
  const auto file = opts.get("robot");
  return file ? robot_from_json(read_json_file(*file, "--robot"), "robot") : RobotModel{};
}

json pose_json(const RobotModel& model, const Vec3& d, const PlatformPose& pose) {
  return {
      {"d", to_json(d)},
      {"motor_angle", to_json(motor_angles(model, d))},
      {"platform",
       {{"centre", to_json(pose.centre)},
        {"rotation", matrix_json(pose.rotation)},
        {"normal", to_json(pose.normal)},
        {"tilt", pose.tilt()},
        {"azimuth", pose.azimuth()},
        {"tilt_deg", pose.tilt() * 180.0 / kPi},
        {"azimuth_deg", pose.azimuth() * 180.0 / kPi}}},
      {"slide", to_json(pose.slide)},
      {"joints", json::array({to_json(pose.joint[0]), to_json(pose.joint[1]), to_json(pose.joint[2])})},
      {"tool", to_json(pose.tool)},
      {"workspace", to_string(check_workspace(model, d, pose))},
  };
}

int cmd_fk(std::span<const std::string> args, std::ostream& out) {
  const CliOptions opts(args, {"d", "robot"});
  const RobotModel model = robot_option(opts);
  const Vec3 d = parse_vec3_argument(opts.require("d"), "--d", kPositionLimit);
  out << pose_json(model, d, forward_kinematics(model, d)).dump(2) << "\n";
  return 0;
}

int cmd_ik(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  const CliOptions opts(args, {"tool", "from", "robot"});
  const RobotModel model = robot_option(opts);
  const Vec3 target = parse_vec3_argument(opts.require("tool"), "--tool", kPositionLimit);
  const auto from = opts.get("from");
  const Vec3 start = from ? parse_vec3_argument(*from, "--from", kPositionLimit) : Vec3::Constant(model.params().home);
  const ToolIkResult r = tool_inverse_kinematics(model, target, start);
  json j = {{"target", to_json(target)}, {"iterations", r.iterations}, {"residual", r.residual}};
  if (r.status != Reach::ok) {
    j["error"] = "unreachable";
    j["reason"] = to_string(r.status);
    j["d"] = to_json(r.d);
    out << j.dump(2) << "\n";
    err << "psplab ik: target unreachable: " << to_string(r.status) << "\n";
    return kExitUnreachable;
  }
  j.update(pose_json(model, r.d, forward_kinematics(model, r.d)));
  out << j.dump(2) << "\n";
  return 0;
}

int cmd_dynamics(std::span<const std::string> args, std::ostream& out) {
  const CliOptions opts(args, {"d", "dd", "tau", "payload", "robot"});
  const RobotModel model = robot_option(opts);
  const Vec3 d = parse_vec3_argument(opts.require("d"), "--d", kPositionLimit);
  const Vec3 dd = parse_vec3_argument(opts.get("dd").value_or("0,0,0"), "--dd", kRateLimit);
  const Vec3 tau = parse_vec3_argument(opts.get("tau").value_or("0,0,0"), "--tau", kTorqueLimit);
  PlantInputs in = nominal_inputs(model);
  if (const auto payload = opts.get("payload"))
    in.payload_mass = read_number(json::parse(*payload, nullptr, false), "--payload", 0.0, 100.0);
  in.motor_torque = tau;
  const DynamicsEvaluation ev = evaluate_dynamics(model, d, dd, in.payload_mass);
  Vec3 friction;
  for (int i = 0; i < 3; ++i) friction[i] = friction_torque(in.friction, model.screw_ratio() * dd[i]);
  const Vec3 ddd = forward_dynamics(model, d, dd, in);
  const double kinetic = kinetic_energy(ev, dd);
  const double potential = potential_energy(model, d, ev.pose, in.payload_mass);
  const json j = {
      {"d", to_json(d)},
      {"dd", to_json(dd)},
      {"tau", to_json(tau)},
      {"payload", in.payload_mass},
      {"mass_matrix", matrix_json(ev.terms.mass)},
      {"bias", to_json(ev.terms.bias())},
      {"coriolis", to_json(ev.terms.coriolis)},
      {"gravity", to_json(ev.terms.gravity)},
      {"friction_torque", to_json(friction)},
      {"friction_force", to_json(model.screw_ratio() * friction)},
      {"stop_force", to_json(stop_forces(model, d, dd))},
      {"ddd", to_json(ddd)},
      {"motor_acceleration", to_json(model.screw_ratio() * ddd)},
      {"energy", {{"kinetic", kinetic}, {"potential", potential}, {"total", kinetic + potential}}},
      {"hold_torque", to_json(ev.terms.gravity / model.screw_ratio())},
      {"workspace", to_string(check_workspace(model, d, ev.pose))},
  };
  out << j.dump(2) << "\n";
  return 0;
}

int cmd_run(std::span<const std::string> args, std::ostream& out) {
  const CliOptions opts(args, {"out", "preset"});
  if (opts.positional().size() != 1) throw InputError("SCENARIO.json", "run takes exactly one scenario file");
  const Scenario scenario = load_scenario(opts.positional()[0], opts.get("preset"));
  const auto dir = opts.get("out");
  const auto out_dir = dir ? std::optional<std::filesystem::path>(*dir) : std::nullopt;
  json summary = run_scenario(scenario, out_dir);
  const auto trim = [](json& s) {
    s.erase("changes");
    s["rules"].erase("over_time");
  };
  trim(summary);
  if (!scenario.ghosts.empty()) {
    summary["ghosts"] = run_ghosts(scenario, out_dir);
    for (json& ghost : summary["ghosts"]) trim(ghost["summary"]);
  }
  out << summary.dump(2) << "\n";
  return summary["completed"].get<bool>() ? 0 : kExitUnreachable;
}

int cmd_params(std::span<const std::string> args, std::ostream& out) {
  const CliOptions opts(args, {});
  out << params_schema_json().dump(2) << "\n";
  return 0;
}

}  // namespace

int run_cli(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    (args.empty() ? err : out) << kUsage << kServeUsage;
    return args.empty() ? kExitInput : 0;
  }
  const std::string& command = args[0];
  const auto rest = args.subspan(1);
  const bool help = std::any_of(rest.begin(), rest.end(), [](const std::string& a) { return a == "--help" || a == "-h"; });
  if (help) {
    const std::string usage = command_usage(std::string(kUsage) + kServeUsage, command);
    if (!usage.empty()) {
      out << usage;
      return 0;
    }
  }
  try {
    if (command == "fk") return cmd_fk(rest, out);
    if (command == "ik") return cmd_ik(rest, out, err);
    if (command == "dynamics") return cmd_dynamics(rest, out);
    if (command == "run") return cmd_run(rest, out);
    if (command == "params") return cmd_params(rest, out);
    if (command == "bench-ws") return cmd_bench_ws(rest, out, err);
    if (command == "sweep") return cmd_sweep(rest, out, err);
    if (command == "sweep-merge") return cmd_sweep_merge(rest, out, err);
    if (command == "report") return cmd_report(rest, out, err);
    if (command == "serve") return cmd_serve(rest, out, err);
    err << "psplab: unknown command '" << command << "'\n" << kUsage << kServeUsage;
    return kExitInput;
  } catch (const InputError& e) {
    err << "psplab " << command << ": " << e.what() << "\n";
    return kExitInput;
  } catch (const std::exception& e) {  // a failure no input check foresaw: report, never abort
    err << "psplab " << command << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace psplab
