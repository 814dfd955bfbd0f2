// libFuzzer target over every JSON entry point of psplab (README "Fuzzing").
//
// One input is JSON text. It is parsed once with nlohmann-json (the raw text also goes to the CLI
// vector parser and the HTTP request-target parser), then EVERY boundary parser runs on the root
// and on each nested value: scenario, trajectory and trajectory change, disturbance, robot, rule
// sets, simulation checkpoint, controller choice, the live command parser both as a socket message
// {"op", …} and as the REST body of each op named by a member key, the timeline action named by a
// member key, the CLI option and vector parsers on string arrays and strings, and the request-target
// parser on strings. A shipped scenario as seed so exercises every sub-parser directly on its parts.
// Whatever a parser accepts is then checked and used:
//   - no NaN or infinity anywhere in the parsed result (the one documented infinity: the
//     duration of a step or sine disturbance);
//   - trajectories sample to finite positions, velocities and accelerations;
//   - a parsed scenario (or rule set) runs a few control steps with every change applied, and
//     every sample stays finite; so does a simulation restored from a parsed checkpoint.
// The only exceptions an input may cause are FieldError and its boundary subclasses (InputError,
// TrajectoryError, SimulationError …), and the controller's ParamError only where timeline changes
// are applied together; anything else escapes and libFuzzer reports it as a crash, as it does for
// ASan/UBSan reports, timeouts and abort().
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"
#include "server/io/action_json.hpp"
#include "server/io/checkpoint_json.hpp"
#include "server/io/cli_options.hpp"
#include "server/io/disturbance_json.hpp"
#include "server/io/json_input.hpp"
#include "server/io/robot_json.hpp"
#include "server/io/rules_json.hpp"
#include "server/io/scenario.hpp"
#include "server/io/trajectory_json.hpp"
#include "server/live/command_json.hpp"
#include "server/net/http_message.hpp"

namespace psplab {
namespace {

using nlohmann::json;

/// Nested values handed to the parsers per input (bounds the cost of one input).
constexpr std::size_t kMaxNodes = 64;
/// Control steps run for an accepted scenario or rule set.
constexpr int kSteps = 20;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "psplab_fuzz: %s\n", what.c_str());
  std::abort();
}

void require_finite(double x, const std::string& what) {
  if (!std::isfinite(x)) fail("non-finite value accepted: " + what);
}

void require_finite(const Vec3& v, const std::string& what) {
  for (int i = 0; i < 3; ++i) require_finite(v[i], what);
}

/// Every floating-point number in a JSON tree (as the engine's own to_json functions give it).
void require_finite(const json& j, const std::string& what) {
  if (j.is_number_float()) require_finite(j.get<double>(), what);
  if (j.is_structured())
    for (const auto& v : j) require_finite(v, what);
}

void check_trajectory(const Trajectory& t) {
  const double cover = t.coverage_time();
  require_finite(cover, "trajectory coverage time");
  for (const double at : {0.0, 1e-3, 0.25 * cover, 0.5 * cover, cover, 2.0 * cover + 0.1}) {
    const ToolSample s = t.sample(at);
    require_finite(s.position, "trajectory position");
    require_finite(s.velocity, "trajectory velocity");
    require_finite(s.acceleration, "trajectory acceleration");
  }
}

void check_disturbance(const Disturbance& d) {
  require_finite(d.start, "disturbance start");
  if (std::isnan(d.duration) || d.duration <= 0) fail("disturbance duration not > 0");
  if (std::isinf(d.duration) && d.profile == DisturbanceProfile::impulse) fail("impulse of infinite duration");
  require_finite(d.force, "disturbance force");
  require_finite(d.moment, "disturbance moment");
  require_finite(d.frequency, "disturbance frequency");
}

void check_change(const Change& change) {
  std::visit(
      [](const auto& c) {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, SetTrajectory>) {
          check_trajectory(*c.trajectory);
          require_finite(c.transition, "trajectory transition");
        }
        if constexpr (std::is_same_v<T, SetControllerParam>) require_finite(c.value, "controller_param value");
        if constexpr (std::is_same_v<T, LoadRules>) require_finite(rule_sets_to_json(c.rules), "rules");
        if constexpr (std::is_same_v<T, AddDisturbance>) check_disturbance(c.disturbance);
        if constexpr (std::is_same_v<T, SetPayload>) require_finite(c.mass, "payload");
        if constexpr (std::is_same_v<T, SetFriction>) {
          require_finite(c.viscous, "friction");
          require_finite(c.coulomb, "friction");
        }
        if constexpr (std::is_same_v<T, SetFault>) require_finite(c.factor, "fault factor");
        if constexpr (std::is_same_v<T, SetSensorNoise>) {
          require_finite(c.noise.angle_std, "noise");
          require_finite(c.noise.rate_std, "noise");
        }
      },
      change);
}

