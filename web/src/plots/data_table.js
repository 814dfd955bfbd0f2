// The plots as numbers, for screen readers and anyone who wants figures: every series of the
// charts with its value now and its minimum and maximum over the last minute, in a table that is
// filled while its <details> is open (once a second: a table, not a live region).
import { h } from "../panel/dom.js";

const SPAN_S = 60;         // [s] the minute the minimum and maximum cover
const REFRESH_MS = 1000;   // [ms] between two fills

const figure = (v) => (Number.isFinite(v) ? String(Number(v.toPrecision(4))) : "–");

/** { now, min, max } of column `c` (× scale) of `samples` over its rows from simulated time `from` [s]. */
function range(samples, L, c, scale, from) {
  let min = Infinity, max = -Infinity;
  for (let i = samples.lowerBound(L.time, from); i < samples.length; i++) {
    const v = samples.value(i, c) * scale;
    if (v < min) min = v;
    if (v > max) max = v;
  }
  return { now: samples.value(samples.length - 1, c) * scale, min, max };
}

export class DataTable {
  /** @param {HTMLDetailsElement} details  @param {HTMLElement} caption  @param {HTMLElement} rows a <tbody> */
  constructor(details, caption, rows) {
    Object.assign(this, { details, caption, rows });
    this.filledAt = -Infinity;  // performance.now() of the last fill [ms]
    details.addEventListener("toggle", () => (this.filledAt = -Infinity));
  }

  /** Fills the table from `store` for the charts' specs (PlotSet.charts), when open and due. */
  refresh(now, store, layout, charts) {
    if (!this.details.open || now - this.filledAt < REFRESH_MS) return;
    const main = store.robots.get(0);
    if (!main?.length) return;
    this.filledAt = now;
    const L = layout, tEnd = main.value(main.length - 1, L.time);
    this.caption.textContent = `Each plotted series at t = ${tEnd.toFixed(1)} s and over the last ${SPAN_S} s`;
    this.rows.replaceChildren(...charts.flatMap(({ spec }) => spec.series.map((s) => {
      const samples = store.robots.get(s.robot);
      const r = samples?.length ? range(samples, L, s.column, s.scale, tEnd - SPAN_S) : {};
      return h("tr", {}, h("th", { scope: "row" }, `${spec.title}: ${s.label}`), h("td", {}, spec.unit),
        ...[r.now, r.min, r.max].map((v) => h("td", {}, figure(v))));
    })));
  }
}
