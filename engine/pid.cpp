#include "engine/pid.hpp"

namespace psplab {

namespace {

constexpr ParamField kKpParam{{.name = "kp",
                               .unit = "N·m/rad",
                               .min = 0,
                               .max = 1e3,
                               .default_value = 0.2,
                               .meaning = "proportional gain on the angle error e"},
                              &ControllerParams::kp};
constexpr ParamField kKiParam{{.name = "ki",
                               .unit = "N·m/(rad·s)",
                               .min = 0,
                               .max = 1e4,
                               .default_value = 2.0,
                               .meaning = "integral gain on the error integral"},
                              &ControllerParams::ki};
constexpr ParamField kKdParam{{.name = "kd",
                               .unit = "N·m·s/rad",
                               .min = 0,
                               .max = 10,
                               .default_value = 0.005,
                               .meaning = "derivative gain on the rate error (> 0: it normalises the reported s)",
                               .min_exclusive = true},
                              &ControllerParams::kd};

constexpr auto kPidParams = make_param_table(kKpParam, kKiParam, kKdParam, kTorqueMaxParam);

}  // namespace

Pid::Pid() : JointController(kPidParams) {}

std::unique_ptr<JointController> Pid::clone() const { return std::make_unique<Pid>(*this); }

void Pid::control(const JointSignals& /*in*/, ControlOutput& out) {
  const ControllerParams& p = params();
  out.u_smc = p.kp * out.error + p.ki * integral() + p.kd * out.error_rate;
  out.s = surface(out, p.kp / p.kd, p.ki / p.kd);
}

}  // namespace psplab
