#pragma once
// The per-joint controller interface (docs/model.md §5): one MISO controller per motor, in motor-angle
// space. The closed-loop simulation owns three JointController objects (one per motor), feeds
// each a JointSignals every control period and applies the returned torque (zero-order hold).
//
// Every kind shares, in JointController::update():
//   1. e = Θ_ref − Θ, ė = Θ̇_ref − Θ̇, and the integral I += e·period (updated first, then used);
//   2. the kind's control law (control()), which reports its parts u_fnn and u_smc and s;
//   3. torque = clamp(u_fnn + u_smc, ±torque_max), with a `saturated` event when it clips.
// Parameters are a table of {ParamSpec, member of ControllerParams} per kind, so that
// param_specs(), param() and set_param() all come from one place.
#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/field_error.hpp"

namespace psplab {

/// What one joint controller sees each control period (motor-angle space, one motor).
struct JointSignals {
  double angle_ref = 0;  ///< Θ_ref [rad]: reference motor angle.
  double rate_ref = 0;   ///< Θ̇_ref [rad/s]: reference motor rate.
  double accel_ref = 0;  ///< Θ̈_ref [rad/s²]: reference acceleration (available; no kind uses it).
  double angle = 0;      ///< Θ [rad]: measured motor angle.
  double rate = 0;       ///< Θ̇ [rad/s]: measured motor rate.
  double period = 1e-3;  ///< control period [s]; the adaptation laws and ∫e dt use it (explicit Euler).
  double loop_time = 0;  ///< Δt [s] for DGFNC's C_t: run time of the control loop, measured or modelled by the caller.
};

/// What one joint controller commands for one control period, and the terms it was built from.
struct ControlOutput {
  double torque = 0;  ///< command after saturation: clamp(u_fnn + u_smc, ±torque_max) [N·m].
  double u_fnn = 0;   ///< fuzzy-neural part Σ ξ_k Γ_k / h [N·m] (0 for PID and SMC).
  double u_smc = 0;   ///< supervisory part u_H / h (SMC: u_H; PID: the whole linear law) [N·m].
  double s = 0;       ///< sliding surface ė + k1·e + k2·∫e dt [rad/s] (PID: ė + (kp/kd)·e + (ki/kd)·∫e dt).
  double error = 0;   ///< e = Θ_ref − Θ [rad].
  double error_rate = 0;   ///< ė = Θ̇_ref − Θ̇ [rad/s].
  bool saturated = false;  ///< |u_fnn + u_smc| > torque_max, so torque was clipped.
};

/// What happened to a controller's structure or output during one update.
enum class ControllerEventKind {
  rule_added,   ///< a rule was appended; `rule` is its index in rules() after the update.
  rule_pruned,  ///< a rule was deleted (SOFNN); `rule` is its index in rules() before the update.
  saturated,    ///< the torque was clipped at ±torque_max; `rule` is −1.
};

/// One event of the last update.
struct ControllerEvent {
  ControllerEventKind kind;  ///< what happened.
  int rule;                  ///< the rule it concerns (see ControllerEventKind), −1 if none.
  bool operator==(const ControllerEvent&) const = default;
};

/// One Gaussian fuzzy rule over the inputs z = (e, ė).
struct FuzzyRule {
  std::array<double, 2> centre{};  ///< m_1k [rad], m_2k [rad/s]: centre of the membership functions.
  std::array<double, 2> width{};   ///< σ_1k [rad], σ_2k [rad/s]: widths (> 0), not adapted.
  double weight = 0;               ///< ξ_k [N·m]: consequent weight.
  double firing = 0;               ///< Γ_k [-]: firing strength at the last update, in [0, 1].
  double significance = 1;         ///< I_k [-]: SOFNN pruning index in (0, 1]; DGFNC neither reads nor changes it.
  bool operator==(const FuzzyRule&) const = default;
};

/// A controller's learned state: what export_rules() gives and load_rules() takes (warm start).
struct RuleSet {
  std::vector<FuzzyRule> rules;  ///< the rule base, in order (empty for PID and SMC).
  double integral = 0;           ///< ∫e dt [rad·s] of the sliding surface / PID integral.
  bool operator==(const RuleSet&) const = default;
};

/// A controller's complete state, its parameters included: what state() gives and
/// make_controller(const ControllerState&) rebuilds (a checkpoint). The rebuilt controller's updates
/// are bit-identical to the original's.
struct ControllerState {
  std::string kind;  ///< "dgfnc", "pid", "smc" or "sofnn".
  /// Every parameter of the kind (its param_specs(), each once, in any order): name and value in its unit.
  std::vector<std::pair<std::string, double>> params;
  RuleSet learned;    ///< the rules now, with Γ_k of the last update, and ∫e dt now (export_rules()).
  RuleSet initial;    ///< the warm-start set reset() returns to: loaded rules and integral, or none and 0.
  int last_clip = 0;  ///< sign of the last command when it was clipped at ±torque_max (+1 or −1), 0 when not.
  std::vector<ControllerEvent> events;  ///< the events of the last update.
  bool operator==(const ControllerState&) const = default;
};

/// One tunable parameter of a controller kind, as a UI or a configuration file sees it.
struct ParamSpec {
  std::string_view name;       ///< identifier used by param()/set_param(), e.g. "k1".
  std::string_view unit;       ///< SI unit, "-" if dimensionless.
  double min = 0;              ///< lower limit of the range.
  double max = 0;              ///< upper limit of the range.
  double default_value = 0;    ///< value a new controller starts with.
  std::string_view meaning;    ///< one line: what the parameter does.
  bool integer = false;        ///< only whole numbers are accepted.
  bool min_exclusive = false;  ///< the range is open at min: (min, …
  bool max_exclusive = false;  ///< the range is open at max: …, max)
};

/// A parameter or argument a controller refuses: field() is a parameter name, "kind", "preset",
/// "integral", "rules" or "rules[k].<member>"; what() is "<field>: <reason>", e.g.
/// "k1: must be a number in (0, 10000], got 0" or "x: unknown parameter for controller 'dgfnc'".
class ParamError : public FieldError {
 public:
  using FieldError::FieldError;
};

/// Storage for every parameter of every controller kind. Each kind exposes, validates and uses
/// only the subset listed in its parameter table; its values start at that table's defaults.
/// Units, ranges and meanings are in the tables (the ParamSpec constants of each kind's header).
struct ControllerParams {
  double torque_max = 0;  ///< τ_max [N·m]: saturation of the command (all kinds).
  // sliding surface and supervisor (SMC, DGFNC, SOFNN)
  double k1 = 0;              ///< k1 [1/s]: weight of e in s.
  double k2 = 0;              ///< k2 [1/s²]: weight of ∫e dt in s.
  double d1 = 0;              ///< D1 [N·m]: supervisory gain.
  double phi = 0;             ///< φ [rad/s]: boundary-layer width.
  double boundary_layer = 0;  ///< 1: u_H = D1·sat(s/φ); 0: u_H = D1·sgn(s).
  // PID
  double kp = 0;  ///< K_p [N·m/rad].
  double ki = 0;  ///< K_i [N·m/(rad·s)].
  double kd = 0;  ///< K_d [N·m·s/rad].
  // fuzzy-neural part (DGFNC, SOFNN)
  double eta_xi = 0;    ///< η_ξ: learning rate of the weights ξ_k.
  double eta_m = 0;     ///< η_m: learning rate of the centres m_ik.
  double sigma_c = 0;   ///< σ_c: width of a new rule, both inputs.
  double gamma_th = 0;  ///< Γ_th [-]: growth when max Γ_k is below it.
  double e_th = 0;      ///< E_th [rad]: error scale of growth.
  double r_max = 0;     ///< R_max [-]: most rules (integer).
  double h = 0;         ///< h [-]: input gain of the plant model, u = (u_fnn + u_H)/h.
  // DGFNC growth
  double c_th = 0;   ///< C_th [-]: growth threshold on C_add.
  double t_max = 0;  ///< t_max [s]: control-loop time budget of C_t.
  // robust adaptation (DGFNC; each at 0 switches its modification off, as in the paper)
  double xi_max = 0;       ///< ξ_max [N·m]: projection of every weight onto [−ξ_max, ξ_max].
  double centre_max = 0;   ///< [σ]: projection of every centre onto |m_ik| ≤ centre_max·σ_ik.
  double e_leakage = 0;    ///< ν [1/(N·m)]: e-modification, ξ̇_k = η_ξ·Γ_k·(s − ν·|s|·ξ_k).
  double dead_zone = 0;    ///< s_0 [rad/s]: no adaptation of ξ or m while |s| ≤ s_0.
  double anti_windup = 0;  ///< 1: while the command is clipped, ∫e and the adaptation hold in the clipping direction.
  // SOFNN pruning
  double tau_p = 0;        ///< τ_p [-]: significance decay per step of a weakly firing rule.
  double gamma_prune = 0;  ///< Γ_prune [-]: firing below which a rule's significance decays.
  double i_th = 0;         ///< I_th [-]: a rule is deleted when its significance falls below it.
};

/// A parameter table row: the spec and where its value lives.
struct ParamField {
  ParamSpec spec;                    ///< name, unit, range, default, meaning.
  double ControllerParams::*member;  ///< the field of ControllerParams that holds the value.
};

/// One parameter value of a preset.
struct ParamSetting {
  std::string_view name;  ///< a parameter of the kind's table.
  double value = 0;       ///< in the parameter's range.
};

/// A named set of parameter values of one controller kind. Applying it sets every parameter of the
/// kind but torque_max: the listed ones to their value, the others to their default.
struct ControllerPreset {
  std::string_view name;                   ///< e.g. "default", "paper".
  std::string_view meaning;                ///< one line: what the set is for.
  std::span<const ParamSetting> settings;  ///< values that differ from (or pin) the defaults.
};

/// A kind's parameter table, split into the two arrays JointController needs.
template <std::size_t N>
struct ParamTable {
  std::array<ParamSpec, N> specs;                     ///< what param_specs() returns.
  std::array<double ControllerParams::*, N> members;  ///< members[i] holds the value of specs[i].
};

/// Builds a ParamTable at compile time from its rows.
template <class... Fields>
constexpr ParamTable<sizeof...(Fields)> make_param_table(const Fields&... fields) {
  return {{fields.spec...}, {fields.member...}};
}

/// τ_max, a parameter of every kind; the lead sets it from the robot model.
inline constexpr ParamField kTorqueMaxParam{{.name = "torque_max",
                                             .unit = "N·m",
                                             .min = 0,
                                             .max = 100,
                                             .default_value = 0.5,
                                             .meaning = "motor torque limit: the command is clipped at ±torque_max",
                                             .min_exclusive = true},
                                            &ControllerParams::torque_max};

/// One joint's controller. Not thread-safe; copyable only through clone().
class JointController {
 public:
  virtual ~JointController() = default;

