#include "server/io/recording_mcap.hpp"

#include <stdexcept>

#include "server/io/foxglove_json.hpp"

namespace psplab {

RecordingWriter::RecordingWriter(std::ostream& out, const RobotModel& model, std::span<const std::string_view> fields)
    : mcap_(out, "", "psplab"), model_(model), fields_(fields.begin(), fields.end()) {
  tf_schema_ = mcap_.add_schema("foxglove.FrameTransforms", "jsonschema", frame_transforms_schema().dump());
  joints_schema_ = mcap_.add_schema("psplab.JointStates", "jsonschema", joint_states_schema().dump());
  scene_schema_ = mcap_.add_schema("foxglove.SceneUpdate", "jsonschema", scene_update_schema().dump());
  sample_schema_ = mcap_.add_schema("psplab.Sample", "jsonschema", sample_schema(fields_).dump());
  events_ =
      mcap_.add_channel(mcap_.add_schema("foxglove.Log", "jsonschema", log_schema().dump()), "/psplab/events", "json");
}

void RecordingWriter::add_robot(int robot, const std::map<std::string, std::string>& metadata) {
  Track t;
  t.prefix = robot == 0 ? "" : "/ghost/" + std::to_string(robot);
  t.frames = robot == 0 ? "" : "ghost_" + std::to_string(robot) + "/";
  t.tf = mcap_.add_channel(tf_schema_, t.prefix + "/tf", "json", metadata);
  t.joints = mcap_.add_channel(joints_schema_, t.prefix + "/joints", "json", metadata);
  t.scene = mcap_.add_channel(scene_schema_, t.prefix + "/scene", "json", metadata);
  t.sample = mcap_.add_channel(sample_schema_, (robot == 0 ? "/psplab" : t.prefix) + "/sample", "json", metadata);
  tracks_.insert_or_assign(robot, std::move(t));
}

void RecordingWriter::add_sample(const StampedSample& stamped) {
  const auto it = tracks_.find(stamped.robot);
  if (it == tracks_.end()) throw std::logic_error("recording: a sample of a robot not added");
  Track& t = it->second;
  const Sample& s = stamped.sample;
  const std::uint64_t time = log_time_ns(s.time);
  const double dt = s.time - t.previous.time;
  const Vec3 rate = t.any && dt > 0 ? Vec3((s.angle_actual - t.previous.angle_actual) / dt) : Vec3(Vec3::Zero());
  if (t.last_point < 0 || s.time - t.last_point >= kScenePathSeconds / kScenePathPoints) {
    t.path.push_back(s.tool_desired);
    t.last_point = s.time;
    if (t.path.size() > kScenePathPoints) t.path.pop_front();
  }
  mcap_.add_message(t.tf, time, tf_message(model_, s, t.frames).dump());
  mcap_.add_message(t.joints, time, joints_message(s, rate).dump());
  mcap_.add_message(t.sample, time, sample_message(stamped, fields_).dump());
  if (!t.any || s.time >= t.next_scene) {
    const std::vector<Vec3> path(t.path.begin(), t.path.end());
    mcap_.add_message(t.scene, time, scene_message(model_, s.time, t.frames, path).dump());
    t.next_scene = s.time + kSceneInterval;
  }
  t.any = true;
  t.previous = s;
}

void RecordingWriter::add_event(double time, int level, std::string_view name, std::string_view text) {
  mcap_.add_message(events_, log_time_ns(time), log_message(time, level, name, text).dump());
}

}  // namespace psplab
