// Reading the Prometheus text of GET /api/v1/metrics: scalar samples and histogram buckets.

/** The value of the first sample line `name value` or `name{…} value`, or undefined. */
export function metricValue(text, name) {
  for (const line of text.split("\n")) {
    if (line.startsWith(`${name} `) || line.startsWith(`${name}{`))
      return Number(line.slice(line.lastIndexOf(" ") + 1));
  }
  return undefined;
}

/** Cumulative buckets of histogram `name`: [{ le: upper bound [s] (Infinity last), count }]. */
export function histogramBuckets(text, name) {
  const out = [];
  const prefix = `${name}_bucket{le="`;
  for (const line of text.split("\n")) {
    if (!line.startsWith(prefix)) continue;
    const le = line.slice(prefix.length, line.indexOf('"', prefix.length));
    out.push({ le: le === "+Inf" ? Infinity : Number(le), count: Number(line.slice(line.lastIndexOf(" ") + 1)) });
  }
  return out;
}

/**
 * The bucket bound below which fraction q of the observations between two readings of the same
 * histogram fall (e.g. q = 0.99 → "p99 ≤ bound"); undefined when nothing was observed in between.
 */
export function quantileBetween(before, after, q) {
  const total = after.length ? after[after.length - 1].count - (before[before.length - 1]?.count ?? 0) : 0;
  if (total <= 0) return undefined;
  for (let i = 0; i < after.length; i++) {
    const n = after[i].count - (before[i]?.count ?? 0);
    if (n >= q * total) return after[i].le;
  }
  return Infinity;
}
