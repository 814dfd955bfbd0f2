#pragma once
// The one table of a sample's fields (docs/protocol.md "Sample fields"): name, unit, meaning and
// how to read the number. Every format of a sample follows it, in its order and with its names:
// the rows of WebSocket state frames and the hello's `sample_fields` (server/net/frame_codec.hpp),
// GET /history as JSON (server/live/live_json.hpp) and as CSV, `psplab run`'s samples.csv
// (samples_csv.hpp) and the page's CSV export (web/src/export/samples_csv.js, from the hello).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "engine/simulation.hpp"

namespace psplab {

/// A sample with what its publisher stamps on it: the live session's rings hold these, and
/// `psplab run` stamps its samples the same way before writing them.
struct StampedSample {
  int robot = 0;             ///< whose sample: 0 = main robot, k = ghost k
  std::int64_t wall_ns = 0;  ///< std::chrono::steady_clock time of publication [ns since its epoch]
  Sample sample;             ///< what the step recorded
};

/// One field of the table: every format writes `get(s)` under `name`.
struct SampleField {
  std::string_view name;                  ///< column / member name, verbatim in every format
  std::string_view unit;                  ///< SI unit; "1" for counts, flags and indices
  std::string_view meaning;               ///< one line for people (docs/protocol.md)
  double (*get)(const StampedSample& s);  ///< the number, a double at full precision
  bool whole = false;                     ///< always a whole number (JSON writes it as an integer)
};

namespace sample_field_detail {

/// Component `I` (0 = x / joint 1) of the vector member `V` of the sample.
template <Vec3 Sample::*V, int I>
double component(const StampedSample& s) {
  return (s.sample.*V)(I);
}
/// Rule count of joint `J` (0-based).
template <int J>
double rules(const StampedSample& s) {
  return s.sample.rules[J];
}
/// The flags `F` per joint as a bit mask: bit j set when joint j + 1's flag is.
template <std::array<bool, 3> Sample::*F>
double mask(const StampedSample& s) {
  const auto& b = s.sample.*F;
  return (b[0] ? 1 : 0) + (b[1] ? 2 : 0) + (b[2] ? 4 : 0);
}

}  // namespace sample_field_detail

/// The fields in order: the row layout of state frames and the column order of every CSV. Joint
/// fields end in _1.._3; tool coordinates in _x/_y/_z are in the base frame {B}. `robot` comes
/// last so that the columns before it keep the indices state frames had before it was added.
inline constexpr auto kSampleFieldTable = [] {
  namespace d = sample_field_detail;
  using S = StampedSample;
  using V = Sample;
  return std::array<SampleField, 43>{{
      {"step", "1", "control step (0 at the start or the last reset)",
       [](const S& s) { return static_cast<double>(s.sample.step); }, true},
      {"time", "s", "simulated time t", [](const S& s) { return s.sample.time; }},
      {"tool_des_x", "m", "desired tool tip, x in {B}", d::component<&V::tool_desired, 0>},
      {"tool_des_y", "m", "desired tool tip, y in {B}", d::component<&V::tool_desired, 1>},
      {"tool_des_z", "m", "desired tool tip, z in {B}", d::component<&V::tool_desired, 2>},
      {"tool_x", "m", "actual tool tip (true state, no noise), x in {B}", d::component<&V::tool_actual, 0>},
      {"tool_y", "m", "actual tool tip (true state, no noise), y in {B}", d::component<&V::tool_actual, 1>},
      {"tool_z", "m", "actual tool tip (true state, no noise), z in {B}", d::component<&V::tool_actual, 2>},
      {"tool_error", "m", "tool error ‖desired − actual‖", [](const S& s) { return s.sample.tool_error; }},
      {"theta_ref_1", "rad", "motor angle reference Θ_ref, joint 1", d::component<&V::angle_desired, 0>},
      {"theta_ref_2", "rad", "motor angle reference Θ_ref, joint 2", d::component<&V::angle_desired, 1>},
      {"theta_ref_3", "rad", "motor angle reference Θ_ref, joint 3", d::component<&V::angle_desired, 2>},
      {"theta_1", "rad", "motor angle Θ (true), joint 1", d::component<&V::angle_actual, 0>},
      {"theta_2", "rad", "motor angle Θ (true), joint 2", d::component<&V::angle_actual, 1>},
      {"theta_3", "rad", "motor angle Θ (true), joint 3", d::component<&V::angle_actual, 2>},
      {"e_1", "rad", "angle error Θ_ref − Θ, joint 1", d::component<&V::angle_error, 0>},
      {"e_2", "rad", "angle error Θ_ref − Θ, joint 2", d::component<&V::angle_error, 1>},
      {"e_3", "rad", "angle error Θ_ref − Θ, joint 3", d::component<&V::angle_error, 2>},
      {"edot_1", "rad/s", "rate error Θ̇_ref − Θ̇, joint 1", d::component<&V::rate_error, 0>},
      {"edot_2", "rad/s", "rate error Θ̇_ref − Θ̇, joint 2", d::component<&V::rate_error, 1>},
      {"edot_3", "rad/s", "rate error Θ̇_ref − Θ̇, joint 3", d::component<&V::rate_error, 2>},
      {"tau_1", "N·m", "commanded motor torque (saturated), joint 1", d::component<&V::torque, 0>},
      {"tau_2", "N·m", "commanded motor torque (saturated), joint 2", d::component<&V::torque, 1>},
      {"tau_3", "N·m", "commanded motor torque (saturated), joint 3", d::component<&V::torque, 2>},
      {"u_fnn_1", "N·m", "fuzzy-neural part of the command, joint 1", d::component<&V::u_fnn, 0>},
      {"u_fnn_2", "N·m", "fuzzy-neural part of the command, joint 2", d::component<&V::u_fnn, 1>},
      {"u_fnn_3", "N·m", "fuzzy-neural part of the command, joint 3", d::component<&V::u_fnn, 2>},
      {"u_smc_1", "N·m", "supervisory / linear part of the command, joint 1", d::component<&V::u_smc, 0>},
      {"u_smc_2", "N·m", "supervisory / linear part of the command, joint 2", d::component<&V::u_smc, 1>},
      {"u_smc_3", "N·m", "supervisory / linear part of the command, joint 3", d::component<&V::u_smc, 2>},
      {"s_1", "rad/s", "sliding surface s, joint 1", d::component<&V::surface, 0>},
      {"s_2", "rad/s", "sliding surface s, joint 2", d::component<&V::surface, 1>},
      {"s_3", "rad/s", "sliding surface s, joint 3", d::component<&V::surface, 2>},
      {"rules_1", "1", "fuzzy rules R, joint 1", d::rules<0>, true},
      {"rules_2", "1", "fuzzy rules R, joint 2", d::rules<1>, true},
      {"rules_3", "1", "fuzzy rules R, joint 3", d::rules<2>, true},
      {"saturated", "1", "bit mask: bit j set when joint j + 1's command was clipped at ±τ_max", d::mask<&V::saturated>,
       true},
      {"at_stop", "1", "bit mask: bit j set when actuator j + 1 was on a stroke hard stop during the step",
       d::mask<&V::at_stop>, true},
      {"disturbances", "1",
       "bit mask of what is active: 1 platform wrench, 2 tool force, 4 motor torque, 8 payload changed, "
       "16 friction changed, 32 fault, 64 sensor noise",
       [](const S& s) { return static_cast<double>(s.sample.disturbances); }, true},
      {"loop_time", "s", "Δt given to the controller's C_t this step", [](const S& s) { return s.sample.loop_time; }},
      {"compute_time", "s", "wall-clock time of reference + control this step (differs between reruns)",
       [](const S& s) { return s.sample.compute_time; }},
      {"wall_ns", "ns",
       "publication time on the steady clock CLOCK_MONOTONIC (`psplab run`: when the row was written), for latency "
       "on the same machine; differs between reruns",
       [](const S& s) { return static_cast<double>(s.wall_ns); }, true},
      {"robot", "1", "whose sample: 0 = main robot, k = ghost k",
       [](const S& s) { return static_cast<double>(s.robot); }, true},
  }};
}();

/// Numbers per sample: the row size of state frames, the columns of every CSV.
inline constexpr std::size_t kSampleFieldCount = kSampleFieldTable.size();

/// The field names in table order (the hello's `sample_fields`).
inline constexpr auto kSampleFieldNames = [] {
  std::array<std::string_view, kSampleFieldCount> names{};
  for (std::size_t i = 0; i < kSampleFieldCount; ++i) names[i] = kSampleFieldTable[i].name;
  return names;
}();

/// The values of one sample, in table order: one state-frame row, one CSV line.
std::array<double, kSampleFieldCount> sample_values(const StampedSample& s);

/// The index of the field `name` in the table, or kSampleFieldCount if there is none.
std::size_t sample_field_index(std::string_view name);

/// The names comma-joined: the header line of every samples CSV (no newline).
std::string sample_fields_csv_header();

}  // namespace psplab
