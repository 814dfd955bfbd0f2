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

// D1 above the largest load the rule base may fail to cancel (the hold torque, 0.0167 N·m nominal and
// 0.0245 N·m with a 2 kg payload), as the paper's eq. 11 needs; SMC and SOFNN keep the paper's 0.01.
constexpr ParamField kDgfncD1Param{
    {.name = "D1",
     .unit = "N·m",
     .min = 0,
     .max = 10,
     .default_value = 0.03,
     .meaning = "supervisory sliding-mode gain: bound on the approximation error it rejects (above the hold torque)"},
    &ControllerParams::d1};

constexpr auto kDgfncParams =
    make_param_table(kK1Param, kK2Param, kDgfncD1Param, kPhiParam, kBoundaryLayerParam, kEtaXiParam, kEtaMParam,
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
