#include "server/live/live_json.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "server/io/json_input.hpp"
#include "server/io/robot_json.hpp"
#include "server/io/scenario.hpp"

namespace psplab::live {

using psplab::to_json;  // Vec3 → [x, y, z]; not hidden by live::to_json

namespace {

using nlohmann::json;

json speed_json(double speed) { return std::isinf(speed) ? json("max") : json(speed); }

/// One field of a sample: an integer when the field is always whole, else the double.
json field_json(const SampleField& f, const StampedSample& sample) {
  const double value = f.get(sample);
  return f.whole ? json(static_cast<std::int64_t>(value)) : json(value);
}

json histogram_json(const TimingHistogram& h) {
  json bounds = json::array();
  for (std::int64_t b : kTimingBucketsNs) bounds.push_back(1e-9 * static_cast<double>(b));
  return {{"bounds_s", bounds}, {"counts", h.counts}, {"count", h.count}, {"sum_s", h.sum_s}, {"max_s", h.max_s}};
}

}  // namespace

json sample_json(const StampedSample& sample) {
  json out = json::object();
  for (const SampleField& f : kSampleFieldTable) out[std::string(f.name)] = field_json(f, sample);
  return out;
}

json sample_json(const StampedSample& sample, std::span<const std::string> fields) {
  json out = json::object();
  for (const SampleField& f : kSampleFieldTable)
    if (f.name == "robot" || f.name == "step" || std::find(fields.begin(), fields.end(), f.name) != fields.end())
      out[std::string(f.name)] = field_json(f, sample);
  return out;
}

json state_json(const SessionState& state) {
  json robots = json::array();
  for (const RobotStatus& r : state.robots)
    robots.push_back(
        {{"robot", r.robot}, {"faulted", r.faulted}, {"sample", r.latest ? sample_json(*r.latest) : json(nullptr)}});
  return {{"step", state.step},       {"time", state.time},
          {"paused", state.paused},   {"speed", speed_json(state.speed)},
          {"faulted", state.faulted}, {"robots", robots}};
}

json controller_json(const ControllerView& controller) {
  json params = json::array();
  for (const auto& joint : controller.params) {
    json p = json::object();
    for (const auto& [name, value] : joint) p[name] = value;
    params.push_back(p);
  }
  return {{"kind", controller.kind}, {"params", params}};
}

json disturbance_json(const DisturbanceView& d, double now) {
  return {{"id", d.id},
          {"value", d.value},
          {"start", d.start},
          {"end", std::isinf(d.end) ? json(nullptr) : json(d.end)},
          {"active", !d.removed && now >= d.start && now < d.end},
          {"removed", d.removed}};
}

json view_json(const SessionView& view, double now) {
  json robots = json::array();
  for (const RobotView& r : view.robots)
    robots.push_back({{"robot", r.robot},
                      {"controller", controller_json(r.controller)},
                      {"fault", r.fault.empty() ? json(nullptr) : json(r.fault)}});
  json disturbances = json::array();
  for (const DisturbanceView& d : *view.disturbances) disturbances.push_back(disturbance_json(d, now));
  const PlantConditions& c = view.conditions;
  return {{"version", view.version},
          {"trajectory", *view.trajectory},
          {"robots", robots},
          {"disturbances", disturbances},
          {"conditions",
           {{"payload", c.payload_mass},
            {"friction", {{"viscous", c.friction.viscous}, {"coulomb", c.friction.coulomb}}},
            {"fault", to_json(c.fault_factor)},
            {"noise", {{"angle_std", c.noise.angle_std}, {"rate_std", c.noise.rate_std}}}}}};
}

json fault_json(const RobotView& robot) {
  if (robot.fault.empty()) return nullptr;
  return {{"text", robot.fault}, {"step", robot.fault_step}, {"time", robot.fault_time}};
}

json config_json(const LiveSession& session) {
  const auto view = session.view();
  const SessionState state = session.state();
  json robots = json::array();
  for (const RobotView& r : view->robots)
    robots.push_back({{"robot", r.robot}, {"controller", controller_json(r.controller)}, {"fault", fault_json(r)}});
  const ScenarioInfo& info = view->scenario;
  return {{"session", session.id()},
          {"robot", robot_to_json(session.robot().params())},
          {"simulation", simulation_config_json(view->simulation)},
          {"scenario", {{"name", info.name}, {"title", info.title}, {"description", info.description}}},
          {"trajectory", *view->trajectory},
          {"robots", robots},
          {"speed", speed_json(state.speed)},
          {"paused", state.paused},
          {"auto_reset", session.auto_reset() > 0 ? json(session.auto_reset()) : json(nullptr)}};
}

json robot_description_json(const RobotModel& model) {
  const RobotParams& p = model.params();
  json base = json::array(), arms = json::array(), angles = json::array();
  for (int i = 0; i < 3; ++i) {
    base.push_back(to_json(model.base_point(i)));
    arms.push_back(to_json(model.arm_dir(i)));
    angles.push_back(p.leg_angle_offset + i * 2.0 * kPi / 3.0);
  }
  return {{"base_radius", p.base_radius},
          {"base_points", base},
          {"axis", json::array({0.0, 0.0, 1.0})},
          {"stroke", json::array({p.stroke_min, p.stroke_max})},
          {"home", p.home},
          {"arm_length", p.arm_length},
          {"arm_directions", arms},
          {"slide_min", p.slide_min},
          {"tool_offset", p.tool_offset},
          {"tilt_max", p.tilt_max},
          {"screw_lead", p.screw_lead},
          {"leg_angles", angles}};
}

json metrics_json(const LoopMetrics& m) {
  return {{"jitter", histogram_json(m.jitter)},
          {"compute", histogram_json(m.compute)},
          {"steps", m.steps},
          {"overruns", m.overruns},
          {"commands", m.commands},
          {"refused_busy", m.refused_busy},
          {"events_lost", m.events_lost},
          {"realtime_priority", m.realtime_priority}};
}

}  // namespace psplab::live
