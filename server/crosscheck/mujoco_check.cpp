#include "server/crosscheck/mujoco_check.hpp"

#include <mujoco/mujoco.h>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "engine/integrator.hpp"
#include "server/crosscheck/mujoco_model.hpp"

namespace psplab {
namespace {

/// Actuator trajectory sampled at the end of each control period.
struct Track {
  std::vector<Vec3> d, dd;
};

RobotModel comparison_model(const CrossCheckConfig& c) {
  RobotParams p;
  p.coulomb_friction = 0.0;
  p.viscous_friction = c.viscous_friction;
  p.payload_mass = c.payload_mass;
  return RobotModel(p);
}

Vec3 torque_at(const CrossCheckConfig& c, const Vec3& hold, double t) {
  Vec3 tau;
  for (int i = 0; i < 3; ++i)
    tau[i] = hold[i] + c.torque_amplitude[i] * std::sin(2 * kPi * c.torque_frequency[i] * t + i);
  return tau;
}

long periods(const CrossCheckConfig& c) { return std::lround(c.duration / c.control_period); }

Track run_psplab(const RobotModel& model, const CrossCheckConfig& c, const Vec3& hold) {
  Track track;
  RobotState state = state_at_rest(c.start);
  PlantInputs in = nominal_inputs(model);
  const double h = c.control_period / c.substeps;
  for (long k = 0; k < periods(c); ++k) {
    in.motor_torque = torque_at(c, hold, static_cast<double>(k) * c.control_period);
    for (int s = 0; s < c.substeps; ++s) {
      const StepReport r = integrate(model, state, in, h);
      if (r.fault != Fault::none || r.at_stop[0] || r.at_stop[1] || r.at_stop[2])
        throw std::runtime_error("cross-check: the psplab run left the stroke or the workspace");
    }
    track.d.push_back(state.position);
    track.dd.push_back(state.velocity);
  }
  return track;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

/// Loads MJCF text through MuJoCo's virtual file system.
std::unique_ptr<mjModel, ModelDeleter> load_mjcf(const std::string& xml) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "psplab.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(xml.size())) != 0) throw std::runtime_error("MuJoCo VFS full");
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[mj_findFileVFS(&vfs, name)]));
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (!m) throw std::runtime_error(std::string("MuJoCo refused the model: ") + error);
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

CrossCheckRun run_mujoco(const RobotModel& model, const CrossCheckConfig& c, const Vec3& hold, const Track& ref,
                         double constraint_time, double timestep) {
  MjcfOptions o;
  o.timestep = timestep;
  o.constraint_time = constraint_time;
  o.payload_mass = c.payload_mass;
  const auto m = load_mjcf(robot_mjcf(model, c.start, o));
  const std::unique_ptr<mjData, DataDeleter> data(mj_makeData(m.get()));
  int qadr[3], vadr[3];
  constexpr const char* kJoints[3] = {"d0", "d1", "d2"};
  for (int i = 0; i < 3; ++i) {
    const int joint = mj_name2id(m.get(), mjOBJ_JOINT, kJoints[i]);
    qadr[i] = m->jnt_qposadr[joint];
    vadr[i] = m->jnt_dofadr[joint];
  }
  const long steps = std::lround(c.control_period / timestep);
  CrossCheckRun run{constraint_time, timestep, 0, 0, 0};
  for (long k = 0; k < periods(c); ++k) {
    const Vec3 tau = torque_at(c, hold, static_cast<double>(k) * c.control_period);
    for (int i = 0; i < 3; ++i) data->ctrl[i] = tau[i];
    for (long s = 0; s < steps; ++s) {
      mj_step(m.get(), data.get());
      for (int e = 0; e < data->nefc; ++e)
        run.constraint_gap = std::max(run.constraint_gap, std::abs(data->efc_pos[e]));
    }
    for (int i = 0; i < 3; ++i) {
      run.position_error = std::max(run.position_error, std::abs(c.start[i] + data->qpos[qadr[i]] - ref.d[k][i]));
      run.velocity_error = std::max(run.velocity_error, std::abs(data->qvel[vadr[i]] - ref.dd[k][i]));
    }
  }
  return run;
}

}  // namespace

CrossCheckResult cross_check_mujoco(const CrossCheckConfig& c,
                                    const std::vector<std::pair<double, double>>& stiffnesses) {
  const RobotModel model = comparison_model(c);
  const Vec3 hold = evaluate_dynamics(model, c.start, Vec3::Zero(), c.payload_mass).terms.gravity / model.screw_ratio();
  const Track ref = run_psplab(model, c, hold);
  CrossCheckResult result;
  result.mujoco_version = mj_versionString();
  Vec3 lo = c.start, hi = c.start;
  for (std::size_t k = 0; k < ref.d.size(); ++k) {
    lo = lo.cwiseMin(ref.d[k]);
    hi = hi.cwiseMax(ref.d[k]);
    result.speed = std::max(result.speed, ref.dd[k].cwiseAbs().maxCoeff());
  }
  result.travel = (hi - lo).maxCoeff();
  for (const auto& [constraint_time, timestep] : stiffnesses)
    result.runs.push_back(run_mujoco(model, c, hold, ref, constraint_time, timestep));
  return result;
}

}  // namespace psplab