  /// "dgfnc", "pid", "smc" or "sofnn".
  virtual std::string_view kind() const = 0;

  /// One control period: errors and integral, control law, saturation (see the file comment).
  /// The events of this update replace those of the previous one.
  ControlOutput update(const JointSignals& in);

  /// Back to the initial state: the loaded warm-start set (rules and integral), or no rules and
  /// integral 0 if none was loaded. Parameters are kept.
  virtual void reset();

  /// This kind's parameters, in table order.
  std::span<const ParamSpec> param_specs() const { return specs_; }
  /// Current value of a parameter; throws ParamError if `name` is not one of param_specs().
  double param(std::string_view name) const;
  /// Current value of param_specs()[index] (no lookup by name).
  double param_at(std::size_t index) const { return params_.*members_[index]; }
  /// Validates (known, finite, in range, integer where integer; r_max not below the rule count)
  /// and stores; throws ParamError naming the field and the limit. Takes effect at the next update.
  void set_param(std::string_view name, double value);
  /// Throws what set_param() would throw, changing nothing (allocates nothing for a good value).
  void validate_param(std::string_view name, double value) const;

  /// The rule base with Γ_k of the last update (empty for PID and SMC).
  virtual std::span<const FuzzyRule> rules() const { return {}; }
  /// Rules and integral, for a warm start or a snapshot.
  virtual RuleSet export_rules() const { return {{}, integral_}; }
  /// Warm start: validates the set (at most r_max rules, all numbers finite, widths > 0, firing in
  /// [0, 1], significance in (0, 1]; no rules at all for PID and SMC), then makes it the current
  /// state and what reset() returns to. Throws ParamError naming the first bad field, changing nothing.
  void load_rules(const RuleSet& set);
  /// Everything that makes this controller's next updates: parameters, rules, integral, warm-start set,
  /// last clip and the last update's events (a checkpoint; make_controller(state()) rebuilds it).
  virtual ControllerState state() const;

