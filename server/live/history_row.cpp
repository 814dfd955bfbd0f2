#include "server/live/history_row.hpp"

#include <algorithm>

#include "engine/kinematics.hpp"
#include "server/live/half_float.hpp"

namespace psplab::live {
namespace {

std::array<std::uint16_t, 3> halves(const Vec3& v) { return {to_half(v[0]), to_half(v[1]), to_half(v[2])}; }

Vec3 from_halves(const std::array<std::uint16_t, 3>& h) { return {from_half(h[0]), from_half(h[1]), from_half(h[2])}; }

std::array<float, 3> floats(const Vec3& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

Vec3 from_floats(const std::array<float, 3>& f) { return {f[0], f[1], f[2]}; }

unsigned mask(const std::array<bool, 3>& b) { return (b[0] ? 1u : 0u) | (b[1] ? 2u : 0u) | (b[2] ? 4u : 0u); }

std::array<bool, 3> unmask(unsigned bits) { return {(bits & 1u) != 0, (bits & 2u) != 0, (bits & 4u) != 0}; }

}  // namespace

HistoryRow encode_row(const Sample& s) {
  HistoryRow row;
  row.theta_ref = floats(s.angle_desired);
  row.angle_error = floats(s.angle_error);
  row.tool_error = static_cast<float>(s.tool_error);
  row.torque = halves(s.torque);
  row.u_fnn = halves(s.u_fnn);
  row.u_smc = halves(s.u_smc);
  row.surface = halves(s.surface);
  for (int j = 0; j < 3; ++j) row.rules[j] = static_cast<std::uint8_t>(std::clamp(s.rules[j], 0, 255));
  row.flags = static_cast<std::uint8_t>(kRowHeld | mask(s.saturated) << kRowSaturatedShift |
                                        mask(s.at_stop) << kRowAtStopShift);
  return row;
}

StampedSample decode_row(const HistoryRow& row, std::int64_t step, RobotId robot, const RobotModel& model,
                         double control_period) {
  StampedSample out;
  out.robot = robot;
  Sample& s = out.sample;
  s.step = step;
  s.time = static_cast<double>(step) * control_period;
  s.angle_desired = from_floats(row.theta_ref);
  s.angle_error = from_floats(row.angle_error);
  s.angle_actual = s.angle_desired - s.angle_error;
  s.tool_desired = forward_kinematics(model, s.angle_desired / model.screw_ratio()).tool;
  s.tool_actual = forward_kinematics(model, s.angle_actual / model.screw_ratio()).tool;
  s.tool_error = row.tool_error;
  s.torque = from_halves(row.torque);
  s.u_fnn = from_halves(row.u_fnn);
  s.u_smc = from_halves(row.u_smc);
  s.surface = from_halves(row.surface);
  for (int j = 0; j < 3; ++j) s.rules[j] = row.rules[j];
  s.saturated = unmask(static_cast<unsigned>(row.flags >> kRowSaturatedShift) & 7u);
  s.at_stop = unmask(static_cast<unsigned>(row.flags >> kRowAtStopShift) & 7u);
  return out;
}

}  // namespace psplab::live
