// The recent samples of every robot as CSV, the columns of GET /api/v1/history?format=csv and
// `psplab run`'s samples.csv: the header is the hello's sample_fields comma-joined (the server's
// sample field table, docs/protocol.md "Sample fields"), then one line per row as the server sent
// it (a row names its robot), every number at full precision; rows filled from the history leave
// the columns it does not keep empty.

/** CSV text of the rows in `store` with time ≥ from [s]. */
export function samplesCsv(store, from = -Infinity) {
  const L = store.layout;
  const lines = [L.names.join(",")];
  for (const id of [...store.robots.keys()].sort((a, b) => a - b)) {
    const r = store.robots.get(id);
    for (let i = r.lowerBound(L.time, from); i < r.length; i++)
      lines.push(Array.from(r.row(i), (v) => (Number.isNaN(v) ? "" : String(v))).join(","));
  }
  return lines.join("\n") + "\n";
}
