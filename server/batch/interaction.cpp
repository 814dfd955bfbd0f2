#include "server/batch/interaction.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "engine/controller.hpp"
#include "server/batch/random_stream.hpp"
#include "server/io/action_json.hpp"
#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

/// Log-uniform in [lo, hi].
double log_uniform(RandomStream& r, double lo, double hi) { return lo * std::pow(hi / lo, r.unit()); }

json push(RandomStream& r, double intensity) {
  const double force = intensity * r.uniform(5, 30);
  const double direction = r.uniform(-std::numbers::pi, std::numbers::pi);
  return {{"disturbance",
           {{"channel", "tool_force"},
            {"profile", "impulse"},
            {"duration", 0.05},
            {"force", {force * std::cos(direction), force * std::sin(direction), 0.0}}}}};
}

/// The gains a "gain" change may scale, by controller kind.
std::vector<std::string> scaled_gains(const std::string& kind) {
  if (kind == "pid") return {"kp", "ki", "kd"};
  return {"k1", "k2", "D1", "eta_xi"};
}

json gain(RandomStream& r, const std::string& kind, std::map<std::string, double>& values) {
  const std::vector<std::string> names = scaled_gains(kind);
  const std::string& name = names[r.index(names.size())];
  double& value = values.at(name);
  const auto probe = make_controller(kind);
  const auto specs = probe->param_specs();
  const auto spec = std::find_if(specs.begin(), specs.end(), [&](const ParamSpec& s) { return s.name == name; });
  value = std::clamp(value * log_uniform(r, 0.5, 2.0), spec->min, spec->max);
  return {{"controller_param", {{"name", name}, {"value", value}}}};
}

json trajectory(RandomStream& r) {
  const double phase = r.uniform(-std::numbers::pi, std::numbers::pi);
  switch (r.index(4)) {
    case 0:
      return {{"kind", "circle"},
              {"centre", {0.0, 0.0, 0.40}},
              {"radius", r.uniform(0.01, 0.04)},
              {"period", r.uniform(3, 8)},
              {"phase", phase},
              {"clockwise", r.unit() < 0.5}};
    case 1:
      return {{"kind", "helix"}, {"radius", r.uniform(0.01, 0.03)}, {"period", r.uniform(3, 8)}, {"phase", phase}};
    case 2:
      return {{"kind", "figure_eight"},
              {"centre", {0.0, 0.0, 0.40}},
              {"x_amplitude", r.uniform(0.01, 0.04)},
              {"y_amplitude", r.uniform(0.005, 0.02)},
              {"period", r.uniform(4, 10)}};
    default:
      return {{"kind", "point"}, {"position", {r.uniform(-0.02, 0.02), r.uniform(-0.02, 0.02), r.uniform(0.38, 0.42)}}};
  }
}

json torque_step(RandomStream& r, double intensity) {
  json torque = {0.0, 0.0, 0.0};
  const std::size_t motor = r.index(3);
  torque[motor] = (r.unit() < 0.5 ? -1 : 1) * intensity * r.uniform(0.002, 0.008);
  return {{"disturbance",
           {{"channel", "motor_torque"}, {"profile", "step"}, {"torque", torque}, {"duration", r.uniform(0.5, 3)}}}};
}

json noise(RandomStream& r) {
  const double level = log_uniform(r, 1, 20);
  return {{"noise", {{"angle_std", level * 1e-4}, {"rate_std", level * 0.01}}}};
}

/// A controller's starting value of every parameter (kind defaults, preset, params).
std::map<std::string, double> start_values(const json& controller, std::string& kind) {
  const ControllerChoice choice = parse_controller_choice(controller, "controller");
  kind = choice.kind;
  std::map<std::string, double> values;
  for (const ParamSpec& spec : make_controller(kind)->param_specs())
    values[std::string(spec.name)] = spec.default_value;
  for (const auto& [name, value] : choice.params) values[name] = value;
  return values;
}

}  // namespace

const std::vector<std::string>& interaction_kinds() {
  static const std::vector<std::string> kinds{"push", "gain", "payload", "trajectory", "torque_step", "noise"};
  return kinds;
}

std::vector<std::string> write_interaction_sequence(json& scenario, std::uint64_t seed, double intensity,
                                                    const json& gains_from) {
  RandomStream r(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL);
  const json& controller = scenario.at("controller");
  const std::string kind = read_string(required_field(controller, "kind", "controller"), "controller.kind");
  std::string scale_kind;
  std::map<std::string, double> values = start_values(gains_from.is_null() ? controller : gains_from, scale_kind);
  if (scale_kind != kind)
    throw InputError("gains_from.kind",
                     "must be the scenario's controller kind \"" + kind + "\", got \"" + scale_kind + "\"");
  if (!scenario.contains("timeline")) scenario["timeline"] = json::array();
  std::vector<std::string> kinds;
  const auto changes = 2 + r.index(3);
  double time = r.uniform(2, 4);
  for (std::size_t i = 0; i < changes; ++i) {
    if (i > 0) time += r.uniform(1, 5);
    const std::string& change = interaction_kinds()[r.index(interaction_kinds().size())];
    json entry = change == "push"          ? push(r, intensity)
                 : change == "gain"        ? gain(r, kind, values)
                 : change == "payload"     ? json{{"payload", intensity * r.uniform(0, 2)}}
                 : change == "trajectory"  ? json{{"trajectory", trajectory(r)}}
                 : change == "torque_step" ? torque_step(r, intensity)
                                           : noise(r);
    entry["time"] = time;
    scenario["timeline"].push_back(std::move(entry));
    kinds.push_back(change);
  }
  const double duration = time + kInteractionSettle;
  scenario["duration"] = duration;
  scenario["output"]["windows"] =
      json::array({{{"name", "end"}, {"from", duration - kInteractionEndWindow}, {"to", duration}}});
  return kinds;
}

}  // namespace psplab
