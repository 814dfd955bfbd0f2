#pragma once
// Seeded random interaction sequences: what a class does to the live robot, as a scenario timeline.
// Sequence `seed` on a scenario (any trajectory and controller) is 2–4 changes, the first at
// t ∈ [2, 4] s and each next one 1–5 s later, each drawn uniformly from the kinds
//   push        a tool-tip force impulse of 5–30 N in a random horizontal direction, 50 ms;
//   gain        one gain of the scenario's controller (DGFNC/SOFNN/SMC: k1, k2, D1, eta_xi;
//               PID: kp, ki, kd) scaled by a log-uniform factor in [0.5, 2];
//   payload     a payload of 0–2 kg;
//   trajectory  a switch (joined over the default ramp-in) to another circle (r 10–40 mm, T 3–8 s),
//               helix, figure eight or point;
//   torque_step a motor-torque step of ±2–8 mN·m on one motor, for 0.5–3 s;
//   noise       Gaussian sensor noise of level L ∈ [1, 20] (angle_std L·1e-4 rad, rate_std L·0.01 rad/s).
// The run ends 5 s after the last change; the window "end" covers its last 2 s. A sequence "ends
// tracking" when the run completes without a fault and the tool-error RMS over "end" is ≤ 50 µm.
// The draws depend only on the seed, so the same seed gives the same sequence for every controller.
// An intensity k scales the push forces, payloads and torque steps by k (k = 2: a rougher class), and
// gain changes may scale another controller's values (e.g. the paper preset's: gains typed in on the
// paper's scale, whatever the scenario's controller starts with).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace psplab {

/// Time from the last change to the end of a sequence's run [s].
inline constexpr double kInteractionSettle = 5.0;
/// Length of the closing window "end" [s].
inline constexpr double kInteractionEndWindow = 2.0;

/// The kinds of change, in the order of the file comment.
const std::vector<std::string>& interaction_kinds();

/// Limits of the intensity.
inline constexpr double kMinInteractionIntensity = 0.1;
inline constexpr double kMaxInteractionIntensity = 4.0;

/// Writes sequence `seed` into `scenario`: its timeline (appended after any entries already there),
/// duration and the output window "end". Gains are scaled from the values the scenario's controller
/// (kind, preset, params) starts with; pushes, payloads and torque steps by `intensity`. Returns the
/// kinds of its changes, in time order. With `gains_from` (a controller object {"kind", "preset"?,
/// "params"?} of the same kind), gain changes scale its values instead of the scenario's.
std::vector<std::string> write_interaction_sequence(nlohmann::json& scenario, std::uint64_t seed,
                                                    double intensity = 1.0, const nlohmann::json& gains_from = nullptr);

}  // namespace psplab
