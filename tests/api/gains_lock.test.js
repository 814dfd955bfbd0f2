// The teacher's gains lock (PATCH /api/v1/sessions {"gains_locked": true}) against a real server:
// while it holds, a student's token changes its session's controller by NO route — PATCH
// …/controller, PUT …/controller/snapshot, POST …/actions with a controller, controller_param or
// rules action (alone or among others, for the main robot or a ghost), POST …/session/scenario, a
// library run or rule set loaded into its session, the same paths spelt otherwise (a doubled slash, a
// trailing slash, a /./ or /x/../ segment, percent-encoded characters), and the same commands on its
// own socket — each refused with 403 `gains_locked` and nothing applied, while the teacher's identical
// request answers 200 (so the body is valid and the refusal is the lock's). The student's other
// writes (pause, resume, a step, a push, a trajectory, a payload) still pass under the lock, and after
// the unlock its controller changes pass again. "Nothing applied" is exact: the session is paused, so
// only a change adds an event, and its controllers, rules, scenario and ghosts are compared whole.
//
//   PSPLAB_BINARY=build/release/server/psplab node --test tests/api/gains_lock.test.js
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { randomBytes } from "node:crypto";
import { isDeepStrictEqual } from "node:util";
import { startServer, api, rawRequest, connect } from "./lib/server.js";

const teacher = randomBytes(16).toString("hex");
let server, student, S, ghost, studentSocket, teacherSocket;
const library = {};

/** A scenario file (it carries a controller): what POST …/session/scenario and a saved run load. */
const scenario = (name, k1) => ({
  name,
  trajectory: { kind: "circle", centre: [0, 0, 0.4], radius: 0.03, period: 4 },
  controller: { kind: "dgfnc", params: { k1 } },
});

/** A fresh gain value for every request, so that each change is one that would show. */
let gain = 50;
const nextGain = () => ++gain;

// ---- the three ways of sending, each normalised to { status, error, text }

/** REST through fetch; `path` below /api/v1/sessions/{S} unless it starts with /api/. */
async function rest(token, method, path, body) {
  const full = path.startsWith("/api/") ? path : `/api/v1/sessions/${S}${path}`;
  const r = await api(server, method, full, body, { token });
  return { status: r.status, json: r.json, error: r.json?.error, text: `${method} ${full} → ${r.status} ${r.text}` };
}

/** REST with the path sent byte for byte as written (node:http: no URL normalisation of // or /./). */
async function raw(token, method, path, body) {
  const full = `/api/v1/sessions/${S}${path}`;
  const payload = JSON.stringify(body);
  const r = await rawRequest(server, {
    method,
    path: full,
    headers: { authorization: `Bearer ${token}`, "content-type": "application/json",
               "content-length": Buffer.byteLength(payload) },
  }, payload);
  return { status: r.status, error: r.json?.error, text: `${method} ${full} (raw) → ${r.status} ${r.text}` };
}

/** A command on the socket of session S (the student's own, or the teacher's on the same session). */
async function socket(token, method, path, body) {
  const client = token === teacher ? teacherSocket : studentSocket;
  const m = await client.request(method, path, body);
  assert.equal(m.type, "reply", `socket ${method} ${path}: a reply, got ${JSON.stringify(m)}`);
  return { status: m.status, error: m.body?.error, text: `socket ${method} ${path} → ${JSON.stringify(m)}` };
}

// ---- what the session holds

/** Everything a controller change could touch, and the session's event count (paused: only changes add events). */
async function fingerprint() {
  const get = async (path) => {
    const r = await api(server, "GET", `/api/v1/sessions/${S}${path}`);
    assert.equal(r.status, 200, `GET ${path}: ${r.text}`);
    return r.json;
  };
  const [events, config, main, snapshot, ghosts] = await Promise.all([
    get("/events?since=2147483647"), get("/config"), get("/controller"), get("/controller/snapshot"),
    get("/ghosts")]);
  const ghostControllers = [];
  for (const g of ghosts.ghosts) ghostControllers.push(await get(`/controller?robot=${g.robot}`));
  return {
    nextSeq: events.next_seq,
    state: { scenario: config.scenario, robots: config.robots, main, snapshot, ghostControllers },
  };
}

