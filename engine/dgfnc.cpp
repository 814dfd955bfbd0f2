#include "engine/dgfnc.hpp"

#include <cmath>

#include "engine/sliding_mode.hpp"

namespace psplab {

namespace {

constexpr ParamField kCThParam{{.name = "c_th",
                                .unit = "-",
                                .min = 0,
                                .max = 1e9,
                                .default_value = 0.02,
                                .meaning = "a rule is added when C_add = C_R·C_t·C_e·C_Γ exceeds this"},
                               &ControllerParams::c_th};
constexpr ParamField kTMaxParam{
    {.name = "t_max",
     .unit = "s",
     .min = 0,
     .max = 1,
     .default_value = 0.9e-3,
     .meaning = "control-loop time budget: C_t = 1 − loop_time/t_max, no growth at or above it",
     .min_exclusive = true},
    &ControllerParams::t_max};

// D1 above the largest load the rule base may fail to cancel: the hold torque (0.0167 N·m nominal,
// 0.0245 N·m with 2 kg) and what a 60 N push at the tool leaves, so that the supervisor does not
// saturate after a push; φ is widened with it so that the slope D1/φ = 0.016 N·m/(rad/s) inside the
// layer, which sets how much sensor noise reaches the motor, stays that of the old 0.03/2
// (docs/dgfnc-defaults.md). SMC and SOFNN keep the paper's 0.01 N·m and 2 rad/s.
constexpr ParamField kDgfncD1Param{
    {.name = "D1",
     .unit = "N·m",
     .min = 0,
     .max = 10,
     .default_value = 0.08,
     .meaning = "supervisory sliding-mode gain: bound on the approximation error it rejects (above the hold torque)"},
    &ControllerParams::d1};
constexpr ParamField kDgfncPhiParam{{.name = "phi",
                                     .unit = "rad/s",
                                     .min = 0,
                                     .max = 1e3,
                                     .default_value = 5.0,
                                     .meaning = "boundary-layer width: u_H is linear in s for |s| < phi",
                                     .min_exclusive = true},
                                    &ControllerParams::phi};

constexpr auto kDgfncParams =
    make_param_table(kK1Param, kK2Param, kDgfncD1Param, kDgfncPhiParam, kBoundaryLayerParam, kEtaXiParam, kEtaMParam,
                     kSigmaCParam, kGammaThParam, kEThParam, kCThParam, kTMaxParam, kRMaxParam, kHParam,
                     kTorqueMaxParam, kXiMaxParam, kCentreMaxParam, kELeakageParam, kDeadZoneParam, kAntiWindupParam);

}  // namespace

Dgfnc::Dgfnc() : FuzzyNeuralController(kDgfncParams) {}

std::unique_ptr<JointController> Dgfnc::clone() const { return std::make_unique<Dgfnc>(*this); }

void Dgfnc::learn_structure(const JointSignals& in, const ControlOutput& out, double max_firing) {
  const ControllerParams& p = params();
  const double c_rules = 1 - static_cast<double>(rules().size()) / p.r_max;
  const double c_time = 1 - in.loop_time / p.t_max;
  const double c_error = std::abs(out.error) / p.e_th;
  const double c_firing = max_firing < p.gamma_th ? 1 : 0;
  if (c_rules * c_time * c_error * c_firing > p.c_th) add_rule(out);
}

}  // namespace psplab
