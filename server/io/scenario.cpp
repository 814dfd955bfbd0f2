#include "server/io/scenario.hpp"

#include <algorithm>
#include <array>
#include <fstream>

#include "server/io/action_json.hpp"
#include "server/io/json_input.hpp"
#include "server/io/robot_json.hpp"
#include "server/io/rules_json.hpp"
#include "server/io/scenario_ghosts.hpp"

namespace psplab {
namespace {

using nlohmann::json;

constexpr std::array<std::pair<const char*, Integrator>, 2> kIntegratorNames{
    {{"rk4", Integrator::rk4}, {"semi_implicit_euler", Integrator::semi_implicit_euler}}};
constexpr std::array<std::pair<const char*, LoopTiming>, 2> kLoopTimingNames{
    {{"modelled", LoopTiming::modelled}, {"measured", LoopTiming::measured}}};

/// One entry; `kind` is the controller kind in effect at its time (its params are checked against it).
TimedChange parse_timeline_entry(const json& j, const std::string& path, const Scenario& s, const std::string& kind) {
  if (!j.is_object()) throw InputError(path, "must be an object {\"time\": s, <action>: …}");
  TimedChange tc;
  tc.time = read_number(required_field(j, "time", path), join_path(path, "time"), 0.0, s.duration);
  if (j.size() != 2) throw InputError(path, "needs \"time\" and exactly one action");
  for (const auto& [key, v] : j.items())
    if (key != "time") tc.action = parse_action(key, v, join_path(path, key), {s.robot.get(), kind, tc.time});
  return tc;
}

/// The timeline, parsed in the order the simulation applies it (by time, stable) so that each
/// entry's controller params are checked against the kind in effect then; kept in file order.
std::vector<TimedChange> parse_timeline(const json& tl, const Scenario& s) {
  if (!tl.is_array()) throw InputError("timeline", "must be an array");
  std::vector<std::size_t> order(tl.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
    const std::string path = "timeline[" + std::to_string(i) + "]";
    if (!tl[i].is_object()) throw InputError(path, "must be an object {\"time\": s, <action>: …}");
    read_number(required_field(tl[i], "time", path), join_path(path, "time"), 0.0, s.duration);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return tl[a]["time"].get<double>() < tl[b]["time"].get<double>();
  });
  std::vector<TimedChange> timeline(tl.size());
  std::string kind = s.controller;
  for (std::size_t i : order) {
    timeline[i] = parse_timeline_entry(tl[i], "timeline[" + std::to_string(i) + "]", s, kind);
    for (const Change& c : timeline[i].action.changes)
      if (const auto* set = std::get_if<SetController>(&c)) kind = set->kind;
  }
  return timeline;
}

}  // namespace

