// The recent samples of every robot as CSV: one row per sample, a "robot" column then the
// server's row fields in their order and units (docs/protocol.md), full precision.

/** CSV text of the rows in `store` with time ≥ from [s]. */
export function samplesCsv(store, from = -Infinity) {
  const L = store.layout;
  const lines = [["robot", ...L.names].join(",")];
  for (const id of [...store.robots.keys()].sort((a, b) => a - b)) {
    const r = store.robots.get(id);
    for (let i = r.lowerBound(L.time, from); i < r.length; i++) {
      const row = r.row(i);
      lines.push(`${id},${Array.from(row, (v) => String(v)).join(",")}`);
    }
  }
  return lines.join("\n") + "\n";
}
