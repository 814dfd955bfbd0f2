#include "server/scenario.hpp"

#include <fstream>

#include "server/json_input.hpp"
#include "server/robot_json.hpp"

namespace psplab {
namespace {

using nlohmann::json;

const json& at(const json& object, const std::string& key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(join_path(path, key), "is required");
  return *it;
}

template <class Read>
void optional_field(const json& object, const std::string& key, const std::string& path, Read read) {
  if (const auto it = object.find(key); it != object.end()) read(*it, join_path(path, key));
}

/// Runs a trajectory constructor, turning its TrajectoryError into an InputError under `path`.
template <class T, class P>
std::shared_ptr<const Trajectory> build(const P& params, const std::string& path) {
  try {
    return std::make_shared<const T>(params);
  } catch (const TrajectoryError& e) {
    const std::string& field = e.field();
    const auto dot = field.find('.');
    throw InputError(join_path(path, dot == std::string::npos ? field : field.substr(dot + 1)), e.reason());
  }
}

std::shared_ptr<const Trajectory> parse_shape(const json& j, const std::string& kind, const std::string& path) {
  auto num = [](double& target) { return [&target](const json& v, const std::string& p) { target = read_number(v, p); }; };
  auto vec = [](Vec3& target) { return [&target](const json& v, const std::string& p) { target = read_vec3(v, p); }; };
  auto flag = [](bool& target) { return [&target](const json& v, const std::string& p) { target = read_bool(v, p); }; };
  if (kind == "circle") {
    require_keys(j, path, {"kind", "ramp_in", "centre", "radius", "period", "phase", "clockwise"});
    CircleParams p;
    optional_field(j, "centre", path, vec(p.centre));
    optional_field(j, "radius", path, num(p.radius));
    optional_field(j, "period", path, num(p.period));
    optional_field(j, "phase", path, num(p.phase));
    optional_field(j, "clockwise", path, flag(p.clockwise));
    return build<Circle>(p, path);
  }
  if (kind == "helix") {
    require_keys(j, path, {"kind", "ramp_in", "centre_xy", "radius", "period", "phase", "clockwise", "z_start",
                           "rise", "turns", "after"});
    HelixParams p;
    optional_field(j, "centre_xy", path, [&](const json& v, const std::string& f) {
      if (!v.is_array() || v.size() != 2) throw InputError(f, "must be an array of 2 numbers");
      p.centre_xy = {read_number(v[0], f + "[0]"), read_number(v[1], f + "[1]")};
    });
    optional_field(j, "radius", path, num(p.radius));
    optional_field(j, "period", path, num(p.period));
    optional_field(j, "phase", path, num(p.phase));
    optional_field(j, "clockwise", path, flag(p.clockwise));
    optional_field(j, "z_start", path, num(p.z_start));
    optional_field(j, "rise", path, num(p.rise));
    optional_field(j, "turns", path, num(p.turns));
    optional_field(j, "after", path, [&](const json& v, const std::string& f) {
      const std::string s = read_string(v, f);
      if (s != "repeat" && s != "hold") throw InputError(f, "must be \"repeat\" or \"hold\", got \"" + s + "\"");
      p.after = s == "repeat" ? HelixEnd::kRepeat : HelixEnd::kHold;
    });
    return build<Helix>(p, path);
  }
  if (kind == "point") {
    require_keys(j, path, {"kind", "ramp_in", "position"});
    PointParams p;
    optional_field(j, "position", path, vec(p.position));
    return build<Point>(p, path);
  }
  if (kind == "waypoints") {
    require_keys(j, path, {"kind", "ramp_in", "start", "points"});
    WaypointsParams p;
    optional_field(j, "start", path, vec(p.start));
    optional_field(j, "points", path, [&](const json& v, const std::string& f) {
      if (!v.is_array()) throw InputError(f, "must be an array of {position, duration, dwell}");
      p.points.clear();
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string e = f + "[" + std::to_string(i) + "]";
        require_keys(v[i], e, {"position", "duration", "dwell"});
        Waypoint w;
        w.position = read_vec3(at(v[i], "position", e), e + ".position");
        w.duration = read_number(at(v[i], "duration", e), e + ".duration");
        optional_field(v[i], "dwell", e, num(w.dwell));
        p.points.push_back(w);
      }
    });
    return build<Waypoints>(p, path);
  }
  if (kind == "figure_eight") {
    require_keys(j, path, {"kind", "ramp_in", "centre", "x_amplitude", "y_amplitude", "period"});
    FigureEightParams p;
    optional_field(j, "centre", path, vec(p.centre));
    optional_field(j, "x_amplitude", path, num(p.x_amplitude));
    optional_field(j, "y_amplitude", path, num(p.y_amplitude));
    optional_field(j, "period", path, num(p.period));
    return build<FigureEight>(p, path);
  }
  std::string kinds;
  for (std::string_view k : trajectory_kinds()) kinds += (kinds.empty() ? "" : ", ") + std::string(k);
  throw InputError(join_path(path, "kind"), "unknown trajectory \"" + kind + "\" (one of: " + kinds + ")");
}

template <class E>
E parse_enum(const json& v, const std::string& path, std::initializer_list<std::pair<const char*, E>> names) {
  const std::string s = read_string(v, path);
  std::string list;
  for (const auto& [name, value] : names) {
    if (s == name) return value;
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  throw InputError(path, "must be one of " + list + ", got \"" + s + "\"");
}

SimulationConfig parse_simulation(const json& j, const std::string& path) {
  require_keys(j, path, {"control_period", "substeps", "integrator", "loop_timing", "noise_seed",
                         "loop_time_base", "loop_time_per_rule"});
  SimulationConfig c;
  optional_field(j, "control_period", path, [&](const json& v, const std::string& f) { c.control_period = read_number(v, f, 1e-4, 0.1); });
  optional_field(j, "substeps", path, [&](const json& v, const std::string& f) {
    c.substeps = static_cast<int>(read_number(v, f, 1, 100));
    if (c.substeps != v.get<double>()) throw InputError(f, "must be a whole number in [1, 100]");
  });
  optional_field(j, "integrator", path, [&](const json& v, const std::string& f) {
    c.integrator = parse_enum<Integrator>(v, f, {{"rk4", Integrator::rk4}, {"semi_implicit_euler", Integrator::semi_implicit_euler}});
  });
  optional_field(j, "loop_timing", path, [&](const json& v, const std::string& f) {
    c.loop_timing = parse_enum<LoopTiming>(v, f, {{"modelled", LoopTiming::modelled}, {"measured", LoopTiming::measured}});
  });
  optional_field(j, "noise_seed", path, [&](const json& v, const std::string& f) {
    if (!v.is_number_unsigned()) throw InputError(f, "must be a non-negative integer");
    c.noise_seed = v.get<std::uint64_t>();
  });
  optional_field(j, "loop_time_base", path, [&](const json& v, const std::string& f) { c.loop_time_base = read_number(v, f, 0, 1); });
  optional_field(j, "loop_time_per_rule", path, [&](const json& v, const std::string& f) { c.loop_time_per_rule = read_number(v, f, 0, 1); });
  return c;
}

/// Validates one controller parameter against the kind's own table (ParamError → InputError).
void check_controller_param(JointController& probe, const std::string& name, double value, const std::string& path) {
  try {
    probe.set_param(name, value);
  } catch (const ParamError& e) {
    const std::string what = e.what(), prefix = e.field() + ": ";
    throw InputError(path, what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
  }
}

TimedChange parse_timeline_entry(const json& j, const std::string& path, const Scenario& s) {
  if (!j.is_object()) throw InputError(path, "must be an object {\"time\": s, <action>: …}");
  TimedChange tc;
  tc.time = read_number(at(j, "time", path), join_path(path, "time"), 0.0, s.duration);
  if (j.size() != 2) throw InputError(path, "needs \"time\" and exactly one action");
  for (const auto& [key, v] : j.items()) {
    if (key == "time") continue;
    const std::string f = join_path(path, key);
    tc.action = key;
    if (key == "disturbance") {
      tc.change = AddDisturbance{parse_disturbance(v, f, tc.time)};
      tc.perturbs = true;
    } else if (key == "clear_disturbances") {
      tc.change = ClearDisturbances{};
    } else if (key == "payload") {
      tc.change = SetPayload{read_number(v, f, 0.0, 20.0)};
      tc.perturbs = true;
    } else if (key == "friction") {
      require_keys(v, f, {"viscous", "coulomb"});
      tc.change = SetFriction{read_number(at(v, "viscous", f), f + ".viscous", 0, 1),
                              read_number(at(v, "coulomb", f), f + ".coulomb", 0, 1)};
      tc.perturbs = true;
    } else if (key == "fault") {
      const Vec3 factor = read_vec3(v, f);
      for (int i = 0; i < 3; ++i)
        if (factor[i] < 0 || factor[i] > 1) throw InputError(f, "each factor must be in [0, 1]");
      tc.change = SetFault{factor};
      tc.perturbs = true;
    } else if (key == "noise") {
      require_keys(v, f, {"angle_std", "rate_std"});
      SensorNoise n;
      optional_field(v, "angle_std", f, [&](const json& x, const std::string& p) { n.angle_std = read_number(x, p, 0, 10); });
      optional_field(v, "rate_std", f, [&](const json& x, const std::string& p) { n.rate_std = read_number(x, p, 0, 1000); });
      tc.change = SetSensorNoise{n};
    } else if (key == "trajectory") {
      tc.change = SetTrajectory{parse_trajectory(v, f)};
    } else if (key == "controller") {
      const std::string kind = read_string(v, f);
      try {
        make_controller(kind);
      } catch (const ParamError& e) {
        throw InputError(f, e.what());
      }
      tc.change = SetController{kind};
    } else if (key == "controller_param") {
      require_keys(v, f, {"name", "value", "joint"});
      SetControllerParam c{read_string(at(v, "name", f), f + ".name"), read_number(at(v, "value", f), f + ".value"), -1};
      optional_field(v, "joint", f, [&](const json& x, const std::string& p) { c.joint = static_cast<int>(read_number(x, p, -1, 2)); });
      auto probe = make_controller(s.controller);
      check_controller_param(*probe, c.name, c.value, f);
      tc.change = c;
    } else {
      throw InputError(f, "unknown action (one of: disturbance, clear_disturbances, payload, friction, fault, noise, "
                          "trajectory, controller, controller_param)");
    }
  }
  return tc;
}

}  // namespace

std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& path) {
  if (!j.is_object()) throw InputError(path, "must be an object with a \"kind\"");
  const std::string kind = read_string(at(j, "kind", path), join_path(path, "kind"));
  auto shape = parse_shape(j, kind, path);
  const auto ramp = j.find("ramp_in");
  if (ramp == j.end()) return shape;
  const double ramp_time = read_number(*ramp, join_path(path, "ramp_in"), 0.0, 3600.0);
  if (ramp_time == 0.0) return shape;
  return std::make_shared<const RampIn>(shape->clone(), ramp_time);
}

Disturbance parse_disturbance(const json& j, const std::string& path, double start) {
  require_keys(j, path, {"channel", "profile", "duration", "force", "moment", "torque", "frequency"});
  Disturbance d;
  d.start = start;
  d.channel = parse_enum<DisturbanceChannel>(at(j, "channel", path), join_path(path, "channel"),
                                             {{"platform_wrench", DisturbanceChannel::platform_wrench},
                                              {"tool_force", DisturbanceChannel::tool_force},
                                              {"motor_torque", DisturbanceChannel::motor_torque}});
  d.profile = parse_enum<DisturbanceProfile>(at(j, "profile", path), join_path(path, "profile"),
                                             {{"impulse", DisturbanceProfile::impulse},
                                              {"step", DisturbanceProfile::step},
                                              {"sine", DisturbanceProfile::sine}});
  d.duration = d.profile == DisturbanceProfile::impulse ? 0.05 : std::numeric_limits<double>::infinity();
  optional_field(j, "duration", path, [&](const json& v, const std::string& f) { d.duration = read_number(v, f, 1e-4, 1e6); });
  const bool torque = d.channel == DisturbanceChannel::motor_torque;
  const char* amplitude = torque ? "torque" : "force";
  if (j.contains(torque ? "force" : "torque"))
    throw InputError(join_path(path, torque ? "force" : "torque"),
                     std::string("does not apply to channel ") + std::string(to_string(d.channel)) + " (use \"" + amplitude + "\")");
  d.force = read_vec3(at(j, amplitude, path), join_path(path, amplitude));
  const double limit = torque ? 10.0 : 1000.0;
  if (d.force.cwiseAbs().maxCoeff() > limit)
    throw InputError(join_path(path, amplitude), "each component must be within ±" + std::to_string(static_cast<int>(limit)) +
                                                     (torque ? " N·m" : " N"));
  optional_field(j, "moment", path, [&](const json& v, const std::string& f) {
    if (d.channel != DisturbanceChannel::platform_wrench) throw InputError(f, "only for channel platform_wrench");
    d.moment = read_vec3(v, f);
    if (d.moment.cwiseAbs().maxCoeff() > 100.0) throw InputError(f, "each component must be within ±100 N·m");
  });
  optional_field(j, "frequency", path, [&](const json& v, const std::string& f) { d.frequency = read_number(v, f, 1e-3, 500); });
  return d;
}

std::array<RuleSet, 3> parse_rule_sets(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) throw InputError(path, "must be an array of 3 rule sets (one per joint)");
  std::array<RuleSet, 3> sets;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string p = path + "[" + std::to_string(k) + "]";
    require_keys(j[k], p, {"integral", "rules"});
    optional_field(j[k], "integral", p, [&](const json& v, const std::string& f) { sets[k].integral = read_number(v, f); });
    const json& rules = at(j[k], "rules", p);
    if (!rules.is_array()) throw InputError(p + ".rules", "must be an array");
    for (std::size_t r = 0; r < rules.size(); ++r) {
      const std::string rp = p + ".rules[" + std::to_string(r) + "]";
      require_keys(rules[r], rp, {"centre", "width", "weight", "firing", "significance"});
      FuzzyRule rule;
      for (const char* key : {"centre", "width"}) {
        const json& v = at(rules[r], key, rp);
        if (!v.is_array() || v.size() != 2) throw InputError(rp + "." + key, "must be an array of 2 numbers");
        auto& target = std::string(key) == "centre" ? rule.centre : rule.width;
        target = {read_number(v[0], rp + "." + key + "[0]"), read_number(v[1], rp + "." + key + "[1]")};
      }
      rule.weight = read_number(at(rules[r], "weight", rp), rp + ".weight");
      optional_field(rules[r], "significance", rp, [&](const json& v, const std::string& f) { rule.significance = read_number(v, f, 0, 1); });
      sets[k].rules.push_back(rule);
    }
  }
  return sets;
}

