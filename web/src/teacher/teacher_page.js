// The teacher's view (/teacher?token=…): every session of the class live from one socket
// (/ws?class=1, a "class" message twice a second: name, error, rules, gains, fault, clients, the
// tool path of the last 4 s), each card opening that session's dashboard; and actions on every
// session at once through the REST API with the teacher's token.
import { dropTokenFromAddress, pageSession } from "../net/page_session.js";
import { showLeaderboard } from "../status/leaderboard.js";

const $ = (id) => document.getElementById(id);
const { token } = pageSession(new URLSearchParams(location.search), window.localStorage);  // the server's token
dropTokenFromAddress();
const PUSH = { channel: "tool_force", profile: "impulse", force: [0.5, 0, 0], duration: 0.05 };

let sessions = [];
let locked = false;

function say(text, error = false) {
  $("class-message").textContent = text;
  $("class-message").toggleAttribute("data-error", error);
}

async function call(method, path, body) {
  const headers = method === "GET" ? {} : { "content-type": "application/json" };
  if (token) headers.authorization = `Bearer ${token}`;
  const init = { method, headers, body: body === undefined ? undefined : JSON.stringify(body) };
  const r = await fetch(`/api/v1${path}`, init);
  const answer = await r.json().catch(() => ({}));
  if (!r.ok) throw new Error(answer.error?.message ?? `${r.status}`);
  return answer;
}

/** The REST prefix of session `id`. */
const prefix = (id) => `/sessions/${encodeURIComponent(id)}`;

/** Runs `action(session)` on every session; says how many took it. */
async function everyone(what, action) {
  const results = await Promise.allSettled(sessions.map(action));
  const failed = results.filter((r) => r.status === "rejected");
  say(failed.length ? `${what}: ${failed.length} of ${results.length} refused (${failed[0].reason.message})`
    : `${what}: done on ${results.length} sessions`, failed.length > 0);
}

function dashboardUrl(s) {
  const q = new URLSearchParams();
  if (s.id !== "main") q.set("session", s.id);
  if (token) q.set("token", token);
  return `/?${q}`;
}

function drawPath(canvas, path) {
  const w = (canvas.width = canvas.clientWidth * devicePixelRatio);
  const h = (canvas.height = canvas.clientHeight * devicePixelRatio);
  const g = canvas.getContext("2d");
  g.clearRect(0, 0, w, h);
  if (path.length < 2) return;
  const xs = path.map((p) => p[0]), ys = path.map((p) => p[1]);
  const cx = (Math.min(...xs) + Math.max(...xs)) / 2, cy = (Math.min(...ys) + Math.max(...ys)) / 2;
  const span = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), 1e-3);
  const scale = (0.8 * Math.min(w, h)) / span;
  g.strokeStyle = "#2860c8";
  g.lineWidth = 2 * devicePixelRatio;
  g.beginPath();
  path.forEach(([x, y], k) => g[k ? "lineTo" : "moveTo"](w / 2 + (x - cx) * scale, h / 2 - (y - cy) * scale));
  g.stroke();
}

function card(s) {
  let el = document.querySelector(`.card[data-id="${CSS.escape(s.id)}"]`);
  if (!el) {
    el = document.createElement("article");
    el.className = "card";
    el.dataset.id = s.id;
    el.innerHTML = `<h2><span class="name"></span><span class="clients"></span></h2><canvas role="img"></canvas>
      <div class="figures"><span>error</span><b class="error"></b><span>rules</span><b class="rules"></b>
      <span>gains</span><b class="gains"></b><span>t</span><b class="time"></b></div><div class="fault"></div>
      <div class="links"><a class="open">open</a></div>`;
    if (s.id !== "main") {
      const remove = document.createElement("button");
      remove.textContent = "remove";
      remove.className = "remove";
      remove.onclick = () =>
        call("DELETE", prefix(s.id)).then(() => say(`${s.name} removed`), (e) => say(e.message, true));
      el.querySelector(".links").append(remove);
    }
    $("class-grid").append(el);
  }
  el.querySelector(".name").textContent = s.name;
  el.querySelector(".clients").textContent = `${s.clients} ${s.clients === 1 ? "viewer" : "viewers"}`;
  const error = s.tool_error_rms_mm;
  el.querySelector(".error").textContent = error === null ? "–" : `${(1e3 * error).toFixed(1)} µm`;
  el.querySelector(".rules").textContent = s.rules ? s.rules.join("/") : "–";
  const p = s.controller.params[0];
  el.querySelector(".gains").textContent = `${s.controller.kind} ` +
    (p.k1 !== undefined ? `k1 ${p.k1} k2 ${p.k2}` : `kp ${p.kp} ki ${p.ki} kd ${p.kd}`);
  el.querySelector(".time").textContent = `${s.time.toFixed(1)} s${s.paused ? " (paused)" : ""}`;
  el.querySelector(".fault").textContent = s.fault ?? "";
  el.toggleAttribute("data-fault", s.fault !== null);
  el.querySelector(".open").href = dashboardUrl(s);
  const canvas = el.querySelector("canvas");
  canvas.setAttribute("aria-label", `${s.name}'s tool path over the last 4 s, seen from above`);
  drawPath(canvas, s.path);
}

function show(message) {
  sessions = message.sessions;
  locked = message.gains_locked;
  $("act-lock").setAttribute("aria-pressed", String(locked));
  $("act-lock").textContent = locked ? "unlock gains" : "lock gains";
  $("class-count").textContent = `${sessions.length - 1} students`;
  const ids = new Set(sessions.map((s) => s.id));
  for (const el of document.querySelectorAll(".card")) if (!ids.has(el.dataset.id)) el.remove();
  sessions.forEach(card);
}

function connect(attempt = 0) {
  const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws?class=1`);
  ws.onopen = () => {
    $("class-status").textContent = "live";
    $("class-status").dataset.state = "live";
  };
  ws.onmessage = (e) => {
    const m = JSON.parse(e.data);
    if (m.type === "class") show(m);
  };
  ws.onclose = () => {
    $("class-status").textContent = "reconnecting…";
    delete $("class-status").dataset.state;
    setTimeout(() => connect(attempt + 1), Math.min(8000, 500 * 2 ** attempt));
  };
}

$("act-push").onclick = () => everyone("push", (s) => call("POST", `${prefix(s.id)}/disturbances`, PUSH));
$("act-reset").onclick = () => everyone("reset", (s) => call("POST", `${prefix(s.id)}/sim/reset`));
$("act-trajectory").onchange = (e) => {
  const kind = e.target.value;
  if (kind) everyone(`trajectory ${kind}`, (s) => call("PUT", `${prefix(s.id)}/trajectory`, { kind, ramp_in: 1 }));
  e.target.value = "";
};
$("act-lock").onclick = () => call("PATCH", "/sessions", { gains_locked: !locked })
  .then((r) => say(r.gains_locked ? "students' gains locked" : "students' gains unlocked"),
    (e) => say(e.message, true));
$("act-challenge").onchange = async (e) => {
  const file = e.target.files[0];
  if (!file) return;
  try {
    const scenario = JSON.parse(await file.text());
    await call("POST", "/challenge", { scenario });
    say(`challenge ${scenario.name ?? file.name} started: every session runs it with its own gains`);
  } catch (x) {
    say(`challenge refused: ${x.message}`, true);
  }
  e.target.value = "";
};
showLeaderboard($("leaderboard"), $("leaderboard-title"), $("leaderboard-rows"));
if (!token) say("Open this page with the server's token (/teacher?token=…) to act on the class.");
connect();
window.psplabTeacher = { sessions: () => sessions, locked: () => locked };
