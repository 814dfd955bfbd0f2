// The dashboard's wiring, in MeshCat's order: network (net/connection.js) → decode
// (net/frame_decode.js) → typed commands (model/commands.js) → updates of the store, scene, plots,
// panel and status (apply) that only set dirty flags → a separate requestAnimationFrame loop
// (frame) that interpolates, redraws the plots at a few Hz and renders the 3D view when dirty.
import { Connection } from "./net/connection.js";
import { ApiClient } from "./net/api_client.js";
import { fillFromHistory } from "./net/history_fill.js";
import { dropTokenFromAddress, pageSession, showOwner } from "./net/page_session.js";
import { toCommands, MARKED_EVENTS } from "./model/commands.js";
import { SampleStore } from "./model/sample_store.js";
import { SceneView } from "./scene/scene_view.js";
import { Playback } from "./scene/playback.js";
import { robotCss, robotDash } from "./scene/robot_colors.js";
import { cameraKeys } from "./scene/camera_keys.js";
import { MotionSwitch } from "./scene/motion.js";
import { PlotSet } from "./plots/plot_set.js";
import { DataTable } from "./plots/data_table.js";
import { ControlPanel } from "./panel/control_panel.js";
import { CONTROLLER_NAMES } from "./panel/controller_section.js";
import { StatusBar } from "./status/status_bar.js";
import { FaultBanner } from "./status/fault_banner.js";
import { DemoBanner } from "./status/demo_banner.js";
import { showLeaderboard } from "./status/leaderboard.js";
import { RobotSummary } from "./status/robot_summary.js";
import { samplesCsv } from "./export/samples_csv.js";
import { download } from "./panel/dom.js";
import { Timeline } from "./past/timeline.js";
import { pastMoment } from "./past/past_moment.js";
import { branchAt } from "./past/branch.js";

const SUBSCRIPTION = { rate: 60, decimation: 10, format: "binary" };  // 100 samples/s per robot
const KEPT_SECONDS = 65;    // rows kept per robot: the widest plot window and a margin
const PLOT_PERIOD_MS = 100; // plots redraw at 10 Hz
const FILL_WAIT_MS = 500;   // a paused session sends no frame: fill from the history without one
const $ = (id) => document.getElementById(id);

const { session, token } = pageSession(new URLSearchParams(location.search), window.localStorage);
dropTokenFromAddress();
const api = new ApiClient(location.origin, token, session);
const rootApi = new ApiClient(location.origin, token);  // /api/v1/sessions: a branch is made there
showOwner(api, session, $("st-session"));
showLeaderboard($("leaderboard"), $("leaderboard-title"), $("leaderboard-rows"), session ?? "main");
const view = new SceneView($("scene"));
const plots = new PlotSet($("plot-area"));
const panel = new ControlPanel({ body: $("panel-body"), lock: $("panel-lock"), log: $("panel-log") }, api);
const status = new StatusBar(document, api);
const faults = new FaultBanner($("fault-banner"), api, nameOf);
const demo = new DemoBanner($("demo-banner"));
const playback = new Playback();
const summary = new RobotSummary($("robot-summary"));
const table = new DataTable($("data-view"), $("data-caption"), $("data-rows"));
const motion = new MotionSwitch($("motion"), matchMedia("(prefers-reduced-motion: reduce)"));
cameraKeys($("scene"), view);
const timeline = new Timeline(
  { root: $("timeline"), range: $("tl-range"), label: $("tl-label"), live: $("tl-live"), branch: $("tl-branch") },
  api, { onMoment: showMoment, onLive: showLive, onBranch: branchHere });

const app = {
  hello: null,
  layout: null,
  store: null,
  kinds: new Map(),  // robot id → controller kind
  paused: false,
  lastForce: null,   // the force of the newest disturbance change, for its marker's arrow
  lastChannel: null, // that change's channel ("tool_force", "motor_torque"…), for the live summary
  storeVersion: 0,   // bumped by every batch of rows
  fps: 0,            // frames rendered in the last second
  firstPoseAt: null, // performance.now() when the robot was first drawn from the stream [ms]
  // The plots' fill from GET /history: pending until the first live frame; `run` counts the runs
  // (sessions, resets, scenarios), so that a fill that answers after a new run began is dropped.
  fill: { pending: false, run: 0, liveFrom: null, rows: 0 },
  // The moment the timeline shows instead of the stream: {step, time, store}, null while live.
  past: null,
};