const teacherWrite = async (method, path, body) => {
  const r = await rest(teacher, method, path, body);
  assert.equal(r.status, 200, r.text);
  return r;
};

/** A 403 `gains_locked` in the error shape {"error": {"code", "message", "field"}}. */
function assertLocked(r, note = "") {
  assert.equal(r.status, 403, `refused by the lock: ${r.text}${note}`);
  assert.ok(r.error && typeof r.error.message === "string" && "field" in r.error, `an error body: ${r.text}${note}`);
  assert.equal(r.error.code, "gains_locked", `${r.text}${note}`);
}

/**
 * One controller change: the student's token is refused by the lock and nothing changes; the
 * teacher's identical request answers 200 and applies (an event). `check(afterTeacher)`, if given,
 * checks what the teacher's change did. With `unrouted`, a path the server routes for nobody (the
 * teacher's identical request 404 `not_found` too) may be the student's 404 `not_found` instead:
 * no route, no change (the dot-segment spellings, which a server may or may not resolve).
 */
async function lockedCase(send, method, path, makeBody, check, { unrouted = false } = {}) {
  const body = typeof makeBody === "function" ? await makeBody() : makeBody;
  const before = await fingerprint();
  const refused = await send(student.token, method, path, body);
  const afterStudent = await fingerprint();
  const applied = isDeepStrictEqual(afterStudent, before) ? "" : " (and the change was APPLIED)";
  if (!(unrouted && refused.status === 404)) assertLocked(refused, applied);
  assert.deepEqual(afterStudent, before, `nothing applied by the student's ${refused.text}`);
  const allowed = await send(teacher, method, path, body);
  if (unrouted && refused.status === 404) {
    assert.equal(refused.error?.code, "not_found", refused.text);
    assert.equal(allowed.status, 404, `the student's 404 is the route's, not the lock's: the teacher's ${
      allowed.text}; the student's ${refused.text}`);
    assert.equal(allowed.error?.code, "not_found", allowed.text);
    return;
  }
  assert.equal(allowed.status, 200, `the teacher's identical request passes: ${allowed.text}`);
  const afterTeacher = await fingerprint();
  assert.ok(afterTeacher.nextSeq > before.nextSeq, `the teacher's change is applied (an event): ${allowed.text}`);
  if (check) check(afterTeacher.state);
}

/** The session's rules now (GET …/controller/snapshot): a valid body for PUT …/snapshot and the rules action. */
const currentRules = async (robot = 0) =>
  (await api(server, "GET", `/api/v1/sessions/${S}/controller/snapshot?robot=${robot}`)).json;

/** Back to DGFNC after a kind change (the gain cases name DGFNC's k1). */
async function backToDgfnc() {
  const c = (await api(server, "GET", `/api/v1/sessions/${S}/controller`)).json;
  if (c.kind !== "dgfnc") await teacherWrite("PATCH", "/controller", { kind: "dgfnc" });
}

const k1Is = (value, robot = "main") => (state) => {
  const c = robot === "main" ? state.main : state.ghostControllers[0];
  assert.deepEqual(c.params.map((p) => p.k1), [value, value, value], `k1 of the ${robot} robot`);
};

