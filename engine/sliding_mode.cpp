#include "engine/sliding_mode.hpp"

#include <algorithm>

namespace psplab {

namespace {

constexpr auto kSmcParams =
    make_param_table(kK1Param, kK2Param, kD1Param, kPhiParam, kBoundaryLayerParam, kTorqueMaxParam);

}  // namespace

double hitting_control(double s, const ControllerParams& params) {
  if (params.boundary_layer != 0) return params.d1 * std::clamp(s / params.phi, -1.0, 1.0);
  return params.d1 * static_cast<double>((s > 0) - (s < 0));
}

SlidingMode::SlidingMode() : JointController(kSmcParams) {}

std::unique_ptr<JointController> SlidingMode::clone() const { return std::make_unique<SlidingMode>(*this); }

void SlidingMode::control(const JointSignals& /*in*/, ControlOutput& out) {
  out.s = surface(out, params().k1, params().k2);
  out.u_smc = hitting_control(out.s, params());
}

}  // namespace psplab
