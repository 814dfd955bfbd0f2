#include "server/crosscheck/mujoco_model.hpp"

#include <sstream>

#include "engine/kinematics.hpp"

namespace psplab {
namespace {

/// "x y z" at full precision.
std::string triple(const Vec3& v) {
  std::ostringstream os;
  os.precision(17);
  os << v.x() << ' ' << v.y() << ' ' << v.z();
  return os.str();
}

}  // namespace

std::string robot_mjcf(const RobotModel& model, const Vec3& d0, const MjcfOptions& o) {
  const RobotParams& p = model.params();
  const PlatformPose pose = forward_kinematics(model, d0);
  if (const Reach r = check_workspace(model, d0, pose); r != Reach::ok)
    throw ModelError("d0", std::string("start pose outside the workspace: ") + to_string(r));
  const double k = model.screw_ratio();

  // Platform and payload as one rigid body in {T}: centre of mass on the normal, parallel axes.
  const double mass = p.platform_mass + o.payload_mass;
  const double com = o.payload_mass * p.tool_offset / mass;
  const double lever = p.platform_mass * com * com + o.payload_mass * (p.tool_offset - com) * (p.tool_offset - com);
  const Vec3 inertia(p.platform_inertia.x() + lever, p.platform_inertia.y() + lever, p.platform_inertia.z());
  const Eigen::Quaterniond q(pose.rotation);
  const double slider_inertia = o.slider_mass * 1e-4;  // a 1 cm particle

  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"psplab-3psp\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << o.timestep << "\" integrator=\"RK4\" gravity=\"0 0 " << -p.gravity
    << "\" tolerance=\"1e-12\" iterations=\"200\" solver=\"Newton\">\n"
    << "    <flag contact=\"disable\"/>\n  </option>\n"
    << "  <worldbody>\n";
  for (int i = 0; i < 3; ++i) {
    x << "    <body name=\"carriage" << i << "\" pos=\"" << triple(pose.joint[i]) << "\">\n"
      << "      <inertial pos=\"0 0 0\" mass=\"" << p.carriage_mass << "\" diaginertia=\"1e-6 1e-6 1e-6\"/>\n"
      << "      <joint name=\"d" << i << "\" type=\"slide\" axis=\"0 0 1\" armature=\"" << p.rotor_inertia * k * k
      << "\" damping=\"" << p.viscous_friction * k * k << "\"/>\n"
      << "    </body>\n";
  }
  x << "    <body name=\"platform\" pos=\"" << triple(pose.centre) << "\" quat=\"" << q.w() << ' ' << q.x() << ' '
    << q.y() << ' ' << q.z() << "\">\n"
    << "      <freejoint name=\"platform\"/>\n"
    << "      <inertial pos=\"0 0 " << com << "\" mass=\"" << mass << "\" diaginertia=\"" << triple(inertia)
    << "\"/>\n";
  for (int i = 0; i < 3; ++i) {
    x << "      <body name=\"slider" << i << "\" pos=\"" << triple(pose.slide[i] * model.arm_dir(i)) << "\">\n"
      << "        <inertial pos=\"0 0 0\" mass=\"" << o.slider_mass << "\" diaginertia=\"" << slider_inertia << ' '
      << slider_inertia << ' ' << slider_inertia << "\"/>\n"
      << "        <joint name=\"s" << i << "\" type=\"slide\" axis=\"" << triple(model.arm_dir(i)) << "\"/>\n"
      << "      </body>\n";
  }
  x << "    </body>\n  </worldbody>\n  <equality>\n";
  for (int i = 0; i < 3; ++i)
    x << "    <connect body1=\"slider" << i << "\" body2=\"carriage" << i << "\" anchor=\"0 0 0\" solref=\""
      << o.constraint_time << " 1\" solimp=\"0.9999 0.9999 0.001 0.5 2\"/>\n";
  x << "  </equality>\n  <actuator>\n";
  for (int i = 0; i < 3; ++i) x << "    <motor name=\"m" << i << "\" joint=\"d" << i << "\" gear=\"" << k << "\"/>\n";
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

}  // namespace psplab
