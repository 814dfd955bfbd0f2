// Closed-form forward kinematics of the 3-PSP robot (docs/model.md §1, engine/kinematics.cpp): from the
// three actuator positions d to the platform pose. State frames carry motor angles Θ; the drive
// gives d = Θ·lead/2π. Everything comes from the hello's robot description.

/**
 * The unchanging geometry the pose needs, from hello.robot.
 * @returns {{ base: number[][], arms: number[][], normals: number[][], toolOffset: number, lead: number }}
 */
export function geometry(robot) {
  return {
    base: robot.base_points,  // B_i at d = 0 [m], {B}
    arms: robot.arm_directions,  // u_i in {T}
    normals: robot.arm_directions.map(([x, y]) => [-y, x, 0]),  // v_i = e_z × u_i
    toolOffset: robot.tool_offset,
    lead: robot.screw_lead,
  };
}

/** Actuator positions [m] from motor angles [rad]. */
export function actuatorPositions(g, theta) {
  const k = g.lead / (2 * Math.PI);
  return [theta[0] * k, theta[1] * k, theta[2] * k];
}

/**
 * The platform pose for actuator positions d:
 * { joints: S_i [3][3], centre: P, rotation: R row-major [9], normal: n, slides: s_i [3], tool: tip }.
 */
export function forwardKinematics(g, d) {
  const S = g.base.map((b, i) => [b[0], b[1], b[2] + d[i]]);
  const a = [S[1][0] - S[0][0], S[1][1] - S[0][1], S[1][2] - S[0][2]];
  const b = [S[2][0] - S[0][0], S[2][1] - S[0][1], S[2][2] - S[0][2]];
  const m = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const len = Math.hypot(m[0], m[1], m[2]);
  const nx = m[0] / len, ny = m[1] / len, nz = m[2] / len;
  // R turns e_z onto n about e_z × n (zero torsion), c = 1 / (1 + n_z).
  const c = len / (len + m[2]);
  const xx = c * nx * nx, yy = c * ny * ny, xy = c * nx * ny;
  const r00 = 1 - xx, r11 = 1 - yy, r22 = 1 - (xx + yy);
  const R = [r00, -xy, nx, -xy, r11, ny, -nx, -ny, r22];
  // P: with q_i = RᵀS_i and p' = RᵀP, v_i·p' = v_i·q_i and p'_z = q_i,z; Σ v_i v_iᵀ = (3/2)·I₂.
  let px = 0, py = 0, pz = 0;
  const q = S.map((s) => [
    r00 * s[0] - xy * s[1] - nx * s[2],
    -xy * s[0] + r11 * s[1] - ny * s[2],
    nx * s[0] + ny * s[1] + r22 * s[2],
  ]);
  for (let i = 0; i < 3; i++) {
    const v = g.normals[i];
    const along = v[0] * q[i][0] + v[1] * q[i][1];
    px += v[0] * along;
    py += v[1] * along;
    pz += q[i][2];
  }
  px *= 2 / 3;
  py *= 2 / 3;
  pz /= 3;
  const centre = [r00 * px - xy * py + nx * pz, -xy * px + r11 * py + ny * pz, -nx * px - ny * py + r22 * pz];
  const slides = g.arms.map((u, i) => u[0] * (q[i][0] - px) + u[1] * (q[i][1] - py));
  const t = g.toolOffset;
  return {
    joints: S,
    centre,
    rotation: R,
    normal: [nx, ny, nz],
    slides,
    tool: [centre[0] + t * nx, centre[1] + t * ny, centre[2] + t * nz],
  };
}