before(async () => {
  server = await startServer(["--token", teacher, "--rate-limit", "0"]);
  // a student joins with the class link, as the join page does
  const code = new URL(await server.classLink()).searchParams.get("class");
  const joined = await api(server, "POST", "/api/v1/sessions", { name: "ann", class: code });
  assert.equal(joined.status, 201, joined.text);
  student = joined.json;
  S = student.id;
  // a ghost beside the student's robot: its controller is the student's too
  const added = await teacherWrite("POST", "/ghosts", { controller: { kind: "dgfnc" } });
  ghost = added.json.robot;
  assert.ok(Number.isInteger(ghost), added.text);
  // the teacher saves a run and the session's rules in the library
  const run = await api(server, "POST", "/api/v1/library/runs", { name: "lesson", scenario: scenario("lesson", 33) },
    { token: teacher });
  assert.equal(run.status, 201, run.text);
  library.run = run.json.id;
  const rules = await api(server, "POST", "/api/v1/library/rules", { name: "ann's rules", session: S },
    { token: teacher });
  assert.equal(rules.status, 201, rules.text);
  library.rules = rules.json.id;
  // paused: only changes add events, so that "nothing applied" is exact
  await teacherWrite("POST", "/sim/pause");
  studentSocket = await connect(server, `?session=${S}&token=${student.token}&rate=1`);
  teacherSocket = await connect(server, `?session=${S}&token=${teacher}&rate=1`);
  assert.equal(studentSocket.hello.session, teacherSocket.hello.session);

  const lock = await api(server, "PATCH", "/api/v1/sessions", { gains_locked: true }, { token: teacher });
  assert.equal(lock.status, 200, lock.text);
  assert.deepEqual(lock.json, { gains_locked: true });
  assert.equal((await api(server, "GET", "/api/v1/sessions")).json.gains_locked, true);
});

after(async () => {
  await studentSocket?.close();
  await teacherSocket?.close();
  if (server) assert.equal(await server.stop(), 0);
});

// ---- REST, the routes as written

test("locked: PATCH …/controller {params}", async () => {
  const k1 = nextGain();
  await lockedCase(rest, "PATCH", "/controller", { params: { k1 } }, k1Is(k1));
});

test("locked: PATCH …/controller {preset: paper}", async () => {
  const paper = (await api(server, "GET", "/api/v1/schema")).json.presets.dgfnc.find((p) => p.name === "paper");
  assert.ok(paper, "DGFNC has the preset 'paper'");
  await lockedCase(rest, "PATCH", "/controller", { preset: "paper" },
    (s) => assert.deepEqual(s.main.params.map((p) => p.D1), [paper.params.D1, paper.params.D1, paper.params.D1]));
});

test("locked: PATCH …/controller {kind: pid}", async () => {
  try {
    await lockedCase(rest, "PATCH", "/controller", { kind: "pid" }, (s) => assert.equal(s.main.kind, "pid"));
  } finally {
    await backToDgfnc();
  }
});

test("locked: PATCH …/controller {robot: ghost, params}", async () => {
  const k1 = nextGain();
  await lockedCase(rest, "PATCH", "/controller", () => ({ robot: ghost, params: { k1 } }), k1Is(k1, "ghost"));
});

test("locked: PUT …/controller/snapshot (the rules of GET …/controller/snapshot)", async () => {
  await lockedCase(rest, "PUT", "/controller/snapshot", () => currentRules());
});

test("locked: PUT …/controller/snapshot {rules, robot: ghost}", async () => {
  await lockedCase(rest, "PUT", "/controller/snapshot",
    async () => ({ rules: await currentRules(ghost), robot: ghost }));
});

test("locked: POST …/actions {controller_param}", async () => {
  const k1 = nextGain();
  await lockedCase(rest, "POST", "/actions", { controller_param: { name: "k1", value: k1 } }, k1Is(k1));
});

test("locked: POST …/actions {controller: {params}}", async () => {
  const k1 = nextGain();
  await lockedCase(rest, "POST", "/actions", { controller: { params: { k1 } } }, k1Is(k1));
});

test("locked: POST …/actions {controller: {kind: pid}}", async () => {
  try {
    await lockedCase(rest, "POST", "/actions", { controller: { kind: "pid" } },
      (s) => assert.equal(s.main.kind, "pid"));
  } finally {
    await backToDgfnc();
  }
});