/// Steps `sim` and checks that every recorded sample is finite (a fault ends the run cleanly).
void run_steps(Simulation& sim) {
  for (int k = 0; k < kSteps && sim.step(); ++k) {
    const Sample& s = sim.last_sample();
    for (const Vec3* v : {&s.tool_desired, &s.tool_actual, &s.angle_desired, &s.angle_actual, &s.angle_error,
                          &s.rate_error, &s.torque, &s.u_fnn, &s.u_smc, &s.surface})
      require_finite(*v, "simulation sample at step " + std::to_string(s.step));
    require_finite(s.tool_error, "simulation tool error");
  }
}

/// A trajectory change is checked (sampled) but not applied to the short runs: applying it would
/// only repeat the reachability sweep the parser has done, which dominates the time of an input.
bool worth_applying(const Change& c) { return !std::holds_alternative<SetTrajectory>(c); }

/// Builds the scenario's simulation, applies its parameters, rules and every timeline change
/// at once (the timeline's times may lie far beyond the few steps run here), and steps it.
void run_scenario_briefly(const Scenario& s) {
  SimulationConfig config = s.simulation;
  config.loop_timing = LoopTiming::modelled;  // wall-clock loop times would make runs differ
  Simulation sim(s.robot, config, s.trajectory, s.controller);
  for (const auto& [name, value] : s.controller_params) sim.apply(SetControllerParam{name, value, -1});
  if (s.warm_start.rules) sim.apply(LoadRules{*s.warm_start.rules});
  for (const TimedChange& tc : s.timeline)
    for (const Change& change : tc.action.changes)
      if (worth_applying(change)) try {
          sim.apply(change);
        } catch (const FieldError&) {
          // Applied all at once, changes valid on their own may conflict: an unreachable path from
          // where the robot is, or a parameter of the controller an earlier change replaced.
        } catch (const ParamError&) {
        }
  run_steps(sim);
}

/// Applies parsed changes to a fresh simulation of the circle and steps it.
void run_changes_briefly(const std::vector<Change>& changes) {
  Simulation sim(std::make_shared<const RobotModel>(), SimulationConfig{},
                 parse_trajectory(json{{"kind", "circle"}}, "t"));
  for (const Change& c : changes) {
    check_change(c);
    if (worth_applying(c)) try {
        sim.apply(c);
      } catch (const FieldError&) {  // e.g. removing a disturbance id this fresh run never had
      } catch (const ParamError&) {  // e.g. more warm-start rules than the default r_max
      }
  }
  run_steps(sim);
}

void check_action(const Action& a) { run_changes_briefly(a.changes); }

void check_command(const live::Command& command) {
  std::visit(
      [](const auto& c) {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, live::ApplyActions>) {
          if (c.robot < 0) fail("negative robot id");
          for (const Action& a : c.actions) check_action(a);
        }
        if constexpr (std::is_same_v<T, live::StepN>)
          if (c.steps < 1 || c.steps > live::kMaxStepsPerCommand) fail("step count out of range");
        if constexpr (std::is_same_v<T, live::SetSpeed>)
          if (!(c.factor >= live::kMinSpeed && c.factor <= live::kMaxSpeed) && c.factor != live::kUnlimitedSpeed)
            fail("speed out of range");
        if constexpr (std::is_same_v<T, live::AddGhost>)
          for (const auto& [name, value] : c.params) require_finite(value, "ghost param " + name);
      },
      command);
}

void check_scenario(const Scenario& s) {
  require_finite(s.duration, "duration");
  require_finite(robot_to_json(s.robot->params()), "robot parameters");
  const SimulationConfig& c = s.simulation;
  for (const double x : {c.control_period, c.loop_time_base, c.loop_time_per_rule}) require_finite(x, "simulation");
  check_trajectory(*s.trajectory);
  for (const auto& [name, value] : s.controller_params) require_finite(value, "controller.params." + name);
  require_finite(s.warm_start.learn_for, "warm_start.learn_for");
  if (s.warm_start.rules) require_finite(rule_sets_to_json(*s.warm_start.rules), "warm_start rules");
  for (const TimedChange& tc : s.timeline) {
    require_finite(tc.time, "timeline time");
    for (const Change& change : tc.action.changes) check_change(change);
  }
  for (const ReportWindow& w : s.windows) {
    require_finite(w.from, "window");
    require_finite(w.to, "window");
  }
  require_finite(s.recovery_threshold, "recovery_threshold");
  run_scenario_briefly(s);
}

/// Runs one boundary parser; FieldError (the documented refusal) ends it quietly.
template <class Parse>
void attempt(Parse parse) {
  try {
    parse();
  } catch (const FieldError&) {
  }
}

/// A warm-start "rules_file" must name a file in the seed folder: the fuzzer must not read
/// /dev/zero or a FIFO, which would hang it for reasons outside the parser.
bool rules_files_are_local(const json& j) {
  if (j.is_object())
    if (const auto it = j.find("rules_file"); it != j.end() && it->is_string()) {
      const std::string name = it->get<std::string>();
      if (name.empty() || name.find('/') != std::string::npos || name.find("..") != std::string::npos) return false;
    }
  if (j.is_structured())
    for (const auto& v : j)
      if (!rules_files_are_local(v)) return false;
  return true;
}

