#pragma once
// One compact row of the history recorder (session_history.hpp): what the dashboard's plots and
// 3D view draw of one sample (tool error; Θ_ref and Θ; τ with its FNN and SMC parts; s; rules),
// 56 bytes where the ring's sample takes ~480. The tool tip, desired and actual, is not stored:
// it comes back by forward kinematics of Θ_ref and Θ (Θ_ref = κ·IK(desired tool), Θ = κ·d).
//
// Precision, read back against the sample: Θ_ref within 1.6e-5 rad (float32 at ≤ 300 rad: 2.4e-8 m
// of carriage travel); e = Θ_ref − Θ to float32's 6e-8 of itself, so Θ = Θ_ref − e keeps its
// difference from Θ_ref and the tool tips theirs (the tool error, a few µm, to ~1e-10 m); the tool
// error to 6e-8 of itself; τ, u_fnn, u_smc and s as halves (half_float.hpp: 4.9e-4 of the value,
// steps of 6e-8 below 6.1e-5, at most ±65504).
#include <array>
#include <cstdint>
#include <string_view>

#include "engine/robot_model.hpp"
#include "server/io/sample_fields.hpp"
#include "server/live/command.hpp"

namespace psplab::live {

/// flags: the row holds a sample (a tier's slots of steps it never got do not).
inline constexpr std::uint8_t kRowHeld = 0x80;
/// flags: bit j set when joint j + 1's command was clipped (Sample::saturated).
inline constexpr std::uint8_t kRowSaturatedShift = 0;
/// flags: bit 3 + j set when actuator j + 1 was on a hard stop (Sample::at_stop).
inline constexpr std::uint8_t kRowAtStopShift = 3;

struct HistoryRow {
  std::array<float, 3> theta_ref{};        ///< Θ_ref [rad]
  std::array<float, 3> angle_error{};      ///< e = Θ_ref − Θ [rad] (true state)
  float tool_error = 0;                    ///< ‖desired − actual tool tip‖ [m]
  std::array<std::uint16_t, 3> torque{};   ///< τ, commanded and saturated [N·m], half
  std::array<std::uint16_t, 3> u_fnn{};    ///< fuzzy-neural part [N·m], half
  std::array<std::uint16_t, 3> u_smc{};    ///< supervisory / linear part [N·m], half
  std::array<std::uint16_t, 3> surface{};  ///< sliding surface s [rad/s], half
  std::array<std::uint8_t, 3> rules{};     ///< R per joint (r_max ≤ 200)
  std::uint8_t flags = 0;                  ///< kRowHeld | saturated << 0 | at_stop << 3
};
static_assert(sizeof(HistoryRow) == 56, "the budget (session_history.hpp) counts 56-byte rows");

/// The sample fields a row gives back, in the sample field table's order (server/io/sample_fields.hpp):
/// every field but edot_*, disturbances, loop_time, compute_time and wall_ns.
inline constexpr std::array<std::string_view, 36> kHistoryFields = {
    "step",       "time",        "tool_des_x",  "tool_des_y",  "tool_des_z", "tool_x",  "tool_y",  "tool_z",
    "tool_error", "theta_ref_1", "theta_ref_2", "theta_ref_3", "theta_1",    "theta_2", "theta_3", "e_1",
    "e_2",        "e_3",         "tau_1",       "tau_2",       "tau_3",      "u_fnn_1", "u_fnn_2", "u_fnn_3",
    "u_smc_1",    "u_smc_2",     "u_smc_3",     "s_1",         "s_2",        "s_3",     "rules_1", "rules_2",
    "rules_3",    "saturated",   "at_stop",     "robot"};

/// The row of a sample (held).
HistoryRow encode_row(const Sample& s);

/// The sample a row of `robot` at `step` stands for: the fields of kHistoryFields, with the tool
/// tips by forward kinematics of `model` and time = step · control_period [s] (as the simulation
/// counts it); the other fields 0.
StampedSample decode_row(const HistoryRow& row, std::int64_t step, RobotId robot, const RobotModel& model,
                         double control_period);

}  // namespace psplab::live