test("locked: POST …/actions {controller: \"pid\"} (a kind as a string)", async () => {
  try {
    await lockedCase(rest, "POST", "/actions", { controller: "pid" }, (s) => assert.equal(s.main.kind, "pid"));
  } finally {
    await backToDgfnc();
  }
});

test("locked: POST …/actions {rules} (the rules action)", async () => {
  await lockedCase(rest, "POST", "/actions", async () => ({ rules: await currentRules() }));
});

test("locked: POST …/actions {payload, noise, controller_param} (a controller change among others)", async () => {
  const k1 = nextGain();
  await lockedCase(rest, "POST", "/actions",
    { payload: 0.5, noise: { angle_std: 1e-5 }, controller_param: { name: "k1", value: k1 } }, k1Is(k1));
});

test("locked: POST …/actions {robot: ghost, controller_param} (a ghost's controller)", async () => {
  const k1 = nextGain();
  await lockedCase(rest, "POST", "/actions", () => ({ robot: ghost, controller_param: { name: "k1", value: k1 } }),
    k1Is(k1, "ghost"));
});

// ---- the same route spelt otherwise (sent byte for byte); a dot segment may also be a route of nobody's

const dotSegment = (path) => /\/(\.|\.\.|%2e)\//i.test(path);
for (const path of ["//controller", "/controller/", "/%63ontroller", "/%2Fcontroller", "/./controller",
                    "/x/../controller", "/%2e/controller"]) {
  test(`locked: PATCH /api/v1/sessions/{S}${path} (raw path)`, async () => {
    const k1 = nextGain();
    await lockedCase(raw, "PATCH", path, { params: { k1 } }, k1Is(k1), { unrouted: dotSegment(path) });
  });
}

test("locked: PUT /api/v1/sessions/{S}//controller//snapshot (raw path)", async () => {
  await lockedCase(raw, "PUT", "//controller//snapshot", () => currentRules());
});

// ---- the student's own socket

test("locked, socket: POST /api/v1/actions {controller_param}", async () => {
  const k1 = nextGain();
  await lockedCase(socket, "POST", "/api/v1/actions", { controller_param: { name: "k1", value: k1 } }, k1Is(k1));
});

test("locked, socket: POST /api/v1/actions {controller: {params}}", async () => {
  const k1 = nextGain();
  await lockedCase(socket, "POST", "/api/v1/actions", { controller: { params: { k1 } } }, k1Is(k1));
});

test("locked, socket: POST /api/v1/actions {rules}", async () => {
  await lockedCase(socket, "POST", "/api/v1/actions", async () => ({ rules: await currentRules() }));
});

test("locked, socket: PATCH /api/v1/controller {params}", async () => {
  const k1 = nextGain();
  await lockedCase(socket, "PATCH", "/api/v1/controller", { params: { k1 } }, k1Is(k1));
});

test("locked, socket: PATCH /api/v1//controller {params} (a doubled slash)", async () => {
  const k1 = nextGain();
  await lockedCase(socket, "PATCH", "/api/v1//controller", { params: { k1 } }, k1Is(k1));
});

test("locked, socket: PATCH /api/v1/%63ontroller {params} (a percent-encoded character)", async () => {
  const k1 = nextGain();
  await lockedCase(socket, "PATCH", "/api/v1/%63ontroller", { params: { k1 } }, k1Is(k1));
});

test("locked, socket: PUT /api/v1/controller/snapshot", async () => {
  await lockedCase(socket, "PUT", "/api/v1/controller/snapshot", () => currentRules());
});

// ---- what loads a controller with the rest: a scenario, a library run, a library rule set
// (last: a loaded scenario replaces the ghosts)

test("locked: POST /api/v1/library/rules/{ID}/load {session: S} (a saved rule set into its own session)", async () => {
  await lockedCase(rest, "POST", `/api/v1/library/rules/${library.rules}/load`, () => ({ session: S }));
});