  /// Sign of the last command when it was clipped at ±torque_max (+1 or −1), 0 when it was not.
  int last_clip() const { return last_clip_; }

  /// Events of the last update only.
  std::span<const ControllerEvent> events() const { return events_; }

  /// An independent copy with the same parameters and state.
  virtual std::unique_ptr<JointController> clone() const = 0;

 protected:
  template <std::size_t N>
  explicit JointController(const ParamTable<N>& table) : specs_(table.specs), members_(table.members) {
    for (std::size_t i = 0; i < N; ++i) params_.*members_[i] = specs_[i].default_value;
    events_.reserve(kReservedEvents);
  }
  JointController(const JointController&) = default;
  JointController& operator=(const JointController&) = default;

  /// The kind's control law. `out.error` and `out.error_rate` are set and integral() is already
  /// updated for this step; fill u_fnn, u_smc and s. update() sums and saturates.
  virtual void control(const JointSignals& in, ControlOutput& out) = 0;
  /// Extra validation of a value that is already known, finite and in range (throw ParamError).
  virtual void check_param(const ParamSpec& /*spec*/, double /*value*/) const {}
  /// Throws ParamError (field "rules" or "rules[k].<member>") unless this kind may hold `rules`:
  /// PID and SMC hold none.
  virtual void check_rules(std::span<const FuzzyRule> rules) const;
  /// Takes two checked sets: `current` now, `initial` for reset() (the rules and the integral of each).
  virtual void take_rules(const RuleSet& current, const RuleSet& initial);

