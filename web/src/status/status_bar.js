// The status bar: connection, simulated time, real-time factor, loop jitter (p99 since the last
// poll of /metrics), rules per joint (marked where a joint reached its controller's r_max),
// WebSocket clients and the current tool error (µm, mm above 1000 µm).
import { metricValue, histogramBuckets, quantileBetween } from "./metrics_text.js";
import { h } from "../panel/dom.js";
import { errorReadout } from "./error_units.js";

const RMAX_TITLE = (joint, r) =>
  `joint ${joint}: R = R_max = ${r} rules. Its controller adds no more rules, so it cannot learn new regions of ` +
  "(e, ė) any more; the rules it has still adapt their weights and centres. " +
  "Raise r_max (Controller gains) to let it grow.";

const POLL_MS = 2000;
const JITTER = "psplab_loop_period_jitter_seconds";

export class StatusBar {
  /** @param {Document} doc  @param {import("../net/api_client.js").ApiClient} api */
  constructor(doc, api) {
    const $ = (id) => doc.getElementById(id);
    this.el = { connection: $("st-connection"), time: $("st-time"), rtf: $("st-rtf"), jitter: $("st-jitter"),
      rules: $("st-rules"), clients: $("st-clients"), error: $("st-error"), errorUnit: $("st-error-unit"),
      controller: $("st-controller") };
    this.api = api;
    this.previousJitter = [];
    this.limits = [null, null, null];  // the main controller's r_max per joint, null when it has none
    this.shownRules = "";
  }

  /** The main robot's r_max per joint (GET /controller params; null where the kind has none). */
  ruleLimits(limits) {
    this.limits = limits;
    this.shownRules = "";
  }

  /** { state: connecting|live|reconnecting, detail } */
  connection({ state, detail }) {
    const labels = { connecting: "connecting…", live: "live", reconnecting: "reconnecting" };
    this.el.connection.dataset.state = state;
    this.el.connection.textContent = labels[state] ?? state;
    this.el.connection.title = detail || (state === "live" ? "receiving the state stream" : "");
  }

  /** The newest main-robot row. */
  sample(layout, row, rate, paused) {
    this.el.time.textContent = row[layout.time].toFixed(2);
    this.showRules(layout.rules.map((c) => row[c]));
    const error = errorReadout(row[layout.error]);
    this.el.error.textContent = error.value;
    this.el.errorUnit.textContent = error.unit;
    this.el.rtf.textContent = paused ? "paused" : rate.toFixed(2);
  }

  /** Rules per joint, a joint at its r_max marked "R_max reached" with what that means. */
  showRules(rules) {
    const key = `${rules.join("/")} ${this.limits.join("/")}`;
    if (key === this.shownRules) return;
    this.shownRules = key;
    const parts = rules.map((r, j) => {
      const limit = this.limits[j];
      if (limit === null || limit === undefined || r < limit) return h("span", { dataset: { joint: j } }, String(r));
      return h("span", { className: "rmax", dataset: { joint: j, rmax: limit }, title: RMAX_TITLE(j + 1, r) },
        `${r} `, h("em", {}, "R_max reached"));
    });
    this.el.rules.replaceChildren(...parts.flatMap((p, j) => (j ? ["/", p] : [p])));
  }

  controller(text) {
    this.el.controller.textContent = text;
  }

  /** Polls /metrics for jitter and clients until the page closes. */
  startPolling() {
    const poll = async () => {
      const r = await this.api.get("/metrics");
      if (r.ok && typeof r.body === "string") {
        const clients = metricValue(r.body, "psplab_ws_clients");
        if (clients !== undefined) this.el.clients.textContent = String(clients);
        const buckets = histogramBuckets(r.body, JITTER);
        const p99 = quantileBetween(this.previousJitter, buckets, 0.99);
        if (p99 !== undefined)
          this.el.jitter.textContent = Number.isFinite(p99) ? `≤ ${(p99 * 1e6).toFixed(0)} µs` : "> max bucket";
        this.previousJitter = buckets;
      }
      setTimeout(poll, POLL_MS);
    };
    poll();
  }
}
