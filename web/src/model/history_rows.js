// A GET /history?window= reply (docs/protocol.md, "GET /history") as rows of the hello's layout for
// the sample store: its parts' samples oldest first, each field in its column, NaN in the columns
// the history does not keep (edot_*, disturbances, loop_time, compute_time, wall_ns).

/** @returns {{ rows: Float64Array, count: number }} count × layout.size numbers */
export function historyRows(reply, layout) {
  const samples = reply.parts.flatMap((p) => p.samples);
  const rows = new Float64Array(samples.length * layout.size).fill(NaN);
  const columns = reply.fields.map((name) => [name, layout.names.indexOf(name)]).filter(([, i]) => i >= 0);
  samples.forEach((s, k) => {
    for (const [name, i] of columns) rows[k * layout.size + i] = s[name];
  });
  return { rows, count: samples.length };
}
