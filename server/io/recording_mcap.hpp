#pragma once
// A recording of robots' samples as MCAP (docs/protocol.md, "Recordings"), written as the samples
// come: per robot /tf (foxglove.FrameTransforms), /joints (psplab.JointStates), /scene
// (foxglove.SceneUpdate: at the robot's first sample, then once a second of simulated time) and
// /psplab/sample (the sample's fields), under /ghost/K for ghost K; /psplab/events (foxglove.Log)
// for the whole recording. Log times are simulated time [ns]. Used by GET /recording.mcap and by
// `psplab run --out` (run.mcap).
#include <deque>
#include <map>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/robot_model.hpp"
#include "server/io/mcap_writer.hpp"
#include "server/io/sample_fields.hpp"

namespace psplab {

/// [s] of simulated time between two scenes of a robot.
inline constexpr double kSceneInterval = 1.0;
/// [s] of simulated time the desired path of a scene reaches back, and points in it at most.
inline constexpr double kScenePathSeconds = 10.0;
inline constexpr std::size_t kScenePathPoints = 500;

class RecordingWriter {
 public:
  /// Starts the file: the events channel. `fields`: of the sample table, those /psplab/sample has.
  RecordingWriter(std::ostream& out, const RobotModel& model, std::span<const std::string_view> fields);

  /// Adds robot `robot`'s channels (0: the main robot, K: ghost K) with `metadata` on each (e.g.
  /// its decimation); before its first sample.
  void add_robot(int robot, const std::map<std::string, std::string>& metadata);
  /// One sample of a robot added (its /tf, /joints and /psplab/sample; its /scene when due).
  void add_sample(const StampedSample& s);
  /// One line of /psplab/events at simulated time `time` [s] (`level` as foxglove.Log's).
  void add_event(double time, int level, std::string_view name, std::string_view text);
  /// Ends the file (its summary and footer).
  void finish() { mcap_.finish(); }

 private:
  struct Track {
    std::string prefix;  ///< topic prefix: "" or "/ghost/K"
    std::string frames;  ///< frame prefix: "" or "ghost_K/"
    std::uint16_t tf, joints, scene, sample;
    bool any = false;        ///< a sample has been written
    Sample previous;         ///< the last one (for Θ̇ by difference)
    double next_scene = 0;   ///< [s] the time from which the next scene is due
    std::deque<Vec3> path;   ///< desired tool tips [m], {B}, the last kScenePathSeconds
    double last_point = -1;  ///< [s] the newest point's time
  };

  McapWriter mcap_;
  const RobotModel& model_;
  std::vector<std::string_view> fields_;
  std::uint16_t tf_schema_, joints_schema_, scene_schema_, sample_schema_, events_;
  std::map<int, Track> tracks_;
};

}  // namespace psplab
