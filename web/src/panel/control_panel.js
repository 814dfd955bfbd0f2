// The control panel, generated from the schema in the hello (GET /api/v1/schema): the demos,
// simulation, trajectory, controller and gains, disturbances, ghosts, rules and the session export,
// the library. Each change
// shows the step the server applied it at, or its error verbatim. Without write access every
// changing control is disabled and the reason shown (?token=… in the page's URL enables them).
import { h, showResult } from "./dom.js";
import { errorText } from "../net/api_client.js";
import { simSection } from "./sim_section.js";
import { trajectorySection } from "./trajectory_section.js";
import { controllerSection } from "./controller_section.js";
import { disturbanceSection } from "./disturbance_section.js";
import { ghostSection } from "./ghost_section.js";
import { rulesSection } from "./rules_section.js";
import { demosSection } from "./demos_section.js";
import { librarySection } from "./library_section.js";

const LOG_LINES = 60;
const OWN_REPLY_WAIT_MS = 1500;  // how long a change event waits for this page's reply that claims it

export class ControlPanel {
  /** @param {{ body, lock, log }} els  @param {import("../net/api_client.js").ApiClient} api */
  constructor(els, api) {
    this.els = els;
    this.api = api;
    this.writable = false;
    this.reason = "connecting…";
    this.ownEvents = new Set();  // event seqs of this page's own changes (their replies name them)
    // Sections rebuild their fields (a new controller kind, the ghost list): keep them locked.
    new MutationObserver(() => this.applyLock()).observe(els.body, { childList: true, subtree: true });
  }

  /** Builds the sections for a hello (schema, config). */
  configure(hello) {
    const ctx = {
      api: this.api,
      writable: () => this.writable,
      act: (line, request, what, ok) => this.act(line, request, what, ok),
    };
    this.sim = simSection(ctx);
    this.trajectory = trajectorySection(ctx, hello.schema.trajectories);
    this.controller = controllerSection(ctx, hello.schema);
    this.disturbances = disturbanceSection(ctx, hello.schema);
    this.ghosts = ghostSection(ctx, hello.schema);
    this.rules = rulesSection(ctx);
    this.demos = demosSection(ctx);
    this.library = librarySection(ctx);
    this.els.body.replaceChildren(this.demos.el, this.sim.el, this.trajectory.el, this.controller.el,
      this.disturbances.el, this.ghosts.el, this.rules.el, this.library.el);
    this.demos.refresh();
    this.library.refresh();
    this.sim.setSpeed(hello.config.speed);
    this.trajectory.set(hello.config.trajectory);
    this.controller.refresh();
    this.ghosts.refresh();
    this.applyLock();
  }

  /** Write access: `writable`, else why not (shown above the panel). */
  setAccess(writable, reason) {
    this.writable = writable;
    this.reason = reason;
    this.applyLock();
  }

  applyLock() {
    const { lock, body } = this.els;
    lock.hidden = this.writable;
    lock.textContent = this.writable ? "" : `Changes are disabled: ${this.reason}`;
    for (const el of body.querySelectorAll("button, input, select, textarea")) {
      if (el.dataset.read) continue;
      el.disabled = !this.writable || (el === this.rules?.warm && !this.rules.hasSaved());
    }
  }

  /** Awaits a REST reply, shows it on `line` and in the log; resolves with the reply. */
  async act(line, request, what, ok) {
    const reply = await request;
    if (reply.ok && reply.body?.event_seq) this.ownEvents.add(reply.body.event_seq);
    showResult(line, reply, errorText, ok);
    this.log(`${what}: ${line.textContent}`, reply.ok);
    return reply;
  }

  /** Logs a change event of another client (a teacher's push, a colleague's gain), of a scenario's
   *  timeline or of the server's auto reset. */
  logEvent(e) {
    const at = `step ${e.step} (t = ${e.time.toFixed(3)} s)`;
    if (e.data?.timeline) return this.log(`${at}, the scenario's timeline: ${e.description}`);
    if (e.data?.auto) return this.log(`${at}, the server: ${e.description}`);
    // The event may arrive before the reply that names it: decide a moment later.
    setTimeout(() => {
      if (!this.ownEvents.delete(e.seq)) this.log(`${at}, another client: ${e.description}`);
    }, OWN_REPLY_WAIT_MS);
  }

  log(text, ok = true) {
    const entry = h("div", { className: ok ? "" : "result error" }, text);
    this.els.log.prepend(entry);
    while (this.els.log.childElementCount > LOG_LINES) this.els.log.lastElementChild.remove();
  }
}
