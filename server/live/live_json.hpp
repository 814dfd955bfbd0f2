#pragma once
// JSON of what a live session exposes for reading: state, samples, configuration, the robot's
// geometry for drawing, metrics (the parameter schema is params_schema_json(), server/io/params_json.hpp). Used by the
// REST routes and the WebSocket hello/state frames. Units are SI throughout; vectors are [x, y, z] in the base frame
// {B}.
#include <nlohmann/json.hpp>
#include <span>

#include "server/io/sample_fields.hpp"
#include "server/live/live_session.hpp"

namespace psplab::live {

/// One sample (GET /history, GET /state): {name: value} for every field of the sample field table
/// (server/io/sample_fields.hpp), whole fields as integers, the others as doubles.
nlohmann::json sample_json(const StampedSample& sample);
/// sample_json() restricted to the table's fields named in `fields` ("robot" and "step" always kept;
/// other names are ignored).
nlohmann::json sample_json(const StampedSample& sample, std::span<const std::string> fields);

/// {"step", "time", "paused", "speed" (number or "max"), "faulted", "robots": [{"robot", "faulted",
/// "sample": sample_json or null}]}.
nlohmann::json state_json(const SessionState& state);

/// {"kind", "params": [{name: value} ×3 joints]}.
nlohmann::json controller_json(const ControllerView& controller);
/// {"version", "trajectory", "robots": [{"robot", "controller", "fault"}], "disturbances": [...],
///  "conditions": {"payload", "friction": {"viscous", "coulomb"}, "fault", "noise": {"angle_std", "rate_std"}}}.
nlohmann::json view_json(const SessionView& view, double now);
/// {"id", "value", "start", "end" (null if endless), "active", "removed"} at simulated time `now`.
nlohmann::json disturbance_json(const DisturbanceView& disturbance, double now);

/// GET /config: {"session", "robot": RobotParams by name, "simulation": {...}, "scenario": {"name",
/// "title", "description"}, "trajectory", "robots": [{"robot", "controller", "fault"}], "speed",
/// "paused", "auto_reset": seconds or null}.
nlohmann::json config_json(const LiveSession& session);
/// A robot's fault: null while it runs, else {"text", "step", "time"} (what stopped it, when).
nlohmann::json fault_json(const RobotView& robot);

/// Geometry for drawing: {"base_radius", "base_points": [3 × [x,y,z] at d = 0], "axis": [0,0,1],
/// "stroke": [min, max], "home", "arm_length", "arm_directions": [3 × {T} unit vectors],
/// "slide_min", "tool_offset", "tilt_max", "screw_lead", "leg_angles": [α_i rad]}.
nlohmann::json robot_description_json(const RobotModel& model);

/// {"jitter": histogram, "compute": histogram, "steps", "overruns", "commands", "refused_busy",
/// "events_lost", "realtime_priority"}; a histogram is {"bounds_s": [...], "counts": [... one more],
/// "count", "sum_s", "max_s"}.
nlohmann::json metrics_json(const LoopMetrics& metrics);

}  // namespace psplab::live
