// The robot in words for screen readers: a polite live region sums up the main robot's state —
// "tracking, error 2 µm, rules 1/1/1", "recovering from a push", "lost: tilt limit …" — at most
// every 5 s, and at once when the state changes class (tracking → recovering → lost), announcing
// ranges rather than every fluctuation (as lab simulations for blind students do).
import { spokenError } from "./error_units.js";

const PERIOD_MS = 5000;   // [ms] the shortest time between two summaries of the same class
const ENTER_M = 100e-6;   // [m] an error above this without a known cause: recovering
const SETTLED_M = 10e-6;  // [m] below this the robot tracks again
const SETTLE_S = 1;       // [s] of simulated time a disturbance's recovery lasts at least

export class RobotSummary {
  /** @param {HTMLElement} el  the live region (role="status") */
  constructor(el) {
    this.el = el;
    this.shownAt = -Infinity;  // performance.now() of the last summary [ms]
    this.shownClass = null;    // "tracking" | "paused" | "recovering" | "lost"
    this.recovery = null;      // { cause: "a push"…, since: simulated time [s] } while recovering
  }

  /** A disturbance started at simulated time `time` [s]; `cause` names it ("a push"). */
  disturbed(cause, time) {
    this.recovery = { cause, since: time };
  }

  /** A new run (reset, scenario): whatever the robot recovered from is gone. */
  reset() {
    this.recovery = null;
  }

  /**
   * The newest main-robot state, at the page's status rate.
   * @param {number} now  performance.now() [ms]
   * @param {{time: number, error: number, rules: number[], paused: boolean, fault: string|undefined}} s
   *   simulated time [s], tool-tip error [m], rules per joint, the main robot's fault text if it stopped
   */
  sample(now, s) {
    if (!this.recovery && s.error > ENTER_M) this.recovery = { cause: null, since: s.time };
    if (this.recovery && s.error < SETTLED_M && s.time >= this.recovery.since + SETTLE_S) this.recovery = null;
    const figures = `error ${spokenError(s.error)}, rules ${s.rules.join("/")}`;
    let cls, text;
    if (s.fault) [cls, text] = ["lost", `lost: ${s.fault}`];
    else if (this.recovery?.cause) [cls, text] = ["recovering", `recovering from ${this.recovery.cause}`];
    else if (this.recovery) [cls, text] = ["recovering", `recovering, ${figures}`];
    else if (s.paused) [cls, text] = ["paused", `paused, ${figures}`];
    else [cls, text] = ["tracking", `tracking, ${figures}`];
    if (cls === this.shownClass && (now - this.shownAt < PERIOD_MS || text === this.el.textContent)) return;
    this.shownClass = cls;
    this.shownAt = now;
    this.el.textContent = text;
    this.el.dataset.state = cls;
  }
}
