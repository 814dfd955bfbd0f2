// Column indices of a state row, looked up once by name in hello.sample_fields, so the page
// follows the server's row layout instead of assuming it.

/** { names: hello.sample_fields (the CSV export's header), size, and indices into a row: step, time,
 *    tool_des: [x,y,z], tool: [x,y,z], error, theta_ref[3], theta[3], tau[3], u_fnn[3], u_smc[3], s[3],
 *    rules[3], disturbances, wall_ns }. */
export function sampleLayout(fields) {
  const at = (name) => {
    const i = fields.indexOf(name);
    if (i < 0) throw new Error(`the server's sample rows have no "${name}"`);
    return i;
  };
  const joints = (prefix) => [1, 2, 3].map((j) => at(`${prefix}_${j}`));
  return {
    names: fields,
    size: fields.length,
    step: at("step"),
    time: at("time"),
    tool_des: ["x", "y", "z"].map((c) => at(`tool_des_${c}`)),
    tool: ["x", "y", "z"].map((c) => at(`tool_${c}`)),
    error: at("tool_error"),
    theta_ref: joints("theta_ref"),
    theta: joints("theta"),
    tau: joints("tau"),
    u_fnn: joints("u_fnn"),
    u_smc: joints("u_smc"),
    s: joints("s"),
    rules: joints("rules"),
    disturbances: at("disturbances"),
    wall_ns: at("wall_ns"),
  };
}