function labelOf(id) {
  const kind = app.kinds.get(id);
  const name = CONTROLLER_NAMES[kind] ?? kind ?? "?";
  return id === 0 ? name : `ghost ${id} ${name}`;
}

/** "main robot (DGFNC)", "ghost 2 (PID)": who a fault stopped. */
function nameOf(id) {
  const kind = app.kinds.get(id);
  const name = CONTROLLER_NAMES[kind] ?? kind ?? "?";
  return id === 0 ? `main robot (${name})` : `ghost ${id} (${name})`;
}

/** Write access for the panel, the fault banner's reset and the timeline's branch. */
function setAccess(writable, reason) {
  panel.setAccess(writable, reason);
  faults.setAccess(writable, reason);
  timeline.setWritable(writable, reason);
}

/** The timeline rests on `step`: its rows go in a store of their own that the view and plots draw. */
async function showMoment(step) {
  const L = app.layout, period = app.hello.config.simulation.control_period;
  const store = await pastMoment(api, [...app.kinds.keys()], step, shownSeconds(), SUBSCRIPTION.decimation, L, period);
  if (timeline.step !== step) return;  // dragged on, or back to live, meanwhile
  app.past = { step, time: step * period, store };
  app.storeVersion += 1;
  $("view").dataset.mode = "past";
}

function showLive() {
  app.past = null;
  app.storeVersion += 1;
  $("view").dataset.mode = "live";
}

/** A new session from the step shown, opened in a second dashboard. */
async function branchHere(step) {
  const tab = window.open("about:blank", "_blank");
  const t = (step * app.hello.config.simulation.control_period).toFixed(3);
  const name = `${session ? "branch" : "teacher's branch"} at t = ${t} s`;
  const r = await branchAt(rootApi, session ?? "main", step, name, tab);
  panel.log(r.text, r.ok);
}

/** The main controller's r_max per joint, for the rules readout's "R_max reached". */
async function refreshRuleLimits() {
  const r = await api.get("/controller");
  if (r.ok) status.ruleLimits(r.body.params.map((p) => p.r_max ?? null));
}

/** A new run from t = 0 (reset, a scenario loaded): the recorded rows, markers and faults go. */
function restart() {
  timeline.goLive();
  app.fill.run += 1;  // nothing older than the run: a fill on its way is dropped
  app.fill.pending = false;
  app.store?.clear();
  playback.reset();
  plots.clearEvents();
  view.clearMarkers();
  faults.clear();
  summary.reset();
}

/**
 * Fills every robot's rows of the last `seconds` from the server's history, older than the rows
 * the stream brought (docs/protocol.md, "History"; net/history_fill.js).
 */
async function fillHistory(seconds) {
  app.fill.pending = false;
  const run = app.fill.run;
  const L = app.layout;
  const lacking = (id) => {  // the seconds before the robot's first row, up to `seconds` in all
    const r = app.store.robots.get(id);
    if (!r?.length) return { seconds, until: null };
    const rest = seconds - (r.value(r.length - 1, L.time) - r.value(0, L.time));
    return rest > 0.05 ? { seconds: Math.round(rest * 1000) / 1000, until: r.value(0, L.step) } : null;
  };
  app.fill.rows = await fillFromHistory(api, [...app.kinds.keys()], SUBSCRIPTION.decimation, L, lacking,
    (id, rows, count) => {
      if (run !== app.fill.run || !app.kinds.has(id)) return;
      app.store.prepend(id, rows, count);
      app.storeVersion += 1;
      if (id === 0 && !Number.isFinite(playback.latestTime))
        playback.arrived(rows[(count - 1) * L.size + L.time], performance.now());
    });
}

