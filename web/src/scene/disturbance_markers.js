// Markers where a disturbance hit: a sphere at the tool tip at the step it started and, for a
// force on the platform or the tool, an arrow along the force. The newest few are kept.
import * as THREE from "three";

const KEEP = 6;

export class DisturbanceMarkers {
  /** @param {number} scale a length of the robot (the base radius) to size the markers */
  constructor(scale) {
    this.scale = scale;
    this.group = new THREE.Group();
    this.items = [];
    this.material = new THREE.MeshLambertMaterial({ color: 0xd62828 });
    this.sphere = new THREE.SphereGeometry(0.04 * scale, 16, 10);
  }

  /**
   * @param {number[]} at     where [m], {B}
   * @param {number[]|null} force  [N] or null (a motor torque, a payload …)
   */
  add(at, force) {
    const g = new THREE.Group();
    const s = new THREE.Mesh(this.sphere, this.material);
    s.position.set(...at);
    g.add(s);
    if (force && Math.hypot(...force) > 0) {
      const dir = new THREE.Vector3(...force).normalize();
      const length = 0.6 * this.scale;
      const origin = new THREE.Vector3(...at).addScaledVector(dir, -length);
      g.add(new THREE.ArrowHelper(dir, origin, length, 0xd62828, 0.2 * length, 0.1 * length));
    }
    this.group.add(g);
    this.items.push(g);
    while (this.items.length > KEEP) this.remove(this.items.shift());
  }

  remove(g) {
    this.group.remove(g);
    g.traverse((o) => {
      if (o.type === "ArrowHelper") o.dispose();
    });
  }

  clear() {
    while (this.items.length) this.remove(this.items.shift());
  }
}
