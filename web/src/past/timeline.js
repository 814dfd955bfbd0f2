// The timeline under the plots: a slider over the session's past (the steps a branch may start from,
// GET /sim's "past", polled every second). Dragging it back shows that moment in the 3D view and the
// plots (the caller fetches and draws it; the robot runs on live); "live" returns to the stream;
// "branch here" makes a new session from the step shown.

const POLL_MS = 1000;
const SCRUB_SETTLE_MS = 150;  // a drag fetches the moment it rests on, not every step it passes

export class Timeline {
  /**
   * @param {{root, range, label, live, branch}} els  @param {import("../net/api_client.js").ApiClient} api
   * @param {{onMoment: (step: number) => void, onLive: () => void, onBranch: (step: number) => void}} handlers
   */
  constructor(els, api, handlers) {
    this.els = els;
    this.api = api;
    this.handlers = handlers;
    this.period = 1e-3;
    this.past = null;      // {first_step, last_step} as the server last said
    this.step = null;      // the step shown, null while live
    this.writable = false;
    this.settle = null;
    els.range.addEventListener("input", () => this.scrub(Number(els.range.value)));
    els.live.addEventListener("click", () => this.goLive());
    els.branch.addEventListener("click", () => this.step !== null && handlers.onBranch(this.step));
  }

  /** The control period [s] of the session (from the hello). */
  configure(period) {
    this.period = period;
    this.goLive();
  }

  setWritable(writable, reason) {
    this.writable = writable;
    this.els.branch.title = writable ? "a new session from this moment, paused there, in a new tab" : reason;
    this.show();
  }

  start() {
    const poll = async () => {
      const r = await this.api.get("/sim");
      if (r.ok) this.update(r.body.past);
      setTimeout(poll, POLL_MS);
    };
    poll();
  }

  /** The past the server holds now (null: none yet). */
  update(past) {
    this.past = past;
    this.els.root.hidden = !past;
    if (!past) return;
    this.els.range.min = past.first_step;
    this.els.range.max = past.last_step;
    if (this.step === null) this.els.range.value = past.last_step;
    else if (this.step < past.first_step) this.scrub(past.first_step);  // the moment left the past
    this.show();
  }

  scrub(step) {
    this.step = step;
    this.els.range.value = step;
    this.show();
    clearTimeout(this.settle);
    this.settle = setTimeout(() => this.step === step && this.handlers.onMoment(step), SCRUB_SETTLE_MS);
  }

  goLive() {
    clearTimeout(this.settle);
    const was = this.step !== null;
    this.step = null;
    if (this.past) this.els.range.value = this.past.last_step;
    this.show();
    if (was) this.handlers.onLive();
  }

  show() {
    const live = this.step === null;
    this.els.live.disabled = live;
    this.els.branch.disabled = live || !this.writable;
    this.els.root.dataset.mode = live ? "live" : "past";
    if (live) {
      this.els.label.textContent = "live";
      return;
    }
    const t = this.step * this.period;
    const ago = this.past ? (this.past.last_step - this.step) * this.period : 0;
    this.els.label.textContent =
      `t = ${t.toFixed(3)} s (step ${this.step}), ${ago.toFixed(1)} s ago — the robot runs on`;
  }
}