/** [s] of rows the page shows: the plots' window or the 3D view's trace, the longer. */
const shownSeconds = () => Math.max(plots.window, view.traceSeconds);

/** The plots' window or the trace widened: the rows it now needs from the history, if the store lacks them. */
function widen() {
  const main = app.store?.robots.get(0);
  if (!main?.length || app.fill.pending) return;
  const have = main.value(main.length - 1, app.layout.time) - main.value(0, app.layout.time);
  if (have < shownSeconds() - 0.5) fillHistory(shownSeconds());
}

function showLegend() {
  $("legend").replaceChildren(...[...app.kinds.keys()].sort((a, b) => a - b).map((id) => {
    const s = document.createElement("span");
    // a line as drawn in the plots: the robot's colour and its dash pattern
    s.innerHTML = `<svg width="24" height="8" aria-hidden="true"><line x1="0" y1="4" x2="24" y2="4" stroke-width="3"
      stroke="${robotCss(id)}" stroke-dasharray="${robotDash(id)?.join(" ") ?? "none"}"/></svg>`;
    s.append(id === 0 ? `${labelOf(0)} (main robot)` : `${labelOf(id)} (translucent)`);
    s.dataset.robot = id;
    return s;
  }));
  status.controller(`controller ${labelOf(0)}`);
}

function setKinds(robots) {
  app.kinds = new Map(robots.map((r) => [r.robot, r.controller.kind]));
  showLegend();
  plots.setRobots([...app.kinds.keys()]);
  plots.relabel();
}

/** Marks the session's recent events (after a fresh connect or a server restart). */
async function loadEvents(lastSeq) {
  const r = await api.get(`/events?since=${Math.max(0, lastSeq - 1000)}&limit=1000`);
  if (r.ok) for (const e of r.body.events) markEvent(e);
}

function markEvent(e) {
  const cls = MARKED_EVENTS[e.kind];
  if (cls) plots.addEvent(e.time, cls, e.description);
}

function configure(c) {
  const h = c.hello;
  const fresh = !app.hello || c.restarted || h.session !== app.hello.session;
  app.hello = h;
  app.paused = h.config.paused;
  if (fresh) {
    app.layout = c.layout;
    const rows = Math.ceil(KEPT_SECONDS / (h.config.simulation.control_period * SUBSCRIPTION.decimation));
    app.store = new SampleStore(c.layout, rows);
    playback.reset();
    view.configure(h.robot, c.layout);
    plots.configure(c.layout, labelOf);
    timeline.configure(h.config.simulation.control_period);
    plots.clearEvents();
    panel.configure(h);
    loadEvents(h.last_event_seq);
    app.fill.run += 1;  // a fill of the session before is dropped
    app.fill.pending = true;  // on the first live frame, or after FILL_WAIT_MS without one (paused)
    app.fill.liveFrom = null;
    const run = app.fill.run;
    setTimeout(() => app.fill.pending && run === app.fill.run && fillHistory(shownSeconds()), FILL_WAIT_MS);
  }
  setKinds(h.config.robots);
  faults.fromConfig(h.config);
  demo.show(h.config.scenario);
  refreshRuleLimits();
  if (!h.writes.token_required) setAccess(h.writes.authorized, "this server does not accept changes from this page");
  else if (!token) setAccess(false, "this server needs a token for changes — open the address psplab serve printed "
    + "(…/?token=…)");
  else setAccess(false, "checking the token…");
}

/** Event kinds that are someone's change (logged in the panel when another client made them). */
const CHANGES = new Set(["change_applied", "paused", "resumed", "reset", "speed_changed", "ghost_added",
  "ghost_removed", "scenario_loaded"]);
/** Timeline actions that change a controller (its kind, a gain, its rules). */
const CONTROLLER_ACTIONS = new Set(["controller", "controller_param", "rules"]);