  const ControllerParams& params() const { return params_; }
  /// ∫e dt [rad·s], including this step's e during control().
  double integral() const { return integral_; }
  /// s = ė + k1·e + k2·∫e dt for this step.
  double surface(const ControlOutput& out, double k1, double k2) const {
    return out.error_rate + k1 * out.error + k2 * integral_;
  }
  void emit(ControllerEventKind kind, int rule) { events_.push_back({kind, rule}); }

 private:
  static constexpr std::size_t kReservedEvents = 8;

  std::size_t index_of(std::string_view name) const;
  /// check_rules() and a finite integral.
  void check_rule_set(const RuleSet& set) const;
  /// Makes `state` this controller's (a fresh one of its kind); throws ParamError naming the field.
  void restore(const ControllerState& state);
  friend std::unique_ptr<JointController> make_controller(const ControllerState& state);

  std::span<const ParamSpec> specs_;
  std::span<double ControllerParams::*const> members_;
  ControllerParams params_;
  double integral_ = 0;
  double initial_integral_ = 0;
  int last_clip_ = 0;
  std::vector<ControllerEvent> events_;
};

/// A new controller of `kind` ("dgfnc", "pid", "smc", "sofnn") with default parameters.
/// Throws ParamError (field "kind") for any other name.
std::unique_ptr<JointController> make_controller(std::string_view kind);

/// A controller in `state` (of another controller's state()): its updates continue bit for bit as
/// that controller's would. Throws ParamError naming the first bad field: "kind", "params.<name>",
/// "learned.rules[k].<member>", "initial.integral", "last_clip", "events[i].rule" …
std::unique_ptr<JointController> make_controller(const ControllerState& state);

/// Every name make_controller accepts, in alphabetical order.
std::span<const std::string_view> controller_kinds();

/// The presets of `kind` ("default" first; DGFNC also has "paper"). Throws ParamError (field "kind")
/// for an unknown kind.
std::span<const ControllerPreset> controller_presets(std::string_view kind);

/// Every parameter of `kind` but torque_max (the motor's limit, which the robot model sets) with its
/// value under preset `name`, in table order. Throws ParamError
/// (field "preset") naming the kind's presets when `name` is not one of them.
std::vector<std::pair<std::string, double>> preset_values(std::string_view kind, std::string_view name);

}  // namespace psplab
