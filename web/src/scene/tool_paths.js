// The desired path and the actual tool traces of the last N seconds as lines, with the error
// optionally magnified: an exaggeration k draws each actual point at desired + k·(actual − desired),
// so micrometre deviations become visible; k = 1 is the true trace.
import * as THREE from "three";

export class ToolPath {
  /**
   * @param {number} capacity points kept  @param {number} color
   * @param {object} [o] { dash: [dash, gap] lengths [m] of a dashed line, opacity }
   */
  constructor(capacity, color, { dash = null, opacity = 1 } = {}) {
    this.capacity = capacity;
    this.positions = new Float32Array(capacity * 3);
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute(
      "position", new THREE.BufferAttribute(this.positions, 3).setUsage(THREE.DynamicDrawUsage));
    this.geometry.setDrawRange(0, 0);
    const material = dash
      ? new THREE.LineDashedMaterial({ color, dashSize: dash[0], gapSize: dash[1], transparent: opacity < 1, opacity })
      : new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity });
    this.line = new THREE.Line(this.geometry, material);
    this.line.frustumCulled = false;
    this.dashed = !!dash;
  }

  /** Points from a function i → [x, y, z] for i in [0, n); n is capped at the capacity (newest kept). */
  set(n, pointAt) {
    const count = Math.min(n, this.capacity);
    const first = n - count;
    for (let i = 0; i < count; i++) {
      const [x, y, z] = pointAt(first + i);
      this.positions[3 * i] = x;
      this.positions[3 * i + 1] = y;
      this.positions[3 * i + 2] = z;
    }
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.setDrawRange(0, count);
    this.geometry.computeBoundingSphere();
    if (this.dashed && count > 1) this.line.computeLineDistances();
  }

  dispose() {
    this.geometry.dispose();
    this.line.material.dispose();
  }
}

/** The drawn position of a tool sample under exaggeration k. */
export function exaggerated(desired, actual, k) {
  return [
    desired[0] + k * (actual[0] - desired[0]),
    desired[1] + k * (actual[1] - desired[1]),
    desired[2] + k * (actual[2] - desired[2]),
  ];
}