function onEvent(e) {
  markEvent(e);
  if (CHANGES.has(e.kind)) panel.logEvent(e);
  const d = e.data ?? {};
  switch (e.kind) {
    case "change_applied":
      for (const a of d.actions ?? []) {
        const [key, value] = Object.entries(a)[0] ?? [];
        if (key === "disturbance") {
          app.lastForce = value.channel === "motor_torque" ? null : value.force;
          app.lastChannel = value.channel;
        }
        if (d.robot === 0 && key === "trajectory") panel.trajectory.set(value);
        if (CONTROLLER_ACTIONS.has(key)) {
          panel.controller.refresh();
          refreshRuleLimits();
        }
        if (key === "controller") api.get("/config").then((r) => r.ok && setKinds(r.body.robots));
      }
      break;
    case "disturbance_started": {
      const causes = { motor_torque: "a torque step", tool_force: "a push", platform_wrench: "a push" };
      summary.disturbed(causes[app.lastChannel] ?? "a disturbance", e.time);
      const s = app.store?.robots.get(0);
      if (s && s.length) {
        const i = Math.min(s.length - 1, s.lowerBound(app.layout.step, e.step));
        view.addDisturbanceMarker(app.layout.tool.map((c) => s.value(i, c)), app.lastForce);
      }
      break;
    }
    case "reset":
      restart();
      break;
    case "scenario_loaded": {
      restart();
      const robots = new Set(d.robots.map((r) => r.robot));
      for (const id of app.kinds.keys()) if (!robots.has(id)) app.store?.drop(id);
      setKinds(d.robots);
      panel.trajectory.set(d.trajectory);
      panel.controller.refresh();
      panel.ghosts.refresh();
      demo.show(d.scenario);
      refreshRuleLimits();
      break;
    }
    case "paused":
      app.paused = true;
      break;
    case "resumed":
      app.paused = false;
      break;
    case "speed_changed":
      panel.sim.setSpeed(d.speed);
      break;
    case "ghost_added":
    case "ghost_removed":
      // The event names the robot: rows of robots not (or no longer) known are ignored from here on.
      if (e.kind === "ghost_added") app.kinds.set(d.robot, d.controller.kind);
      else {
        app.kinds.delete(d.robot);
        app.store?.drop(d.robot);
        faults.clear(d.robot);
      }
      setKinds([...app.kinds].map(([robot, kind]) => ({ robot, controller: { kind } })));
      panel.ghosts.refresh();
      break;
    case "fault":
      faults.fault(d.robot, d.text ?? d.fault, e.time);
      panel.log(`${nameOf(d.robot)} stopped at t = ${e.time.toFixed(3)} s: ${d.text ?? d.fault}`, false);
      break;
    default:
      break;
  }
}

/** Applies one typed command: state changes and dirty flags only, no drawing. */
function apply(c) {
  switch (c.kind) {
    case "configure":
      return configure(c);
    case "samples":
      if (!app.store || !app.kinds.has(c.robot)) return;
      app.store.add(c.robot, c.rows, c.count);
      app.storeVersion += 1;
      if (c.robot === 0) playback.arrived(c.rows[(c.count - 1) * app.layout.size + app.layout.time], performance.now());
      if (c.robot === 0 && app.fill.pending) {
        app.fill.liveFrom = c.rows[app.layout.step];  // the stream's first step: the history goes up to it
        fillHistory(shownSeconds());
      }
      return;
    case "event":
      return onEvent(c.event);
    case "access":
      return setAccess(c.authorized, c.reason);
    default:
      return undefined;
  }
}

const connection = new Connection({
  url: `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`,
  subscription: SUBSCRIPTION,
  token,
  session,
  onMessage: (m) => toCommands(m).forEach(apply),
  onStatus: (s) => status.connection(s),
});

