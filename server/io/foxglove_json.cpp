#include "server/io/foxglove_json.hpp"

#include <cmath>

#include "engine/drive.hpp"
#include "engine/kinematics.hpp"

namespace psplab {
namespace {

using nlohmann::json;

// --- schema pieces ---
json number(std::string_view description) { return {{"type", "number"}, {"description", description}}; }
json object(std::string_view title, json properties) {
  return {{"title", title}, {"type", "object"}, {"properties", std::move(properties)}};
}
json array_of(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json time_schema() {
  return object("time", {{"sec", {{"type", "integer"}, {"minimum", 0}}},
                         {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
}
json xyz(std::string_view title) { return object(title, {{"x", number("x")}, {"y", number("y")}, {"z", number("z")}}); }
json quaternion_schema() {
  return object("foxglove.Quaternion",
                {{"x", number("x")}, {"y", number("y")}, {"z", number("z")}, {"w", number("w")}});
}
json pose_schema() {
  return object("foxglove.Pose", {{"position", xyz("foxglove.Vector3")}, {"orientation", quaternion_schema()}});
}
json color_schema() {
  return object("foxglove.Color",
                {{"r", number("0-1")}, {"g", number("0-1")}, {"b", number("0-1")}, {"a", number("0-1")}});
}
json shape_schema(std::string_view title) {
  return object(title, {{"pose", pose_schema()}, {"size", xyz("foxglove.Vector3")}, {"color", color_schema()}});
}
json with_schema_id(json schema) {
  schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  return schema;
}

// --- message pieces ---
json stamp(double t) {
  const std::uint64_t ns = log_time_ns(t);
  return {{"sec", ns / 1'000'000'000u}, {"nsec", ns % 1'000'000'000u}};
}
json vec(const Vec3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
json quat(const Mat3& r) {
  const Eigen::Quaterniond q(r);
  return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}
json pose(const Vec3& position, const Mat3& rotation = Mat3::Identity()) {
  return {{"position", vec(position)}, {"orientation", quat(rotation)}};
}
json rgba(double r, double g, double b, double a = 1) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
json transform(double t, const std::string& parent, const std::string& child, const Vec3& translation,
               const Mat3& rotation = Mat3::Identity()) {
  return {{"timestamp", stamp(t)},
          {"parent_frame_id", parent},
          {"child_frame_id", child},
          {"translation", vec(translation)},
          {"rotation", quat(rotation)}};
}
/// An entity with every primitive list (empty), locked to `frame`.
json entity(double t, std::string frame, std::string id) {
  return {{"timestamp", stamp(t)},    {"frame_id", std::move(frame)},
          {"id", std::move(id)},      {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", true},     {"metadata", json::array()},
          {"arrows", json::array()},  {"cubes", json::array()},
          {"spheres", json::array()}, {"cylinders", json::array()},
          {"lines", json::array()},   {"triangles", json::array()},
          {"texts", json::array()},   {"models", json::array()}};
}
/// A line primitive: `type` 0 strip, 1 loop, 2 list.
json line(int type, const std::vector<Vec3>& points, double thickness, const json& color) {
  json list = json::array();
  for (const Vec3& p : points) list.push_back(vec(p));
  return {{"type", type},
          {"pose", pose(Vec3::Zero())},
          {"thickness", thickness},
          {"scale_invariant", false},
          {"points", list},
          {"color", color},
          {"colors", json::array()},
          {"indices", json::array()}};
}

}  // namespace

json frame_transforms_schema() {
  const json transform_schema = object("foxglove.FrameTransform", {{"timestamp", time_schema()},
                                                                   {"parent_frame_id", {{"type", "string"}}},
                                                                   {"child_frame_id", {{"type", "string"}}},
                                                                   {"translation", xyz("foxglove.Vector3")},
                                                                   {"rotation", quaternion_schema()}});
  return with_schema_id(object("foxglove.FrameTransforms", {{"transforms", array_of(transform_schema)}}));
}

json scene_update_schema() {
  json line_schema =
      object("foxglove.LinePrimitive", {{"type", {{"type", "integer"}, {"description", "0 strip, 1 loop, 2 list"}}},
                                        {"pose", pose_schema()},
                                        {"thickness", number("[m] unless scale_invariant")},
                                        {"scale_invariant", {{"type", "boolean"}}},
                                        {"points", array_of(xyz("foxglove.Point3"))},
                                        {"color", color_schema()},
                                        {"colors", array_of(color_schema())},
                                        {"indices", array_of({{"type", "integer"}})}});
  json cylinder = shape_schema("foxglove.CylinderPrimitive");
  cylinder["properties"]["bottom_scale"] = number("0-1");
  cylinder["properties"]["top_scale"] = number("0-1");
  const json any_list = array_of({{"type", "object"}});
  const json entity_schema =
      object("foxglove.SceneEntity", {{"timestamp", time_schema()},
                                      {"frame_id", {{"type", "string"}}},
                                      {"id", {{"type", "string"}}},
                                      {"lifetime", time_schema()},
                                      {"frame_locked", {{"type", "boolean"}}},
                                      {"metadata", any_list},
                                      {"arrows", any_list},
                                      {"cubes", array_of(shape_schema("foxglove.CubePrimitive"))},
                                      {"spheres", array_of(shape_schema("foxglove.SpherePrimitive"))},
                                      {"cylinders", array_of(cylinder)},
                                      {"lines", array_of(line_schema)},
                                      {"triangles", any_list},
                                      {"texts", any_list},
                                      {"models", any_list}});
  const json deletion =
      object("foxglove.SceneEntityDeletion",
             {{"timestamp", time_schema()}, {"type", {{"type", "integer"}}}, {"id", {{"type", "string"}}}});
  return with_schema_id(
      object("foxglove.SceneUpdate", {{"deletions", array_of(deletion)}, {"entities", array_of(entity_schema)}}));
}

json log_schema() {
  return with_schema_id(object("foxglove.Log", {{"timestamp", time_schema()},
                                                {"level", {{"type", "integer"}, {"description", "1 debug … 5 fatal"}}},
                                                {"message", {{"type", "string"}}},
                                                {"name", {{"type", "string"}}},
                                                {"file", {{"type", "string"}}},
                                                {"line", {{"type", "integer"}}}}));
}

json joint_states_schema() {
  const json numbers = array_of({{"type", "number"}});
  return with_schema_id(object("psplab.JointStates", {{"timestamp", time_schema()},
                                                      {"name", array_of({{"type", "string"}})},
                                                      {"position", numbers},
                                                      {"velocity", numbers},
                                                      {"effort", numbers}}));
}

json sample_schema(std::span<const std::string_view> fields) {
  json properties = json::object();
  for (std::string_view name : fields) {
    const SampleField& f = kSampleFieldTable[sample_field_index(name)];
    properties[std::string(name)] = {{"type", f.whole ? "integer" : "number"},
                                     {"description", std::string(f.meaning) + " [" + std::string(f.unit) + "]"}};
  }
  return with_schema_id(object("psplab.Sample", std::move(properties)));
}

std::uint64_t log_time_ns(double t) { return static_cast<std::uint64_t>(std::llround(std::max(0.0, t) * 1e9)); }

std::string robot_frame(std::string_view prefix, std::string_view frame) {
  return std::string(prefix) + std::string(frame);
}

json tf_message(const RobotModel& model, const Sample& s, std::string_view prefix) {
  const Vec3 d = s.angle_actual / model.screw_ratio();
  const PlatformPose p = forward_kinematics(model, d);
  json list = json::array();
  list.push_back(transform(s.time, "base", robot_frame(prefix, "platform"), p.centre, p.rotation));
  list.push_back(transform(s.time, robot_frame(prefix, "platform"), robot_frame(prefix, "tool"),
                           Vec3(0, 0, model.params().tool_offset)));
  for (int i = 0; i < 3; ++i)
    list.push_back(transform(s.time, "base", robot_frame(prefix, "carriage_" + std::to_string(i + 1)), p.joint[i]));
  return {{"transforms", std::move(list)}};
}

json joints_message(const Sample& s, const Vec3& rate) {
  return {{"timestamp", stamp(s.time)},
          {"name", {"motor_1", "motor_2", "motor_3"}},
          {"position", {s.angle_actual.x(), s.angle_actual.y(), s.angle_actual.z()}},
          {"velocity", {rate.x(), rate.y(), rate.z()}},
          {"effort", {s.torque.x(), s.torque.y(), s.torque.z()}}};
}

json scene_message(const RobotModel& model, double time, std::string_view prefix, std::span<const Vec3> path) {
  const RobotParams& rp = model.params();
  const bool main = prefix.empty();
  const json metal = main ? rgba(0.6, 0.65, 0.7) : rgba(0.9, 0.6, 0.2, 0.6);
  json entities = json::array();
  if (main) {  // the fixed base: its triangle of actuator axes and the rails, stroke_min..stroke_max
    json base = entity(time, "base", "base");
    base["lines"].push_back(line(1, {model.base_point(0), model.base_point(1), model.base_point(2)}, 0.01, metal));
    for (int i = 0; i < 3; ++i) {
      const double length = rp.stroke_max - rp.stroke_min;
      base["cylinders"].push_back({{"pose", pose(model.base_point(i) + Vec3(0, 0, rp.stroke_min + length / 2))},
                                   {"size", vec(Vec3(0.012, 0.012, length))},
                                   {"bottom_scale", 1},
                                   {"top_scale", 1},
                                   {"color", rgba(0.4, 0.4, 0.45)}});
    }
    entities.push_back(std::move(base));
  }
  for (int i = 0; i < 3; ++i) {  // each carriage, with the spherical joint on it
    const std::string frame = robot_frame(prefix, "carriage_" + std::to_string(i + 1));
    json carriage = entity(time, frame, frame);
    carriage["cubes"].push_back(
        {{"pose", pose(Vec3::Zero())}, {"size", vec(Vec3(0.04, 0.04, 0.03))}, {"color", rgba(0.2, 0.5, 0.9)}});
    entities.push_back(std::move(carriage));
  }
  const std::string platform_frame = robot_frame(prefix, "platform");
  json platform = entity(time, platform_frame, platform_frame);  // the star's arms, its disc and the tool
  std::vector<Vec3> arms;
  for (int i = 0; i < 3; ++i) arms.insert(arms.end(), {Vec3::Zero(), rp.arm_length * model.arm_dir(i)});
  platform["lines"].push_back(line(2, arms, 0.008, metal));
  platform["lines"].push_back(line(0, {Vec3::Zero(), Vec3(0, 0, rp.tool_offset)}, 0.006, rgba(0.8, 0.8, 0.8)));
  platform["cylinders"].push_back({{"pose", pose(Vec3::Zero())},
                                   {"size", vec(Vec3(0.12, 0.12, 0.01))},
                                   {"bottom_scale", 1},
                                   {"top_scale", 1},
                                   {"color", metal}});
  platform["spheres"].push_back({{"pose", pose(Vec3(0, 0, rp.tool_offset))},
                                 {"size", vec(Vec3(0.015, 0.015, 0.015))},
                                 {"color", rgba(0.9, 0.2, 0.2)}});
  entities.push_back(std::move(platform));
  if (!path.empty()) {
    json desired = entity(time, "base", robot_frame(prefix, "desired_path"));
    desired["lines"].push_back(line(0, {path.begin(), path.end()}, 0.003, rgba(0.2, 0.8, 0.3)));
    entities.push_back(std::move(desired));
  }
  return {{"deletions", json::array()}, {"entities", std::move(entities)}};
}

json log_message(double time, int level, std::string_view name, std::string_view text) {
  return {{"timestamp", stamp(time)}, {"level", level}, {"message", text}, {"name", name}, {"file", ""}, {"line", 0}};
}

json sample_message(const StampedSample& s, std::span<const std::string_view> fields) {
  json m = json::object();
  for (std::string_view name : fields) {
    const SampleField& f = kSampleFieldTable[sample_field_index(name)];
    const double v = f.get(s);
    m[std::string(name)] = f.whole ? json(static_cast<std::int64_t>(v)) : json(v);
  }
  return m;
}

}  // namespace psplab