/// The command-line boundary: an array of strings is an argument list, each string a vector.
void fuzz_cli(const json& v) {
  if (v.is_string()) {
    attempt([&] { require_finite(parse_vec3_argument(v.get<std::string>(), "--d", 1.0), "--d"); });
    return;
  }
  if (!v.is_array() || v.empty()) return;
  std::vector<std::string> args;
  for (const auto& a : v) {
    if (!a.is_string()) return;
    args.push_back(a.get<std::string>());
  }
  attempt([&] {
    const CliOptions options(args, {"d", "dd", "tau", "payload", "tool", "from", "robot", "out"});
    for (const char* name : {"d", "dd", "tau", "tool", "from"})
      if (const auto value = options.get(name)) require_finite(parse_vec3_argument(*value, name, 10.0), name);
  });
}

/// The HTTP request target parser (net): a decoded path and query never hold a NUL byte.
void fuzz_target(const std::string& text) {
  std::string path, decoded;
  std::map<std::string, std::string> query;
  if (net::parse_target(text, path, query)) {
    if (path.empty() || path[0] != '/') fail("request path not absolute: " + path);
    for (const auto& [k, val] : query)
      if (k.find('\0') != std::string::npos || val.find('\0') != std::string::npos) fail("NUL in a decoded query");
  }
  if (net::percent_decode(text, decoded, true) && decoded.find('\0') != std::string::npos) fail("NUL decoded");
}

/// Live commands and timeline actions keyed by the members of an object: {"payload": 2} is the
/// action payload, {"step": {"steps": 3}} the REST body of op step; the object itself is also a
/// socket message {"op": …}.
void fuzz_members(const json& v) {
  static const RobotModel robot;
  const ActionContext context{&robot, "dgfnc", 0.5};
  attempt([&] { check_command(live::parse_command(v, context)); });
  attempt([&] {
    const ControllerChoice c = parse_controller_choice(v, "controller");
    for (const auto& [name, value] : c.params) require_finite(value, "controller.params." + name);
  });
  for (auto member = v.begin(); member != v.end(); ++member) {
    const std::string& key = member.key();
    const json& value = member.value();
    for (std::string_view op : live::command_ops())
      if (key == op) attempt([&] { check_command(live::parse_command(op, value, context, "body")); });
    for (std::string_view action : action_keys())
      if (key == action) attempt([&] { check_action(parse_action(action, value, key, context)); });
  }
}

/// Every JSON entry point on one value.
void fuzz_value(const json& v, bool files_ok) {
  if (files_ok) attempt([&] { check_scenario(parse_scenario(v, PSPLAB_FUZZ_SEED_DIR)); });
  attempt([&] { check_trajectory(*parse_trajectory(v, "trajectory")); });
  attempt([&] { check_change(parse_trajectory_change(v, "trajectory")); });
  attempt([&] { check_disturbance(parse_disturbance(v, "disturbance", 0.5)); });
  attempt([&] { require_finite(robot_to_json(robot_from_json(v, "robot").params()), "robot"); });
  attempt([&] {
    const auto rules = parse_rule_sets(v, "rules");
    require_finite(rule_sets_to_json(rules), "rules");
    Simulation sim(std::make_shared<const RobotModel>(), SimulationConfig{},
                   parse_trajectory(json{{"kind", "circle"}}, "t"));
    sim.apply(SetControllerParam{"r_max", 200, -1});  // room for any rule count the parser allows
    sim.apply(LoadRules{rules});  // a ParamError here: the parser accepted rules no controller loads
    run_steps(sim);
  });
  attempt([&] {
    const SimulationCheckpoint checkpoint = checkpoint_from_json(v, "checkpoint");
    Simulation sim(std::make_shared<const RobotModel>(checkpoint.robot), checkpoint);  // or SimulationError
    run_steps(sim);
  });
  if (v.is_object()) fuzz_members(v);
  if (v.is_string()) fuzz_target(v.get<std::string>());
  fuzz_cli(v);
}

}  // namespace
}  // namespace psplab

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using psplab::json;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  psplab::attempt([&] { psplab::require_finite(psplab::parse_vec3_argument(std::string(text), "--d", 1.0), "--d"); });

  if (size < 512) psplab::fuzz_target(std::string(text));
  // Every entry point (REST bodies, socket messages, files) refuses deeper inputs before parsing.
  if (psplab::nests_deeper_than(text, psplab::kMaxJsonDepth)) return 0;
  const json root = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) return 0;
  const bool files_ok = psplab::rules_files_are_local(root);
  std::deque<const json*> pending{&root};  // breadth-first: the root, then its parts
  for (std::size_t n = 0; n < psplab::kMaxNodes && !pending.empty(); ++n) {
    const json& v = *pending.front();
    pending.pop_front();
    psplab::fuzz_value(v, files_ok);
    if (v.is_structured())
      for (const auto& child : v) pending.push_back(&child);
  }
  return 0;
}