// The render loop: interpolate, redraw plots now and then, render the 3D view if dirty.
let lastPlot = 0, shownVersion = -1, shownTime = NaN, fpsFrames = 0, fpsSince = performance.now();
function frame(now) {
  if (app.store) {
    const shown = app.past?.store ?? app.store;  // a moment of the past, or the stream
    const t = app.past ? app.past.time : playback.timeAt(now);
    const still = !motion.on && motion.frame(now);  // animation off: a still every 5 s
    if ((motion.on || still) && (t !== shownTime || app.storeVersion !== shownVersion)) {
      view.update(shown, t);
      shownTime = t;
      shownVersion = app.storeVersion;
    }
    if (now - lastPlot >= PLOT_PERIOD_MS) {
      lastPlot = now;
      if (motion.on || still) plots.refresh(shown);
      table.refresh(now, shown, app.layout, plots.charts);
      const row = app.store.latest(0);
      if (row) {
        status.sample(app.layout, row, playback.rate, app.paused);
        const L = app.layout;
        summary.sample(performance.now(), { time: row[L.time], error: row[L.error],
          rules: L.rules.map((c) => row[c]), paused: app.paused, fault: faults.faults.get(0)?.text });
      }
    } else if (still) plots.refresh(shown);
  }
  if (view.render()) {
    fpsFrames += 1;
    if (app.firstPoseAt === null && app.store?.robots.get(0)?.length) app.firstPoseAt = now;
  }
  if (now - fpsSince >= 1000) {
    app.fps = (fpsFrames * 1000) / (now - fpsSince);
    fpsFrames = 0;
    fpsSince = now;
  }
  requestAnimationFrame(frame);
}

// View and plot controls.
for (const b of document.querySelectorAll("[data-camera]"))
  b.addEventListener("click", () => view.preset(b.dataset.camera));
$("exaggeration").addEventListener("change", (e) => {
  const k = Number(e.target.value);
  view.setExaggeration(k);
  const label = $("exaggeration-label");
  label.hidden = k === 1;
  label.textContent =
    `ERROR MAGNIFIED ×${k}: the trace and ◆ show desired + ${k}·(actual − desired); the robot is drawn true`;
});
$("trace-seconds").addEventListener("change", (e) => {
  view.setTraceSeconds(Number(e.target.value));
  widen();
});
$("window").addEventListener("change", (e) => {
  plots.setWindow(Number(e.target.value));
  widen();
});
$("plot-joint").addEventListener("change", (e) => plots.setJoint(Number(e.target.value)));
$("plots-pause").addEventListener("click", (e) => {
  const paused = e.target.getAttribute("aria-pressed") !== "true";
  e.target.setAttribute("aria-pressed", String(paused));
  e.target.textContent = paused ? "resume plots" : "pause plots";
  plots.setPaused(paused);
});
const exportCsv = () =>
  download("psplab-samples.csv", samplesCsv(app.store, playback.latestTime - plots.window), "text/csv");
$("export-csv").addEventListener("click", () => app.store && exportCsv());
$("export-png").addEventListener("click", () => plots.toCanvas().toBlob((blob) => download("psplab-plots.png", blob)));

/** What the browser tests and the measurement script read. */
window.psplab = {
  app, view, plots, playback, connection, api, timeline, motion,
  snapshot() {
    const row = app.store?.latest(0);
    return {
      session: app.hello?.session ?? null,
      connection: $("st-connection").dataset.state,
      time: row ? row[app.layout.time] : null,
      robots: app.store ? [...app.store.robots.keys()] : [],
      figures: [...view.figures.keys()],
      points: plots.points,
      events: plots.events.map((e) => e.cls),
      frames: view.frames,
      fps: app.fps,
      paused: app.paused,
      writable: panel.writable,
      faults: [...faults.faults.keys()],
      scenario: demo.scenario?.name ?? null,
      history: { liveFrom: app.fill.liveFrom, rows: app.fill.rows, pending: app.fill.pending },
      past: app.past ? { step: app.past.step, rows: app.past.store.robots.get(0)?.length ?? 0 } : null,
    };
  },
  /** Canvas-pixel position of the main platform's centre. */
  platformOnCanvas() {
    const f = view.figures.get(0);
    return f ? view.project(f.platform.position.toArray()) : null;
  },
};

connection.start();
status.startPolling();
timeline.start();
requestAnimationFrame(frame);
