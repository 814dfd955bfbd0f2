// The animation switch: switched off (or when the system asks for reduced motion) the 3D view and
// the plots show a still that changes every 5 s instead of moving; the words (status bar, live
// summary, data table) keep their pace.
const STILL_MS = 5000;  // [ms] between two stills

export class MotionSwitch {
  /** @param {HTMLButtonElement} button  role="switch"  @param {MediaQueryList} reduced */
  constructor(button, reduced) {
    this.button = button;
    this.lastStill = -Infinity;  // performance.now() of the last still [ms]
    this.set(!reduced.matches);
    reduced.addEventListener("change", (e) => this.set(!e.matches));
    button.addEventListener("click", () => this.set(!this.on));
  }

  set(on) {
    this.on = on;
    this.button.setAttribute("aria-checked", String(on));
    this.lastStill = -Infinity;
  }

  /** Whether the view and the plots may change in this frame (always while on; a still every 5 s while off). */
  frame(now) {
    if (this.on) return true;
    if (now - this.lastStill < STILL_MS) return false;
    this.lastStill = now;
    return true;
  }
}
