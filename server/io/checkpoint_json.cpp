#include "server/io/checkpoint_json.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "engine/fuzzy_rules.hpp"
#include "engine/overloaded.hpp"
#include "engine/trajectory_blend.hpp"
#include "server/io/action_json.hpp"
#include "server/io/disturbance_json.hpp"
#include "server/io/json_input.hpp"
#include "server/io/robot_json.hpp"
#include "server/io/rules_json.hpp"
#include "server/io/scenario.hpp"
#include "server/io/trajectory_json.hpp"

namespace psplab {
namespace {

using nlohmann::json;

constexpr std::int64_t kMaxWhole = std::int64_t{1} << 53;  // the whole numbers a double holds exactly
constexpr std::size_t kMaxEntries = 100'000;               // of a list without a limit of its own (timeline, events)
constexpr int kMaxRules = static_cast<int>(kRMaxParam.spec.max);
constexpr double kInfinity = std::numeric_limits<double>::infinity();

constexpr std::array<std::pair<const char*, Fault>, 3> kFaultNames{{{"non_finite", Fault::non_finite},
                                                                    {"out_of_workspace", Fault::out_of_workspace},
                                                                    {"internal_error", Fault::internal_error}}};
constexpr std::array<std::pair<const char*, Reach>, 5> kReachNames{{{"ok", Reach::ok},
                                                                    {"stroke", Reach::stroke},
                                                                    {"slide", Reach::slide},
                                                                    {"tilt", Reach::tilt},
                                                                    {"not_converged", Reach::not_converged}}};
constexpr std::array<std::pair<const char*, ControllerEventKind>, 3> kEventKindNames{
    {{"rule_added", ControllerEventKind::rule_added},
     {"rule_pruned", ControllerEventKind::rule_pruned},
     {"saturated", ControllerEventKind::saturated}}};

// The vector and number members of the structs written member by member, one table each for
// writing and reading.
template <class S, class T, std::size_t N>
using Members = std::array<std::pair<const char*, T S::*>, N>;

constexpr Members<Sample, Vec3, 10> kSampleVectors{{{"tool_desired", &Sample::tool_desired},
                                                    {"tool_actual", &Sample::tool_actual},
                                                    {"angle_desired", &Sample::angle_desired},
                                                    {"angle_actual", &Sample::angle_actual},
                                                    {"angle_error", &Sample::angle_error},
                                                    {"rate_error", &Sample::rate_error},
                                                    {"torque", &Sample::torque},
                                                    {"u_fnn", &Sample::u_fnn},
                                                    {"u_smc", &Sample::u_smc},
                                                    {"surface", &Sample::surface}}};
constexpr Members<Sample, double, 4> kSampleNumbers{{{"time", &Sample::time},
                                                     {"tool_error", &Sample::tool_error},
                                                     {"loop_time", &Sample::loop_time},
                                                     {"compute_time", &Sample::compute_time}}};
constexpr Members<JointReference, Vec3, 6> kReferenceVectors{
    {{"position", &JointReference::position},
     {"velocity", &JointReference::velocity},
     {"acceleration", &JointReference::acceleration},
     {"angle", &JointReference::angle},
     {"rate", &JointReference::rate},
     {"angular_acceleration", &JointReference::angular_acceleration}}};
constexpr Members<ToolSample, Vec3, 3> kToolVectors{{{"position", &ToolSample::position},
                                                     {"velocity", &ToolSample::velocity},
                                                     {"acceleration", &ToolSample::acceleration}}};
constexpr Members<RobotState, Vec3, 2> kStateVectors{
    {{"position", &RobotState::position}, {"velocity", &RobotState::velocity}}};
constexpr Members<RobotState, double, 1> kStateNumbers{{{"time", &RobotState::time}}};

json member_json(const Vec3& v) { return to_json(v); }
json member_json(double x) { return x; }
void read_member(const json& v, const std::string& path, Vec3& out) { out = read_vec3(v, path); }
void read_member(const json& v, const std::string& path, double& out) { out = read_number(v, path); }

template <class S, class T, std::size_t N>
void write_members(json& j, const S& s, const Members<S, T, N>& members) {
  for (const auto& [name, member] : members) j[name] = member_json(s.*member);
}

template <class S, class T, std::size_t N>
void read_members(const json& j, const std::string& path, S& s, const Members<S, T, N>& members) {
  for (const auto& [name, member] : members)
    read_member(required_field(j, name, path), join_path(path, name), s.*member);
}

std::string element(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

void require_object(const json& j, const std::string& path) {
  if (!j.is_object()) throw InputError(path, "must be an object, got " + j.dump());
}

/// The elements of the array `j`, each read by read(element, its path); at most `limit` of them.
template <class Read>
auto read_list(const json& j, const std::string& path, std::size_t limit, const Read& read) {
  if (!j.is_array()) throw InputError(path, "must be an array, got " + j.dump());
  if (j.size() > limit) throw InputError(path, "at most " + std::to_string(limit) + " entries");
  std::vector<decltype(read(j, path))> out;
  for (std::size_t i = 0; i < j.size(); ++i) out.push_back(read(j[i], element(path, i)));
  return out;
}

/// Three values of one kind, each read by read(value, its path).
template <class T, class Read>
std::array<T, 3> read_triple(const json& j, const std::string& path, const Read& read) {
  if (!j.is_array() || j.size() != 3) throw InputError(path, "must be an array of 3, got " + j.dump());
  return {read(j[0], element(path, 0)), read(j[1], element(path, 1)), read(j[2], element(path, 2))};
}

/// Throws CheckpointError at the first number that is not finite (nlohmann would write it as null).
void require_finite_numbers(const json& j, const std::string& path) {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw CheckpointError(path, "is " + std::to_string(j.get<double>()) + ": JSON holds finite numbers only");
  if (j.is_object())
    for (const auto& [key, value] : j.items()) require_finite_numbers(value, join_path(path, key));
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) require_finite_numbers(j[i], element(path, i));
}

/// Throws unless `given` has exactly the fields `written` has, at every depth: a field the reused
/// readers would default is not missing, and none they would not read is there.
void require_same_fields(const json& given, const json& written, const std::string& path) {
  if (given.is_object() && written.is_object()) {
    for (const auto& [key, value] : written.items()) {
      const auto it = given.find(key);
      if (it == given.end()) throw InputError(join_path(path, key), "is required");
      require_same_fields(*it, value, join_path(path, key));
    }
    for (auto it = given.begin(); it != given.end(); ++it) {
      if (written.contains(it.key())) continue;
      std::string allowed;
      for (auto w = written.begin(); w != written.end(); ++w) allowed += (allowed.empty() ? "" : ", ") + w.key();
      throw InputError(join_path(path, it.key()), "unknown field (allowed: " + allowed + ")");
    }
  } else if (given.is_array() && written.is_array() && given.size() == written.size()) {
    for (std::size_t i = 0; i < given.size(); ++i) require_same_fields(given[i], written[i], element(path, i));
  }
}

// --- trajectories ----------------------------------------------------------------------------

json trajectory_json(const std::shared_ptr<const Trajectory>& t, const std::string& path) {
  if (!t) throw CheckpointError(path, "is missing");
  if (const auto* blend = dynamic_cast<const Transition*>(t.get())) {
    const std::string p = join_path(path, "transition");
    return {{"transition",
             {{"from", trajectory_json(blend->from(), join_path(p, "from"))},
              {"from_time", blend->from_time()},
              {"to", trajectory_json(blend->to(), join_path(p, "to"))},
              {"duration", blend->duration()}}}};
  }
  try {
    return trajectory_to_json(*t);
  } catch (const std::invalid_argument& e) {
    throw CheckpointError(path, e.what());
  }
}

/// A trajectory, or a blend `depth` blends deep.
std::shared_ptr<const Trajectory> read_trajectory(const json& j, const std::string& path, int depth = 0) {
  const auto blend = j.is_object() ? j.find("transition") : j.end();
  if (blend == j.end()) return parse_trajectory(j, path);
  const std::string p = join_path(path, "transition");
  if (depth >= Transition::kMaxDepth)
    throw InputError(p, "blends nest at most " + std::to_string(Transition::kMaxDepth) + " deep");
  require_object(*blend, p);
  auto from = read_trajectory(required_field(*blend, "from", p), join_path(p, "from"), depth + 1);
  auto to = read_trajectory(required_field(*blend, "to", p), join_path(p, "to"), depth + 1);
  const double from_time = read_number(required_field(*blend, "from_time", p), join_path(p, "from_time"));
  const double duration = read_number(required_field(*blend, "duration", p), join_path(p, "duration"));
  try {
    return std::make_shared<const Transition>(std::move(from), from_time, std::move(to), duration);
  } catch (const TrajectoryError& e) {
    throw InputError(join_path(path, e.field()), e.reason());
  }
}

// --- changes, in the timeline actions' vocabulary --------------------------------------------

json held_disturbance_json(const Disturbance& d) {
  json j = disturbance_to_json(d);
  j["start"] = d.start;
  j["id"] = d.id;
  j["started"] = d.started;
  return j;
}

Disturbance read_held_disturbance(const json& j, const std::string& path) {
  require_object(j, path);
  json own = j;  // what parse_disturbance reads
  for (const char* key : {"start", "id", "started"}) own.erase(key);
  Disturbance d = parse_disturbance(own, path, read_number(required_field(j, "start", path), join_path(path, "start")));
  d.id = static_cast<std::uint64_t>(read_integer(required_field(j, "id", path), join_path(path, "id"), 0, kMaxWhole));
  d.started = read_bool(required_field(j, "started", path), join_path(path, "started"));
  return d;
}

/// {<action>: value} that parse_action reads back to `change`; a trajectory change and a disturbance
/// carry what the vocabulary leaves out (see the file comment).
json change_json(const Change& change, const std::string& path) {
  return std::visit(Overloaded{
                        [&](const SetTrajectory& c) -> json {
                          return {{"trajectory", trajectory_json(c.trajectory, join_path(path, "trajectory"))},
                                  {"transition", c.transition}};
                        },
                        [](const SetController& c) -> json {
                          return {{"controller", c.kind}};
                        },
                        [](const SetControllerParam& c) -> json {
                          return {{"controller_param", {{"name", c.name}, {"value", c.value}, {"joint", c.joint}}}};
                        },
                        [](const SetControllerPreset& c) -> json {
                          json preset = {{"preset", c.name}};
                          if (c.joint >= 0) preset["joint"] = c.joint;
                          return {{"controller", preset}};
                        },
                        [](const LoadRules& c) -> json {
                          return {{"rules", rule_sets_to_json(c.rules, RuleFiring::written)}};
                        },
                        [](const AddDisturbance& c) -> json {
                          return {{"disturbance", held_disturbance_json(c.disturbance)}};
                        },
                        [](const RemoveDisturbance& c) -> json {
                          return {{"remove_disturbance", c.id}};
                        },
                        [](const ClearDisturbances&) -> json {
                          return {{"clear_disturbances", true}};
                        },
                        [](const SetPayload& c) -> json {
                          return {{"payload", c.mass}};
                        },
                        [](const SetFriction& c) -> json {
                          return {{"friction", {{"viscous", c.viscous}, {"coulomb", c.coulomb}}}};
                        },
                        [](const SetFault& c) -> json {
                          return {{"fault", to_json(c.factor)}};
                        },
                        [](const SetSensorNoise& c) -> json {
                          return {{"noise", {{"angle_std", c.noise.angle_std}, {"rate_std", c.noise.rate_std}}}};
                        },
                    },
                    change);
}

/// The one change of the action `key` (parse_action's checks, nothing applied).
Change read_action(const std::string& key, const json& value, const std::string& path) {
  Action action = parse_action(key, value, path, {});
  if (action.changes.size() != 1)
    throw InputError(
        path, "must be one change (a kind, a preset or a parameter), got " + std::to_string(action.changes.size()));
  return std::move(action.changes.front());
}

std::pair<double, Change> read_scheduled(const json& j, const std::string& path) {
  require_object(j, path);
  const double time = read_number(required_field(j, "time", path), join_path(path, "time"));
  if (const auto trajectory = j.find("trajectory"); trajectory != j.end()) {
    const double transition =
        read_number(required_field(j, "transition", path), join_path(path, "transition"), 0, 3600);
    return {time, SetTrajectory{read_trajectory(*trajectory, join_path(path, "trajectory")), transition}};
  }
  if (const auto disturbance = j.find("disturbance"); disturbance != j.end())
    return {time, AddDisturbance{read_held_disturbance(*disturbance, join_path(path, "disturbance"))}};
  if (j.size() != 2) throw InputError(path, "needs \"time\" and one change");
  const auto action = j.begin().key() == "time" ? std::next(j.begin()) : j.begin();
  return {time, read_action(action.key(), action.value(), join_path(path, action.key()))};
}

json conditions_json(const PlantConditions& c) {
  json j = json::object();
  for (const Change& change :
       {Change{SetPayload{c.payload_mass}}, Change{SetFriction{c.friction.viscous, c.friction.coulomb}},
        Change{SetFault{c.fault_factor}}, Change{SetSensorNoise{c.noise}}})
    j.update(change_json(change, ""));
  return j;
}

/// The conditions; the friction's smoothing is the model's (`smoothing`), which no change sets.
PlantConditions read_conditions(const json& j, const std::string& path, double smoothing) {
  require_object(j, path);
  const auto change = [&](const char* key) {
    return read_action(key, required_field(j, key, path), join_path(path, key));
  };
  const auto friction = std::get<SetFriction>(change("friction"));
  return {.payload_mass = std::get<SetPayload>(change("payload")).mass,
          .friction = {friction.viscous, friction.coulomb, smoothing},
          .fault_factor = std::get<SetFault>(change("fault")).factor,
          .noise = std::get<SetSensorNoise>(change("noise")).noise};
}

// --- controllers -----------------------------------------------------------------------------

json controller_json(const ControllerState& c) {
  json params = json::object();
  for (const auto& [name, value] : c.params) params[name] = value;
  json events = json::array();
  for (const ControllerEvent& e : c.events)
    events.push_back({{"kind", enum_name(e.kind, kEventKindNames)}, {"rule", e.rule}});
  return {{"kind", c.kind},
          {"params", params},
          {"learned", rule_set_to_json(c.learned, RuleFiring::written)},
          {"initial", rule_set_to_json(c.initial, RuleFiring::written)},
          {"last_clip", c.last_clip},
          {"events", events}};
}

ControllerState read_controller(const json& j, const std::string& path) {
  require_object(j, path);
  const auto at = [&](const char* key) { return join_path(path, key); };
  ControllerState c;
  c.kind = read_string(required_field(j, "kind", path), at("kind"));
  const json& params = required_field(j, "params", path);
  if (!params.is_object()) throw InputError(at("params"), "must be an object {name: value}, got " + params.dump());
  for (const auto& [name, value] : params.items())
    c.params.emplace_back(name, read_number(value, join_path(at("params"), name)));
  c.learned = parse_rule_set(required_field(j, "learned", path), at("learned"));
  c.initial = parse_rule_set(required_field(j, "initial", path), at("initial"));
  c.last_clip = static_cast<int>(read_integer(required_field(j, "last_clip", path), at("last_clip"), -1, 1));
  c.events =
      read_list(required_field(j, "events", path), at("events"), kMaxEntries, [](const json& e, const std::string& p) {
        require_object(e, p);
        return ControllerEvent{
            read_enum<ControllerEventKind>(required_field(e, "kind", p), join_path(p, "kind"), kEventKindNames),
            static_cast<int>(read_integer(required_field(e, "rule", p), join_path(p, "rule"), -1, kMaxRules - 1))};
      });
  try {
    make_controller(c);  // the controller's own checks: kind, every parameter, the rules against r_max
  } catch (const ParamError& e) {
    throw InputError(join_path(path, e.field()), e.reason());
  }
  return c;
}

// --- the rest of the state -------------------------------------------------------------------

json reference_json(const JointReference& r) {
  json tool = json::object();
  write_members(tool, r.tool, kToolVectors);
  json j = {{"tool", tool}};
  write_members(j, r, kReferenceVectors);
  return j;
}

JointReference read_reference(const json& j, const std::string& path) {
  require_object(j, path);
  JointReference r;
  const json& tool = required_field(j, "tool", path);
  require_object(tool, join_path(path, "tool"));
  read_members(tool, join_path(path, "tool"), r.tool, kToolVectors);
  read_members(j, path, r, kReferenceVectors);
  return r;
}

json state_json(const RobotState& s) {
  json j = json::object();
  write_members(j, s, kStateVectors);
  write_members(j, s, kStateNumbers);
  return j;
}

RobotState read_state(const json& j, const std::string& path) {
  require_object(j, path);
  RobotState s;
  read_members(j, path, s, kStateVectors);
  read_members(j, path, s, kStateNumbers);
  return s;
}

json noise_json(const GaussianNoiseState& n) {
  std::array<char, 16> hex{};
  const auto written = std::to_chars(hex.data(), hex.data() + hex.size(), n.counter, 16);
  return {{"counter", std::string(hex.data(), written.ptr)}, {"spare", n.spare}, {"has_spare", n.has_spare}};
}

GaussianNoiseState read_noise(const json& j, const std::string& path) {
  require_object(j, path);
  GaussianNoiseState n;
  const std::string p = join_path(path, "counter");
  const std::string hex = read_string(required_field(j, "counter", path), p);
  const auto [end, error] = std::from_chars(hex.data(), hex.data() + hex.size(), n.counter, 16);
  if (hex.empty() || hex.size() > 16 || error != std::errc() || end != hex.data() + hex.size())
    throw InputError(p, "must be the 64-bit state word as 1 to 16 hex digits, got \"" + hex + "\"");
  n.spare = read_number(required_field(j, "spare", path), join_path(path, "spare"));
  n.has_spare = read_bool(required_field(j, "has_spare", path), join_path(path, "has_spare"));
  return n;
}

json sample_json(const Sample& s) {
  json j = {{"step", s.step},
            {"rules", s.rules},
            {"saturated", s.saturated},
            {"at_stop", s.at_stop},
            {"disturbances", s.disturbances}};
  write_members(j, s, kSampleVectors);
  write_members(j, s, kSampleNumbers);
  return j;
}

Sample read_sample(const json& j, const std::string& path) {
  require_object(j, path);
  const auto at = [&](const char* key) { return join_path(path, key); };
  Sample s;
  read_members(j, path, s, kSampleVectors);
  read_members(j, path, s, kSampleNumbers);
  s.step = read_integer(required_field(j, "step", path), at("step"), 0, kMaxWhole);
  s.rules = read_triple<int>(required_field(j, "rules", path), at("rules"), [](const json& v, const std::string& p) {
    return static_cast<int>(read_integer(v, p, 0, kMaxRules));
  });
  s.saturated = read_triple<bool>(required_field(j, "saturated", path), at("saturated"), read_bool);
  s.at_stop = read_triple<bool>(required_field(j, "at_stop", path), at("at_stop"), read_bool);
  constexpr std::int64_t kAllFlags = (kFlagNoise << 1) - 1;
  s.disturbances = static_cast<std::uint32_t>(
      read_integer(required_field(j, "disturbances", path), at("disturbances"), 0, kAllFlags));
  return s;
}

json event_json(const SimulationEvent& e) {
  return {
      {"time", e.time}, {"joint", e.joint}, {"kind", enum_name(e.event.kind, kEventKindNames)}, {"rule", e.event.rule}};
}

SimulationEvent read_event(const json& j, const std::string& path) {
  require_object(j, path);
  const auto at = [&](const char* key) { return join_path(path, key); };
  return {read_number(required_field(j, "time", path), at("time")),
          static_cast<int>(read_integer(required_field(j, "joint", path), at("joint"), 0, 2)),
          {read_enum<ControllerEventKind>(required_field(j, "kind", path), at("kind"), kEventKindNames),
           static_cast<int>(read_integer(required_field(j, "rule", path), at("rule"), -1, kMaxRules - 1))}};
}

ChangeRecord read_change_record(const json& j, const std::string& path) {
  require_object(j, path);
  const auto at = [&](const char* key) { return join_path(path, key); };
  return {read_integer(required_field(j, "step", path), at("step"), 0, kMaxWhole),
          read_number(required_field(j, "time", path), at("time")),
          read_string(required_field(j, "what", path), at("what"))};
}

DisturbanceEvent read_disturbance_event(const json& j, const std::string& path) {
  require_object(j, path);
  return {static_cast<std::uint64_t>(read_integer(required_field(j, "id", path), join_path(path, "id"), 1, kMaxWhole)),
          read_bool(required_field(j, "started", path), join_path(path, "started"))};
}

/// Each element of `items` through write().
template <class T, class Write>
json list_json(const std::vector<T>& items, const Write& write) {
  json out = json::array();
  for (const T& item : items) out.push_back(write(item));
  return out;
}

}  // namespace

json checkpoint_to_json(const SimulationCheckpoint& c) {
  json controllers = json::array();
  for (const ControllerState& s : c.controllers) controllers.push_back(controller_json(s));
  json timeline = json::array();
  for (std::size_t i = 0; i < c.timeline.size(); ++i) {
    json entry = change_json(c.timeline[i].second, element("timeline", i));
    entry["time"] = c.timeline[i].first;
    timeline.push_back(std::move(entry));
  }
  json j = {
      {"version", kCheckpointVersion},
      {"robot", robot_to_json(c.robot)},
      {"config", simulation_config_json(c.config)},
      {"requested_trajectory", trajectory_json(c.requested_trajectory, "requested_trajectory")},
      {"trajectory", trajectory_json(c.trajectory, "trajectory")},
      {"trajectory_origin", c.trajectory_origin},
      {"controllers", controllers},
      {"reference", reference_json(c.reference)},
      {"reference_ok", c.reference_ok},
      {"state", state_json(c.state)},
      {"conditions", conditions_json(c.conditions)},
      {"disturbances", list_json(c.disturbances, held_disturbance_json)},
      {"next_disturbance_id", c.next_disturbance_id},
      {"noise", noise_json(c.noise)},
      {"timeline", timeline},
      {"command", to_json(c.command)},
      {"sample", sample_json(c.sample)},
      {"events", list_json(c.events, event_json)},
      {"changes", list_json(c.changes,
                            [](const ChangeRecord& r) -> json {
                              return {{"step", r.step}, {"time", r.time}, {"what", r.what}};
                            })},
      {"disturbance_events", list_json(c.disturbance_events,
                                       [](const DisturbanceEvent& e) -> json {
                                         return {{"id", e.id}, {"started", e.started}};
                                       })},
      {"fault", c.fault ? json(enum_name(*c.fault, kFaultNames)) : json(nullptr)},
      {"fault_limit", enum_name(c.fault_limit, kReachNames)},
      {"steps", c.steps},
      {"last_compute_time", c.last_compute_time},
  };
  require_finite_numbers(j, "");
  return j;
}

SimulationCheckpoint checkpoint_from_json(const json& j, const std::string& path) {
  require_object(j, path);
  const auto field = [&](const char* key) -> const json& { return required_field(j, key, path); };
  const auto at = [&](const char* key) { return join_path(path, key); };
  if (const json& version = field("version"); version != json(kCheckpointVersion))
    throw InputError(at("version"), "must be " + std::to_string(kCheckpointVersion) +
                                        " (the only checkpoint format this build reads), got " + version.dump());
  SimulationCheckpoint c;
  c.robot = robot_from_json(field("robot"), at("robot")).params();
  c.config = parse_simulation_config(field("config"), at("config"));
  c.requested_trajectory = read_trajectory(field("requested_trajectory"), at("requested_trajectory"));
  c.trajectory = read_trajectory(field("trajectory"), at("trajectory"));
  c.trajectory_origin = read_number(field("trajectory_origin"), at("trajectory_origin"));
  const json& controllers = field("controllers");
  if (!controllers.is_array() || controllers.size() != 3)
    throw InputError(at("controllers"), "must be an array of 3 controller states (one per joint)");
  for (std::size_t k = 0; k < 3; ++k) c.controllers[k] = read_controller(controllers[k], element(at("controllers"), k));
  c.reference = read_reference(field("reference"), at("reference"));
  c.reference_ok = read_bool(field("reference_ok"), at("reference_ok"));
  c.state = read_state(field("state"), at("state"));
  c.conditions = read_conditions(field("conditions"), at("conditions"), c.robot.coulomb_smoothing);
  c.disturbances = read_list(field("disturbances"), at("disturbances"), kMaxHeldDisturbances, read_held_disturbance);
  c.next_disturbance_id =
      static_cast<std::uint64_t>(read_integer(field("next_disturbance_id"), at("next_disturbance_id"), 1, kMaxWhole));
  c.noise = read_noise(field("noise"), at("noise"));
  c.timeline = read_list(field("timeline"), at("timeline"), kMaxEntries, read_scheduled);
  c.command = read_vec3(field("command"), at("command"));
  c.sample = read_sample(field("sample"), at("sample"));
  c.events = read_list(field("events"), at("events"), kMaxEntries, read_event);
  c.changes = read_list(field("changes"), at("changes"), kMaxEntries, read_change_record);
  c.disturbance_events =
      read_list(field("disturbance_events"), at("disturbance_events"), kMaxEntries, read_disturbance_event);
  if (const json& fault = field("fault"); !fault.is_null()) c.fault = read_enum<Fault>(fault, at("fault"), kFaultNames);
  c.fault_limit = read_enum<Reach>(field("fault_limit"), at("fault_limit"), kReachNames);
  c.steps = read_integer(field("steps"), at("steps"), 0, kMaxWhole);
  c.last_compute_time = read_number(field("last_compute_time"), at("last_compute_time"), 0, kInfinity);
  require_same_fields(j, checkpoint_to_json(c), path);
  return c;
}

}  // namespace psplab
