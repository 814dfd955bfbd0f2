#pragma once
// Sliding-mode control alone (docs/model.md §5 baseline) and the sliding surface and supervisory term
// that DGFNC and SOFNN share with it (paper eq. 5 and 8):
//   s = ė + k1·e + k2·∫e dt,   u_H = D1·sat(s/φ) (boundary layer on) or D1·sgn(s) (off).
// With D1 below the 0.017 N·m that holds the robot against gravity, SMC alone sags: the
// supervisor only bounds the approximation error of the FNN, as in the paper's theory.
#include <memory>
#include <string_view>

#include "engine/controller.hpp"

namespace psplab {

inline constexpr ParamField kK1Param{{.name = "k1",
                                      .unit = "1/s",
                                      .min = 0,
                                      .max = 1e4,
                                      .default_value = 40,
                                      .meaning = "weight of the error e in the sliding surface s",
                                      .min_exclusive = true},
                                     &ControllerParams::k1};
inline constexpr ParamField kK2Param{{.name = "k2",
                                      .unit = "1/s²",
                                      .min = 0,
                                      .max = 1e6,
                                      .default_value = 400,
                                      .meaning = "weight of the error integral in the sliding surface s"},
                                     &ControllerParams::k2};
inline constexpr ParamField kD1Param{
    {.name = "D1",
     .unit = "N·m",
     .min = 0,
     .max = 10,
     .default_value = 0.01,
     .meaning = "supervisory sliding-mode gain: bound on the approximation error it rejects"},
    &ControllerParams::d1};
inline constexpr ParamField kPhiParam{{.name = "phi",
                                       .unit = "rad/s",
                                       .min = 0,
                                       .max = 1e3,
                                       .default_value = 2.0,
                                       .meaning = "boundary-layer width: u_H is linear in s for |s| < phi",
                                       .min_exclusive = true},
                                      &ControllerParams::phi};
inline constexpr ParamField kBoundaryLayerParam{
    {.name = "boundary_layer",
     .unit = "-",
     .min = 0,
     .max = 1,
     .default_value = 1,
     .meaning = "1: u_H = D1·sat(s/phi) (smooth); 0: u_H = D1·sgn(s) (chatters)",
     .integer = true},
    &ControllerParams::boundary_layer};

/// Supervisory term u_H [N·m] for surface value s [rad/s]: D1·sat(s/φ) with the boundary layer,
/// D1·sgn(s) without (sgn(0) = 0).
double hitting_control(double s, const ControllerParams& params);

/// SMC alone: u = D1·sat(s/φ) (or D1·sgn(s)), reported as u_smc. Parameters: k1, k2, D1, phi,
/// boundary_layer, torque_max, with DGFNC's defaults.
class SlidingMode final : public JointController {
 public:
  SlidingMode();
  std::string_view kind() const override { return "smc"; }
  std::unique_ptr<JointController> clone() const override;

 private:
  void control(const JointSignals& in, ControlOutput& out) override;
};

}  // namespace psplab
