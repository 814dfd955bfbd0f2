// The status bar: connection, simulated time, real-time factor, loop jitter (p99 since the last
// poll of /metrics), rules per joint, WebSocket clients and the current tool error.
import { metricValue, histogramBuckets, quantileBetween } from "./metrics_text.js";

const POLL_MS = 2000;
const JITTER = "psplab_loop_period_jitter_seconds";

export class StatusBar {
  /** @param {Document} doc  @param {import("../net/api_client.js").ApiClient} api */
  constructor(doc, api) {
    const $ = (id) => doc.getElementById(id);
    this.el = { connection: $("st-connection"), time: $("st-time"), rtf: $("st-rtf"), jitter: $("st-jitter"),
      rules: $("st-rules"), clients: $("st-clients"), error: $("st-error"), controller: $("st-controller") };
    this.api = api;
    this.previousJitter = [];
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
    this.el.rules.textContent = layout.rules.map((c) => row[c]).join("/");
    this.el.error.textContent = (row[layout.error] * 1e6).toFixed(2);
    this.el.rtf.textContent = paused ? "paused" : rate.toFixed(2);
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
        if (p99 !== undefined) this.el.jitter.textContent = Number.isFinite(p99) ? `≤ ${(p99 * 1e6).toFixed(0)} µs` : "> max bucket";
        this.previousJitter = buckets;
      }
      setTimeout(poll, POLL_MS);
    };
    poll();
  }
}