test("locked, socket: POST /api/v1/session/scenario (a scenario file carries a controller)", async () => {
  const k1 = nextGain();
  await lockedCase(socket, "POST", "/api/v1/session/scenario", scenario("socket scenario", k1), k1Is(k1));
});

test("locked: POST …/session/scenario (a scenario file carries a controller)", async () => {
  const k1 = nextGain();
  await lockedCase(rest, "POST", "/session/scenario", scenario("rest scenario", k1), k1Is(k1));
});

test("locked: POST /api/v1/library/runs/{ID}/load {session: S} (a saved run into its own session)", async () => {
  await lockedCase(rest, "POST", `/api/v1/library/runs/${library.run}/load`, () => ({ session: S }), (s) => {
    assert.equal(s.scenario.name, "lesson");
    k1Is(33)(s);
  });
});

// ---- what the lock leaves alone, then the unlock

test("under the lock the student's other writes pass: pause, resume, a step, a push, a trajectory, a payload",
  async () => {
    const gains = async () => (await api(server, "GET", `/api/v1/sessions/${S}/controller`)).json;
    const held = await gains();
    const own = (method, path, body) => rest(student.token, method, path, body);
    const passes = async (r) => assert.equal(r.status, 200, r.text);
    await passes(await own("POST", "/sim/resume"));
    await passes(await own("POST", "/sim/pause"));
    await passes(await own("POST", "/sim/step", { steps: 5 }));
    await passes(await own("POST", "/disturbances",
      { channel: "tool_force", profile: "step", force: [20, 0, 0], duration: 0.2 }));
    await passes(await own("PUT", "/trajectory", { kind: "circle", centre: [0, 0, 0.4], radius: 0.025, period: 5 }));
    await passes(await own("POST", "/actions", { payload: 0.3 }));
    await passes(await own("PATCH", "/sim", { speed: 2 }));
    await passes(await socket(student.token, "POST", "/api/v1/sim/resume"));
    await passes(await socket(student.token, "POST", "/api/v1/sim/pause"));
    await passes(await socket(student.token, "POST", "/api/v1/actions", { payload: 0.2 }));
    assert.equal((await api(server, "GET", `/api/v1/sessions/${S}/trajectory`)).json.radius, 0.025);
    assert.deepEqual(await gains(), held, "the gains are the teacher's still");
  });

test("after the unlock the student's controller changes pass", async () => {
  const unlock = await api(server, "PATCH", "/api/v1/sessions", { gains_locked: false }, { token: teacher });
  assert.equal(unlock.status, 200, unlock.text);
  assert.deepEqual(unlock.json, { gains_locked: false });
  assert.equal((await api(server, "GET", "/api/v1/sessions")).json.gains_locked, false);
  const passes = async (r, check) => {
    assert.equal(r.status, 200, r.text);
    if (check) check((await fingerprint()).state);
  };
  let k1 = nextGain();
  await passes(await rest(student.token, "PATCH", "/controller", { params: { k1 } }), k1Is(k1));
  k1 = nextGain();
  await passes(await rest(student.token, "POST", "/actions", { controller_param: { name: "k1", value: k1 } }),
    k1Is(k1));
  k1 = nextGain();
  await passes(await raw(student.token, "PATCH", "//controller", { params: { k1 } }), k1Is(k1));
  k1 = nextGain();
  await passes(await socket(student.token, "POST", "/api/v1/actions", { controller: { params: { k1 } } }), k1Is(k1));
  await passes(await rest(student.token, "PUT", "/controller/snapshot", await currentRules()));
  k1 = nextGain();
  await passes(await rest(student.token, "POST", "/session/scenario", scenario("mine", k1)), k1Is(k1));
  await passes(await rest(student.token, "POST", `/api/v1/library/runs/${library.run}/load`, { session: S }));
});
