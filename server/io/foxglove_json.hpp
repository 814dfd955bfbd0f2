#pragma once
// The robot as Foxglove's JSON messages (docs/protocol.md, "Recordings"): their JSON schemas
// ("jsonschema" encoding) and one message of each from a sample. Frames: "base" ({B}), and per
// robot (prefix "" for the main robot, "ghost_K/" for ghost K) "platform" ({T} at P), "tool" (the
// tool tip, axes of {T}) and "carriage_1".."carriage_3" (each carriage, axes of {B}). Times are
// {"sec", "nsec"} of simulated time.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "engine/robot_model.hpp"
#include "server/io/sample_fields.hpp"

namespace psplab {

/// The schema of foxglove.FrameTransforms, foxglove.SceneUpdate and foxglove.Log (the fields psplab
/// writes), and of psplab.JointStates ({timestamp, name[], position[], velocity[], effort[]}, as ROS's
/// sensor_msgs/JointState: Foxglove has no joint-state schema of its own).
nlohmann::json frame_transforms_schema();
nlohmann::json scene_update_schema();
nlohmann::json log_schema();
nlohmann::json joint_states_schema();
/// psplab.Sample: an object of the sample table's `fields` (sample_fields.hpp), units in the descriptions.
nlohmann::json sample_schema(std::span<const std::string_view> fields);

/// [ns] of simulated time `t` [s] (≥ 0), the log time of a message.
std::uint64_t log_time_ns(double t);
/// The frame name `frame` of the robot with frame `prefix`.
std::string robot_frame(std::string_view prefix, std::string_view frame);

/// FrameTransforms at the sample: base → platform (by forward kinematics of the motor angles),
/// platform → tool, base → each carriage.
nlohmann::json tf_message(const RobotModel& model, const Sample& s, std::string_view prefix);
/// The three motors: Θ [rad], Θ̇ [rad/s] (`rate`), τ [N·m].
nlohmann::json joints_message(const Sample& s, const Vec3& rate);
/// The robot as primitives sized from `model` (base triangle and rails for the main robot only;
/// carriages, arms, platform and tool locked to their frames), and `path` (points in {B}) as a line strip.
nlohmann::json scene_message(const RobotModel& model, double time, std::string_view prefix, std::span<const Vec3> path);
/// foxglove.Log: `level` 1 debug, 2 info, 3 warning, 4 error.
nlohmann::json log_message(double time, int level, std::string_view name, std::string_view text);
/// The sample's `fields` by name (whole numbers as integers).
nlohmann::json sample_message(const StampedSample& s, std::span<const std::string_view> fields);

}  // namespace psplab