json rule_sets_to_json(const std::array<RuleSet, 3>& sets) {
  json out = json::array();
  for (const RuleSet& s : sets) {
    json rules = json::array();
    for (const FuzzyRule& r : s.rules)
      rules.push_back({{"centre", r.centre}, {"width", r.width}, {"weight", r.weight}, {"significance", r.significance}});
    out.push_back({{"integral", s.integral}, {"rules", rules}});
  }
  return out;
}

Scenario parse_scenario(const json& j, const std::filesystem::path& base_dir) {
  require_keys(j, "", {"name", "description", "duration", "robot", "simulation", "trajectory", "controller",
                       "warm_start", "timeline", "output"});
  Scenario s;
  optional_field(j, "name", "", [&](const json& v, const std::string& f) { s.name = read_string(v, f); });
  optional_field(j, "description", "", [&](const json& v, const std::string& f) { s.description = read_string(v, f); });
  s.duration = read_number(at(j, "duration", ""), "duration", 1e-3, 3600.0);
  s.robot = std::make_shared<const RobotModel>(j.contains("robot") ? robot_from_json(j["robot"], "robot") : RobotModel{});
  if (j.contains("simulation")) s.simulation = parse_simulation(j["simulation"], "simulation");
  s.trajectory = parse_trajectory(at(j, "trajectory", ""), "trajectory");
  if (const auto bad = find_unreachable(*s.robot, *s.trajectory)) {
    std::ostringstream os;
    os << "leaves the workspace first at t = " << bad->time << " s, tool point [" << bad->point.x() << ", "
       << bad->point.y() << ", " << bad->point.z() << "] m (" << to_string(bad->reason) << ")";
    throw InputError("trajectory", os.str());
  }

  const json& controller = at(j, "controller", "");
  require_keys(controller, "controller", {"kind", "params"});
  s.controller = read_string(at(controller, "kind", "controller"), "controller.kind");
  std::unique_ptr<JointController> probe;
  try {
    probe = make_controller(s.controller);
  } catch (const ParamError& e) {
    throw InputError("controller.kind", e.what());
  }
  if (const auto params = controller.find("params"); params != controller.end()) {
    if (!params->is_object()) throw InputError("controller.params", "must be an object {name: value}");
    for (const auto& [name, v] : params->items()) {
      const std::string f = "controller.params." + name;
      const double value = read_number(v, f);
      check_controller_param(*probe, name, value, f);
      s.controller_params.emplace_back(name, value);
    }
  }

  if (const auto ws = j.find("warm_start"); ws != j.end()) {
    require_keys(*ws, "warm_start", {"learn_for", "rules_file", "reset_integral"});
    if (ws->contains("learn_for") == ws->contains("rules_file"))
      throw InputError("warm_start", "needs exactly one of learn_for (s) or rules_file (path)");
    optional_field(*ws, "learn_for", "warm_start", [&](const json& v, const std::string& f) { s.warm_start.learn_for = read_number(v, f, 1e-3, 3600); });
    optional_field(*ws, "rules_file", "warm_start", [&](const json& v, const std::string& f) {
      const std::filesystem::path file = base_dir / read_string(v, f);
      std::ifstream in(file);
      if (!in) throw InputError(f, "cannot open '" + file.string() + "'");
      const json rules = json::parse(in, nullptr, false);
      if (rules.is_discarded()) throw InputError(f, "'" + file.string() + "' is not valid JSON");
      s.warm_start.rules = parse_rule_sets(rules, f);
    });
    optional_field(*ws, "reset_integral", "warm_start", [&](const json& v, const std::string& f) { s.warm_start.reset_integral = read_bool(v, f); });
    if (s.controller != "dgfnc" && s.controller != "sofnn")
      throw InputError("warm_start", "needs a rule-based controller (dgfnc or sofnn), not " + s.controller);
  }

  if (const auto tl = j.find("timeline"); tl != j.end()) {
    if (!tl->is_array()) throw InputError("timeline", "must be an array");
    for (std::size_t i = 0; i < tl->size(); ++i)
      s.timeline.push_back(parse_timeline_entry((*tl)[i], "timeline[" + std::to_string(i) + "]", s));
  }

  s.windows = {{"start", 0.0, std::min(1.0, s.duration)}, {"all", 0.0, s.duration}};
  if (const auto out = j.find("output"); out != j.end()) {
    require_keys(*out, "output", {"decimation", "windows", "recovery_threshold"});
    optional_field(*out, "decimation", "output", [&](const json& v, const std::string& f) {
      const double d = read_number(v, f, 1, 1e6);
      if (d != static_cast<int>(d)) throw InputError(f, "must be a whole number in [1, 1000000]");
      s.decimation = static_cast<int>(d);
    });
    optional_field(*out, "recovery_threshold", "output", [&](const json& v, const std::string& f) { s.recovery_threshold = read_number(v, f, 0, 1); });
    optional_field(*out, "windows", "output", [&](const json& v, const std::string& f) {
      if (!v.is_array()) throw InputError(f, "must be an array of {name, from, to}");
      s.windows.clear();
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string w = f + "[" + std::to_string(i) + "]";
        require_keys(v[i], w, {"name", "from", "to"});
        ReportWindow rw{read_string(at(v[i], "name", w), w + ".name"),
                        read_number(at(v[i], "from", w), w + ".from", 0, s.duration),
                        read_number(at(v[i], "to", w), w + ".to", 0, s.duration)};
        if (!(rw.from < rw.to)) throw InputError(w + ".to", "must be greater than from");
        s.windows.push_back(rw);
      }
    });
  }
  return s;
}

Scenario load_scenario(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError("scenario", "cannot open '" + file.string() + "'");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError("scenario", "'" + file.string() + "' is not valid JSON: " + e.what());
  }
  return parse_scenario(j, file.parent_path());
}

}  // namespace psplab
