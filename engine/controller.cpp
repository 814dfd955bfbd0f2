#include "engine/controller.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "engine/dgfnc.hpp"
#include "engine/pid.hpp"
#include "engine/sliding_mode.hpp"
#include "engine/sofnn.hpp"

namespace psplab {

namespace {

// Shortest round-trip text of a number, for error messages.
std::string number_text(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return {buffer.data(), result.ptr};
}

// "[0, 1000]", "(0, 1)" ...
std::string range_text(const ParamSpec& spec) {
  return (spec.min_exclusive ? "(" : "[") + number_text(spec.min) + ", " + number_text(spec.max) +
         (spec.max_exclusive ? ")" : "]");
}

bool in_range(const ParamSpec& spec, double value) {
  const bool above_min = spec.min_exclusive ? value > spec.min : value >= spec.min;
  const bool below_max = spec.max_exclusive ? value < spec.max : value <= spec.max;
  return above_min && below_max;
}

constexpr std::array<std::string_view, 4> kKinds{"dgfnc", "pid", "smc", "sofnn"};

constexpr std::array<ControllerPreset, 1> kDefaultPresets{{{"default", "every parameter at its default", {}}}};
constexpr std::array<ControllerPreset, 2> kDgfncPresets{
    {{"default", "psplab's defaults: the paper's controller with robust adaptation (docs/dgfnc-interaction.md)", {}},
     {"paper", "the paper's controller: its constants, the gains of the first release, every robust modification off",
      kDgfncPaperSettings}}};

}  // namespace

ControlOutput JointController::update(const JointSignals& in) {
  events_.clear();
  ControlOutput out;
  out.error = in.angle_ref - in.angle;
  out.error_rate = in.rate_ref - in.rate;
  const bool winds_up = params_.anti_windup != 0 && out.error * last_clip_ > 0;  // deeper into the clip
  if (!winds_up) integral_ += out.error * in.period;
  control(in, out);
  const double command = out.u_fnn + out.u_smc;
  out.torque = std::clamp(command, -params_.torque_max, params_.torque_max);
  out.saturated = std::abs(command) > params_.torque_max;
  last_clip_ = out.saturated ? (command > 0 ? 1 : -1) : 0;
  if (out.saturated) emit(ControllerEventKind::saturated, -1);
  return out;
}

void JointController::reset() {
  integral_ = initial_integral_;
  last_clip_ = 0;
  events_.clear();
}

std::size_t JointController::index_of(std::string_view name) const {
  const auto found =
      std::find_if(specs_.begin(), specs_.end(), [name](const ParamSpec& spec) { return spec.name == name; });
  if (found == specs_.end()) {
    throw ParamError(std::string(name), "unknown parameter for controller '" + std::string(kind()) + "'");
  }
  return static_cast<std::size_t>(found - specs_.begin());
}

double JointController::param(std::string_view name) const { return params_.*members_[index_of(name)]; }

void JointController::validate_param(std::string_view name, double value) const {
  const ParamSpec& spec = specs_[index_of(name)];
  if (!std::isfinite(value) || !in_range(spec, value) || (spec.integer && std::trunc(value) != value)) {
    throw ParamError(std::string(name), std::string("must be ") + (spec.integer ? "an integer" : "a number") + " in " +
                                            range_text(spec) + ", got " + number_text(value));
  }
  check_param(spec, value);
}

void JointController::set_param(std::string_view name, double value) {
  validate_param(name, value);
  params_.*members_[index_of(name)] = value;
}

void JointController::load_rules(const RuleSet& set) {
  check_rule_set(set);
  take_rules(set, set);
}

void JointController::check_rules(std::span<const FuzzyRule> rules) const {
  if (!rules.empty()) {
    throw ParamError(
        "rules", "controller '" + std::string(kind()) + "' has no fuzzy rules, got " + std::to_string(rules.size()));
  }
}

void JointController::check_rule_set(const RuleSet& set) const {
  check_rules(set.rules);
  if (!std::isfinite(set.integral)) {
    throw ParamError("integral", "must be finite, got " + number_text(set.integral));
  }
}

void JointController::take_rules(const RuleSet& current, const RuleSet& initial) {
  integral_ = current.integral;
  initial_integral_ = initial.integral;
}

ControllerState JointController::state() const {
  ControllerState s{.kind = std::string(kind()),
                    .params = {},
                    .learned = export_rules(),
                    .initial = {{}, initial_integral_},
                    .last_clip = last_clip_,
                    .events = events_};
  for (std::size_t i = 0; i < specs_.size(); ++i) s.params.emplace_back(specs_[i].name, param_at(i));
  return s;
}

void JointController::restore(const ControllerState& state) {
  // Every parameter once: a state that leaves one out would silently keep its default.
  for (const ParamSpec& spec : specs_) {
    const auto given = std::count_if(state.params.begin(), state.params.end(),
                                     [&](const auto& param) { return param.first == spec.name; });
    if (given != 1)
      throw ParamError("params." + std::string(spec.name), given == 0 ? "is missing" : "is given more than once");
  }
  const auto within = [](const std::string& parent, const auto& check) {
    try {
      check();
    } catch (const ParamError& e) {
      throw ParamError(parent + "." + e.field(), e.reason());
    }
  };
  for (const auto& param : state.params) within("params", [&] { set_param(param.first, param.second); });
  within("learned", [&] { check_rule_set(state.learned); });
  within("initial", [&] { check_rule_set(state.initial); });
  if (state.last_clip < -1 || state.last_clip > 1)
    throw ParamError("last_clip", "must be -1, 0 or 1, got " + std::to_string(state.last_clip));
  for (std::size_t i = 0; i < state.events.size(); ++i)
    if (state.events[i].rule < -1)
      throw ParamError("events[" + std::to_string(i) + "].rule", "must be >= -1 (-1: no rule)");
  take_rules(state.learned, state.initial);
  last_clip_ = state.last_clip;
  events_ = state.events;
}

std::unique_ptr<JointController> make_controller(std::string_view kind) {
  if (kind == "dgfnc") return std::make_unique<Dgfnc>();
  if (kind == "pid") return std::make_unique<Pid>();
  if (kind == "smc") return std::make_unique<SlidingMode>();
  if (kind == "sofnn") return std::make_unique<Sofnn>();
  std::string known;
  for (const std::string_view name : kKinds) known += (known.empty() ? "" : ", ") + std::string(name);
  throw ParamError("kind", "unknown controller '" + std::string(kind) + "' (known: " + known + ")");
}

std::unique_ptr<JointController> make_controller(const ControllerState& state) {
  auto controller = make_controller(state.kind);
  controller->restore(state);
  return controller;
}

std::span<const std::string_view> controller_kinds() { return kKinds; }

std::span<const ControllerPreset> controller_presets(std::string_view kind) {
  if (kind == "dgfnc") return kDgfncPresets;
  make_controller(kind);  // throws for an unknown kind
  return kDefaultPresets;
}

std::vector<std::pair<std::string, double>> preset_values(std::string_view kind, std::string_view name) {
  const std::span<const ControllerPreset> presets = controller_presets(kind);
  const auto preset =
      std::find_if(presets.begin(), presets.end(), [name](const ControllerPreset& p) { return p.name == name; });
  if (preset == presets.end()) {
    std::string known;
    for (const ControllerPreset& p : presets) known += (known.empty() ? "" : ", ") + std::string(p.name);
    throw ParamError("preset", "unknown preset '" + std::string(name) + "' for controller '" + std::string(kind) +
                                   "' (known: " + known + ")");
  }
  std::vector<std::pair<std::string, double>> values;
  for (const ParamSpec& spec : make_controller(kind)->param_specs()) {
    if (spec.name == kTorqueMaxParam.spec.name) continue;  // the motor's limit, set from the robot model
    double value = spec.default_value;
    for (const ParamSetting& s : preset->settings)
      if (s.name == spec.name) value = s.value;
    values.emplace_back(spec.name, value);
  }
  return values;
}

}  // namespace psplab
