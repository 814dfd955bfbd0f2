#pragma once
// PID on the motor angle (docs/model.md §5 baseline): u = kp·e + ki·∫e dt + kd·ė, then saturated at
// torque_max. The defaults are the linear part of DGFNC's surface, u = K·s with K = D1/φ =
// 0.005 N·m·s/rad: kd = K, kp = K·k1, ki = K·k2. The whole law is reported as u_smc, and
// s = ė + (kp/kd)·e + (ki/kd)·∫e dt (= u/kd) for comparison with the sliding-mode kinds.
#include <memory>
#include <string_view>

#include "engine/controller.hpp"

namespace psplab {

class Pid final : public JointController {
 public:
  Pid();
  std::string_view kind() const override { return "pid"; }
  std::unique_ptr<JointController> clone() const override;

 private:
  void control(const JointSignals& in, ControlOutput& out) override;
};

}  // namespace psplab
