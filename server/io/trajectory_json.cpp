#include "server/io/trajectory_json.hpp"

#include "engine/trajectory_blend.hpp"
#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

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
  auto num = [](double& target) {
    return [&target](const json& v, const std::string& p) { target = read_number(v, p); };
  };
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
    require_keys(j, path,
                 {"kind", "ramp_in", "centre_xy", "radius", "period", "phase", "clockwise", "z_start", "rise", "turns",
                  "after", "turn_time"});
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
    optional_field(j, "turn_time", path, num(p.turn_time));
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
        w.position = read_vec3(required_field(v[i], "position", e), e + ".position");
        w.duration = read_number(required_field(v[i], "duration", e), e + ".duration");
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

/// The kind and parameters of one of trajectory_kinds() (what parse_shape reads).
json shape_to_json(const Trajectory& t) {
  if (const auto* circle = dynamic_cast<const Circle*>(&t)) {
    const CircleParams& p = circle->params();
    return {{"kind", Circle::kKind}, {"centre", to_json(p.centre)}, {"radius", p.radius}, {"period", p.period},
            {"phase", p.phase},      {"clockwise", p.clockwise}};
  }
  if (const auto* helix = dynamic_cast<const Helix*>(&t)) {
    const HelixParams& p = helix->params();
    return {{"kind", Helix::kKind},    {"centre_xy", {p.centre_xy.x(), p.centre_xy.y()}},
            {"radius", p.radius},      {"period", p.period},
            {"phase", p.phase},        {"clockwise", p.clockwise},
            {"z_start", p.z_start},    {"rise", p.rise},
            {"turns", p.turns},        {"after", p.after == HelixEnd::kRepeat ? "repeat" : "hold"},
            {"turn_time", p.turn_time}};
  }
  if (const auto* point = dynamic_cast<const Point*>(&t))
    return {{"kind", Point::kKind}, {"position", to_json(point->params().position)}};
  if (const auto* waypoints = dynamic_cast<const Waypoints*>(&t)) {
    json points = json::array();
    for (const Waypoint& w : waypoints->params().points)
      points.push_back({{"position", to_json(w.position)}, {"duration", w.duration}, {"dwell", w.dwell}});
    return {{"kind", Waypoints::kKind}, {"start", to_json(waypoints->params().start)}, {"points", points}};
  }
  if (const auto* eight = dynamic_cast<const FigureEight*>(&t)) {
    const FigureEightParams& p = eight->params();
    return {{"kind", FigureEight::kKind},
            {"centre", to_json(p.centre)},
            {"x_amplitude", p.x_amplitude},
            {"y_amplitude", p.y_amplitude},
            {"period", p.period}};
  }
  throw std::invalid_argument("a trajectory of kind '" + std::string(t.kind()) +
                              "' that trajectory JSON cannot describe (only its kinds, each in at most one ramp_in)");
}

}  // namespace

std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& path) {
  if (!j.is_object()) throw InputError(path, "must be an object with a \"kind\"");
  const std::string kind = read_string(required_field(j, "kind", path), join_path(path, "kind"));
  auto shape = parse_shape(j, kind, path);
  const double ramp_time = parse_ramp_in(j, path);
  if (ramp_time == 0.0) return shape;
  return std::make_shared<const RampIn>(shape->clone(), ramp_time);
}

double parse_ramp_in(const json& j, const std::string& path) {
  const auto ramp = j.find("ramp_in");
  if (ramp == j.end()) return kDefaultRampIn;
  return read_number(*ramp, join_path(path, "ramp_in"), 0.0, 3600.0);
}

SetTrajectory parse_trajectory_change(const json& j, const std::string& path) {
  auto trajectory = parse_trajectory(j, path);
  return {std::move(trajectory), parse_ramp_in(j, path)};
}

json trajectory_to_json(const Trajectory& trajectory) {
  if (const auto* ramp = dynamic_cast<const RampIn*>(&trajectory)) {
    json j = shape_to_json(ramp->inner());
    j["ramp_in"] = ramp->ramp_time();
    return j;
  }
  json j = shape_to_json(trajectory);
  j["ramp_in"] = 0.0;
  return j;
}

}  // namespace psplab
