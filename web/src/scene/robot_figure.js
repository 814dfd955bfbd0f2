// One robot drawn in Three.js from the hello's robot description: base triangle, vertical
// actuator rails with carriages, spherical joints, the star platform with its three arms and the
// sleeves that slide on them, and the tool. Sizes of the parts come from the description (solid
// thicknesses are fractions of the base radius); the pose comes from model/kinematics.js.
import * as THREE from "three";

const Z = new THREE.Vector3(0, 0, 1);
const Y = new THREE.Vector3(0, 1, 0);

/** A cylinder mesh along +Y of length 1 (scaled and turned into place by placeBetween). */
function rod(radius, material) {
  const geometry = new THREE.CylinderGeometry(radius, radius, 1, 12, 1);
  return new THREE.Mesh(geometry, material);
}

/** Puts a unit rod from a to b. */
function placeBetween(mesh, a, b) {
  const dir = new THREE.Vector3().subVectors(b, a);
  const length = dir.length();
  mesh.position.copy(a).addScaledVector(dir, 0.5);
  mesh.scale.set(1, Math.max(length, 1e-9), 1);
  mesh.quaternion.setFromUnitVectors(Y, dir.normalize());
}

export class RobotFigure {
  /**
   * @param {object} robot      hello.robot (base_points, stroke, arm_length, arm_directions, tool_offset, base_radius
   *   …)
   * @param {object} style      { color: 0xRRGGBB, opacity: 1 for the main robot, < 1 for a ghost, base: draw the base }
   */
  constructor(robot, { color, opacity = 1, base = true }) {
    const rb = robot.base_radius;
    const translucent = opacity < 1;
    this.materials = [];
    const mat = (c) => {
      const m =
        new THREE.MeshLambertMaterial({ color: c, transparent: translucent, opacity, depthWrite: !translucent });
      this.materials.push(m);
      return m;
    };
    const steel = mat(translucent ? color : 0x8a9099);
    const accent = mat(color);
    const dark = mat(translucent ? color : 0x3a3f45);
    this.group = new THREE.Group();

    if (base) {
      const shape = new THREE.Shape(robot.base_points.map(([x, y]) => new THREE.Vector2(x, y)));
      const plate = new THREE.Mesh(new THREE.ShapeGeometry(shape), mat(0xc9ccd1));
      plate.material.side = THREE.DoubleSide;
      this.group.add(plate);
      const outline = new THREE.LineLoop(
        new THREE.BufferGeometry().setFromPoints(robot.base_points.map(([x, y]) => new THREE.Vector3(x, y, 0.0005))),
        new THREE.LineBasicMaterial({ color: 0x555a60 }),
      );
      this.materials.push(outline.material);
      this.group.add(outline);
      // Rails: vertical, from the base plane to a little above the top of the stroke.
      const railTop = robot.stroke[1] + 0.1 * rb;
      for (const [x, y] of robot.base_points) {
        const rail = rod(0.04 * rb, dark);
        placeBetween(rail, new THREE.Vector3(x, y, 0), new THREE.Vector3(x, y, railTop));
        this.group.add(rail);
      }
    }

    const carriageSize = 0.16 * rb;
    this.carriages = robot.base_points.map(() => {
      const m = new THREE.Mesh(new THREE.BoxGeometry(carriageSize, carriageSize, carriageSize * 0.8), accent);
      this.group.add(m);
      return m;
    });
    this.joints = robot.base_points.map(() => {
      const m = new THREE.Mesh(new THREE.SphereGeometry(0.06 * rb, 16, 10), dark);
      this.group.add(m);
      return m;
    });

    // The platform in its own frame {T}: arms along u_i, sleeves at s_i along them, tool along z.
    this.platform = new THREE.Group();
    this.group.add(this.platform);
    const hub = new THREE.Mesh(new THREE.CylinderGeometry(0.12 * rb, 0.12 * rb, 0.05 * rb, 24), accent);
    hub.quaternion.setFromUnitVectors(Y, Z);
    this.platform.add(hub);
    this.sleeves = [];
    this.arms = robot.arm_directions.map(([ux, uy, uz]) => {
      const u = new THREE.Vector3(ux, uy, uz);
      const arm = rod(0.025 * rb, steel);
      placeBetween(arm, new THREE.Vector3(), u.clone().multiplyScalar(robot.arm_length));
      this.platform.add(arm);
      const sleeve = new THREE.Mesh(new THREE.CylinderGeometry(0.05 * rb, 0.05 * rb, 0.2 * rb, 14), accent);
      sleeve.quaternion.setFromUnitVectors(Y, u);
      this.platform.add(sleeve);
      this.sleeves.push({ mesh: sleeve, dir: u });
      return arm;
    });
    const tool = rod(0.02 * rb, dark);
    placeBetween(tool, new THREE.Vector3(), new THREE.Vector3(0, 0, robot.tool_offset));
    this.platform.add(tool);
    const tip = new THREE.Mesh(new THREE.ConeGeometry(0.04 * rb, 0.1 * rb, 14), accent);
    tip.quaternion.setFromUnitVectors(Y, Z.clone().negate());
    tip.position.set(0, 0, robot.tool_offset + 0.05 * rb);
    this.platform.add(tip);
    this.baseXY = robot.base_points;
    this.carriageHalf = carriageSize * 0.4;
  }

  /** Moves every part to `pose` (model/kinematics.js forwardKinematics). */
  setPose(pose) {
    pose.joints.forEach(([x, y, z], i) => {
      this.joints[i].position.set(x, y, z);
      this.carriages[i].position.set(x, y, z - this.carriageHalf);
    });
    const R = pose.rotation;
    const m = new THREE.Matrix4().set(R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0, 0, 0, 0, 1);
    this.platform.quaternion.setFromRotationMatrix(m);
    this.platform.position.set(...pose.centre);
    this.sleeves.forEach((s, i) => s.mesh.position.copy(s.dir).multiplyScalar(pose.slides[i]));
  }

  dispose() {
    this.group.traverse((o) => o.geometry?.dispose());
    for (const m of this.materials) m.dispose();
  }
}
