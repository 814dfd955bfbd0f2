// The fault banner: which robot stopped (the main one or which ghost, in its colour, with its
// controller), why (the server's fault text) and at what simulated time, with a one-click reset
// (POST /api/v1/sim/reset, as the panel's). It follows the hello's config (robots[].fault, so a page
// that joins late or reconnects sees it too) and the fault, reset, ghost_removed and scenario_loaded
// events. A main-robot fault stops every robot until a reset; a ghost's stops that ghost only.
import { h, resultLine, showResult } from "../panel/dom.js";
import { errorText } from "../net/api_client.js";
import { robotCss } from "../scene/robot_colors.js";

export class FaultBanner {
  /**
   * @param {HTMLElement} el  the banner (hidden while no robot is faulted)
   * @param {import("../net/api_client.js").ApiClient} api
   * @param {(robot: number) => string} nameOf  "main robot (DGFNC)", "ghost 2 (PID)"
   */
  constructor(el, api, nameOf) {
    this.el = el;
    this.api = api;
    this.nameOf = nameOf;
    this.faults = new Map();  // robot id → { text, time }
    this.autoReset = null;    // [s] the server's --auto-reset, null when off
    this.writable = false;
    this.reason = "";
    this.line = resultLine("fault-reset");
    this.button = h("button", { dataset: { action: "fault-reset" }, onclick: () => this.reset() }, "Reset");
  }

  /** Every robot's fault as a config (hello, GET /config) reports it. */
  fromConfig(config) {
    this.autoReset = config.auto_reset ?? null;
    const faulted = config.robots.filter((r) => r.fault);
    this.faults = new Map(faulted.map((r) => [r.robot, { text: r.fault.text, time: r.fault.time }]));
    this.render();
  }

  /** A fault event: `robot` stopped at simulated time `time` [s]. */
  fault(robot, text, time) {
    this.faults.set(robot, { text, time });
    this.render();
  }

  /** A robot gone (ghost removed), or every robot when `robot` is undefined (reset, new scenario). */
  clear(robot) {
    if (robot === undefined) this.faults.clear();
    else this.faults.delete(robot);
    this.line.textContent = "";
    this.render();
  }

  /** Write access: the reset button needs it. */
  setAccess(writable, reason) {
    this.writable = writable;
    this.reason = reason;
    this.render();
  }

  async reset() {
    showResult(this.line, await this.api.post("/sim/reset"), errorText, () => "reset: starting over");
  }

  render() {
    this.el.hidden = this.faults.size === 0;
    if (this.el.hidden) return;
    const robots = [...this.faults.keys()].sort((a, b) => a - b);
    const lines = robots.map((robot) => {
      const { text, time } = this.faults.get(robot);
      const consequence = robot === 0 ? "every robot waits for a reset" : "the main robot and the other ghosts run on";
      return h("div", { className: "fault-line", dataset: { robot } },
        h("span", { className: "swatch", style: `background:${robotCss(robot)}` }),
        h("b", {}, this.nameOf(robot)), ` stopped at t = ${Number(time).toFixed(3)} s: `,
        h("span", { className: "fault-text" }, text), ` — ${consequence}.`);
    });
    const auto = this.autoReset && this.faults.has(0)
      ? h("span", { className: "muted" }, ` It resets by itself ${this.autoReset} s after the fault.`) : null;
    this.button.disabled = !this.writable;
    this.button.title = this.writable ? "every robot back to t = 0 (POST /api/v1/sim/reset)"
      : `changes are disabled: ${this.reason}`;
    this.el.replaceChildren(h("div", { className: "fault-lines" }, lines),
      h("div", { className: "row" }, this.button, auto, this.line));
  }
}