Scenario parse_scenario(const json& j, const std::filesystem::path& base_dir) {
  if (!j.is_object()) throw InputError("scenario", "must be a JSON object, got " + j.dump());
  require_keys(j, "",
               {"name", "title", "description", "duration", "robot", "simulation", "trajectory", "controller",
                "warm_start", "timeline", "ghosts", "output"});
  Scenario s;
  optional_field(j, "name", "", [&](const json& v, const std::string& f) { s.name = read_string(v, f); });
  optional_field(j, "title", "", [&](const json& v, const std::string& f) { s.title = read_string(v, f); });
  optional_field(j, "description", "", [&](const json& v, const std::string& f) { s.description = read_string(v, f); });
  s.duration = read_number(required_field(j, "duration", ""), "duration", 1e-3,
                           604800.0);  // up to a week: exported live sessions
  s.robot =
      std::make_shared<const RobotModel>(j.contains("robot") ? robot_from_json(j["robot"], "robot") : RobotModel{});
  if (j.contains("simulation")) s.simulation = parse_simulation_config(j["simulation"], "simulation");
  s.trajectory = parse_reachable_trajectory(required_field(j, "trajectory", ""), "trajectory", *s.robot);
  ControllerChoice controller = parse_controller_choice(required_field(j, "controller", ""), "controller");
  s.controller = std::move(controller.kind);
  s.controller_params = std::move(controller.params);

  if (const auto ws = j.find("warm_start"); ws != j.end()) {
    require_keys(*ws, "warm_start", {"learn_for", "rules_file", "reset_integral"});
    if (ws->contains("learn_for") == ws->contains("rules_file"))
      throw InputError("warm_start", "needs exactly one of learn_for (s) or rules_file (path)");
    optional_field(*ws, "learn_for", "warm_start", [&](const json& v, const std::string& f) {
      s.warm_start.learn_for = read_number(v, f, 1e-3, 3600);
    });
    optional_field(*ws, "rules_file", "warm_start", [&](const json& v, const std::string& f) {
      s.warm_start.rules = parse_rule_sets(read_json_file(base_dir / read_string(v, f), f), f);
    });
    optional_field(*ws, "reset_integral", "warm_start",
                   [&](const json& v, const std::string& f) { s.warm_start.reset_integral = read_bool(v, f); });
    if (s.controller != "dgfnc" && s.controller != "sofnn")
      throw InputError("warm_start", "needs a rule-based controller (dgfnc or sofnn), not " + s.controller);
    if (s.warm_start.rules) {  // the controller's own checks, e.g. no more rules than its r_max
      const auto probe = make_controller(s.controller);
      for (const auto& [name, value] : s.controller_params) probe->set_param(name, value);
      for (std::size_t k = 0; k < 3; ++k) try {
          probe->load_rules((*s.warm_start.rules)[k]);
        } catch (const ParamError& e) {
          throw InputError("warm_start.rules_file", "joint " + std::to_string(k) + ": " + e.what());
        }
    }
  }

  if (const auto tl = j.find("timeline"); tl != j.end()) s.timeline = parse_timeline(*tl, s);
  if (const auto g = j.find("ghosts"); g != j.end()) s.ghosts = parse_scenario_ghosts(*g, "ghosts");

  s.windows = {{"start", 0.0, std::min(1.0, s.duration)}, {"all", 0.0, s.duration}};
  if (const auto out = j.find("output"); out != j.end()) {
    require_keys(*out, "output", {"decimation", "windows", "recovery_threshold"});
    optional_field(*out, "decimation", "output", [&](const json& v, const std::string& f) {
      s.decimation = static_cast<int>(read_integer(v, f, 1, 1'000'000));
    });
    optional_field(*out, "recovery_threshold", "output",
                   [&](const json& v, const std::string& f) { s.recovery_threshold = read_number(v, f, 0, 1); });
    optional_field(*out, "windows", "output", [&](const json& v, const std::string& f) {
      if (!v.is_array()) throw InputError(f, "must be an array of {name, from, to}");
      s.windows.clear();
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string w = f + "[" + std::to_string(i) + "]";
        require_keys(v[i], w, {"name", "from", "to"});
        ReportWindow rw{read_string(required_field(v[i], "name", w), w + ".name"),
                        read_number(required_field(v[i], "from", w), w + ".from", 0, s.duration),
                        read_number(required_field(v[i], "to", w), w + ".to", 0, s.duration)};
        if (!(rw.from < rw.to)) throw InputError(w + ".to", "must be greater than from");
        s.windows.push_back(rw);
      }
    });
  }
  return s;
}

Scenario load_scenario(const std::filesystem::path& file, const std::optional<std::string>& preset) {
  json j = read_json_file(file, "scenario");
  if (preset && j.is_object() && j.contains("controller") && j["controller"].is_object())
    j["controller"]["preset"] = *preset;
  return parse_scenario(j, file.parent_path());
}

SimulationConfig parse_simulation_config(const json& j, const std::string& path) {
  require_keys(j, path,
               {"control_period", "substeps", "one_step", "integrator", "loop_timing", "noise_seed", "loop_time_base",
                "loop_time_per_rule"});
  SimulationConfig c;
  optional_field(j, "control_period", path,
                 [&](const json& v, const std::string& f) { c.control_period = read_number(v, f, 1e-4, 0.1); });
  optional_field(j, "substeps", path, [&](const json& v, const std::string& f) {
    c.substeps = static_cast<int>(read_integer(v, f, 1, 100));
  });
  optional_field(j, "one_step", path, [&](const json& v, const std::string& f) { c.one_step = read_bool(v, f); });
  optional_field(j, "integrator", path, [&](const json& v, const std::string& f) {
    c.integrator = read_enum<Integrator>(v, f, kIntegratorNames);
  });
  optional_field(j, "loop_timing", path, [&](const json& v, const std::string& f) {
    c.loop_timing = read_enum<LoopTiming>(v, f, kLoopTimingNames);
  });
  optional_field(j, "noise_seed", path, [&](const json& v, const std::string& f) {
    if (!v.is_number_unsigned()) throw InputError(f, "must be a non-negative integer");
    c.noise_seed = v.get<std::uint64_t>();
  });
  optional_field(j, "loop_time_base", path,
                 [&](const json& v, const std::string& f) { c.loop_time_base = read_number(v, f, 0, 1); });
  optional_field(j, "loop_time_per_rule", path,
                 [&](const json& v, const std::string& f) { c.loop_time_per_rule = read_number(v, f, 0, 1); });
  return c;
}

json simulation_config_json(const SimulationConfig& c) {
  return {{"control_period", c.control_period},
          {"substeps", c.substeps},
          {"one_step", c.one_step},
          {"integrator", enum_name(c.integrator, kIntegratorNames)},
          {"loop_timing", enum_name(c.loop_timing, kLoopTimingNames)},
          {"noise_seed", c.noise_seed},
          {"loop_time_base", c.loop_time_base},
          {"loop_time_per_rule", c.loop_time_per_rule}};
}

}  // namespace psplab
