#include "server/report/report_builder.hpp"

#include "server/report/plots.hpp"

namespace psplab::report_detail {

void Report::mujoco() {
  const std::vector<std::pair<double, double>> levels =
      o_.quick ? std::vector<std::pair<double, double>>{{1e-3, 1e-4}, {2e-4, 1e-4}, {1e-4, 5e-5}}
               : std::vector<std::pair<double, double>>{{2e-3, 1e-4}, {1e-3, 1e-4}, {5e-4, 1e-4},
                                                        {2e-4, 1e-4}, {1e-4, 5e-5}, {5e-5, 2.5e-5}};
  log_ << "report: MuJoCo cross-check (" << levels.size() << " stiffnesses)\n";
  const CrossCheckConfig config;
  mujoco_ = cross_check_mujoco(config, levels);
  body_ +=
      "## Cross-validation against MuJoCo " + mujoco_.mujoco_version +
      "\n\nThe same robot in MuJoCo (`server/crosscheck/mujoco_model.cpp` writes the MJCF from RobotParams: carriages "
      "on slide joints "
      "with the rotor inertia as armature and the viscous motor friction as damping, the platform and payload as one "
      "free "
      "body, one light slider per arm on a slide joint, each closed chain a `connect` equality constraint), the same "
      "open-loop motor torques (hold torque + sines of 0.06/0.05/0.04 N·m at 1.5/2/2.5 Hz, held over 1 ms) from the "
      "same "
      "start at rest, d = (0.25, 0.27, 0.22) m, for " +
      fixed(config.duration, 1) + " s, with gravity, a " + fixed(config.payload_mass, 1) +
      " kg payload and b_m = " + sig(config.viscous_friction) +
      " N·m·s/rad (Coulomb friction 0: MuJoCo has no tanh law). psplab integrates with RK4 at " +
      sig(config.control_period / config.substeps * 1e3) +
      " ms, MuJoCo with RK4 at the step shown. The actuators "
      "travel up to " +
      fixed(1e3 * mujoco_.travel, 1) + " mm at up to " + fixed(1e3 * mujoco_.speed, 0) +
      " mm/s. Errors are the largest over time and actuators; the loop-closure gap is MuJoCo's largest constraint "
      "violation. `ctest -R MujocoCheck` keeps this as a test.\n\n";
  MarkdownTable t({"constraint time constant [ms]", "MuJoCo step [ms]", "position error [µm]", "% of travel",
                   "velocity error [mm/s]", "% of max speed", "loop-closure gap [µm]"});
  std::vector<std::vector<double>> data;
  for (const CrossCheckRun& r : mujoco_.runs) {
    t.add({sig(1e3 * r.constraint_time), sig(1e3 * r.timestep), sig(1e6 * r.position_error, 2),
           sig(100 * r.position_error / mujoco_.travel, 2), sig(1e3 * r.velocity_error, 2),
           sig(100 * r.velocity_error / mujoco_.speed, 2), sig(1e6 * r.constraint_gap, 2)});
    data.push_back(
        {1e3 * r.constraint_time, 100 * r.position_error / mujoco_.travel, 100 * r.velocity_error / mujoco_.speed});
  }
  write_data(o_.out / "data" / "mujoco.dat",
             {"constraint_time_ms", "position_error_pct_travel", "velocity_error_pct_speed"}, data);
  table("mujoco", t);
  figure(
      "mujoco",
      "psplab against MuJoCo: the largest actuator position error (% of the travel) and velocity error (% of the "
      "largest speed) as MuJoCo's loop closures stiffen; the dashed line is 0.1 %.",
      700, 450,
      "set logscale xy\nset xlabel 'constraint time constant [ms]'\nset ylabel 'largest error [%]'\nset key top left\n"
      "plot 'data/mujoco.dat' u 1:2 w lp lt 1 pt 7 title 'position / travel', '' u 1:3 w lp lt 3 pt 5 title 'velocity "
      "/ max speed', "
      "0.1 w l lt 2 dt 2 title '0.1 %'\n");
}

}  // namespace psplab::report_detail
