// A class a student cannot take over, against a real server: the class code is 10 characters of
// Crockford's base 32 and falls to no guessing (after 5 wrong codes an address backs off with 429
// and Retry-After, even for the right code, counted in /metrics), and one student's token cannot
// fill the class by branching (--max-branches-per-student: the next branch is refused with 409
// naming the quota, and the class link still admits the next student), and a student answered 201
// is in the store before the answer (killed at once, the server comes back with the session and its
// token). Behind a --trusted-proxy the backoff counts the forwarded client, not the proxy; a student
// token holds at most 4 sockets, the teacher's and token-less viewers more.
//
//   PSPLAB_BINARY=build/release/server/psplab node --test tests/api/class_trust.test.js
import { test } from "node:test";
import assert from "node:assert/strict";
import { randomBytes } from "node:crypto";
import { mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import WebSocket from "ws";
import { startServer, api, connect, metric } from "./lib/server.js";

const teacher = randomBytes(16).toString("hex");

async function codeOf(server) {
  return new URL(await server.classLink()).searchParams.get("class");
}

test("wrong class codes back off per address: 403 five times, then 429 with Retry-After", async (t) => {
  const server = await startServer(["--token", teacher]);
  t.after(() => server.stop());
  const code = await codeOf(server);
  assert.match(code, /^[0-9A-HJKMNP-TV-Z]{10}$/);
  // typed forgivingly: lower case with a dash joins
  const typed = `${code.slice(0, 5)}-${code.slice(5)}`.toLowerCase();
  const ann = await api(server, "POST", "/api/v1/sessions", { name: "ann", class: typed });
  assert.equal(ann.status, 201, ann.text);

  for (let k = 0; k < 5; ++k) {
    const r = await api(server, "POST", "/api/v1/sessions", { name: "eve", class: "0000000000" });
    assert.equal(r.status, 403, r.text);
    assert.equal(r.json.error.field, "class");
  }
  const sixth = await api(server, "POST", "/api/v1/sessions", { name: "eve", class: "0000000001" });
  assert.equal(sixth.status, 429, sixth.text);
  assert.equal(sixth.json.error.code, "rate_limited");
  assert.ok(Number(sixth.headers.get("retry-after")) >= 1, sixth.headers.get("retry-after"));
  // locked out: the right code is refused too, so a guess that hits cannot be told from one that misses
  const right = await api(server, "POST", "/api/v1/sessions", { name: "bob", class: code });
  assert.equal(right.status, 429, right.text);
  const metrics = (await api(server, "GET", "/metrics")).text;
  assert.equal(metric(metrics, "psplab_class_code_wrong_total"), 6);
  assert.ok(metric(metrics, "psplab_class_code_backoff_total") >= 1);
  // after the back-off the right code joins
  await new Promise((r) => setTimeout(r, 1100 * Number(sixth.headers.get("retry-after"))));
  const later = await api(server, "POST", "/api/v1/sessions", { name: "bob", class: code });
  assert.equal(later.status, 201, later.text);
});

test("a student's branches stop at --max-branches-per-student, and the next student still joins", async (t) => {
  const server = await startServer(["--token", teacher, "--max-sessions", "6", "--max-branches-per-student", "3"]);
  t.after(() => server.stop());
  const code = await codeOf(server);
  const ann = await api(server, "POST", "/api/v1/sessions", { name: "ann", class: code });
  assert.equal(ann.status, 201, ann.text);
  const { id, token } = ann.json;
  // wait until the session has a past to branch from
  let past = null;
  for (let k = 0; k < 100 && !(past && past.last_step > past.first_step); ++k) {
    past = (await api(server, "GET", `/api/v1/sessions/${id}/sim`)).json.past;
    await new Promise((r) => setTimeout(r, 50));
  }
  const branch = (name, from = id) =>
    api(server, "POST", "/api/v1/sessions", { name, from: { session: from, at_step: past.first_step } }, { token });
  const made = [];
  for (let k = 0; k < 3; ++k) {
    const r = await branch(`ann ${k}`);
    assert.equal(r.status, 201, r.text);
    made.push(r.json);
  }
  const fourth = await branch("ann 3");
  assert.equal(fourth.status, 409, fourth.text);
  assert.equal(fourth.json.error.field, "from.session");
  assert.match(fourth.json.error.message, /--max-branches-per-student/);
  // a branch's own token branches against the same quota
  const viaBranch = await api(server, "POST", "/api/v1/sessions",
    { name: "ann b", from: { session: made[0].id, at_step: past.first_step } }, { token: made[0].token });
  assert.equal(viaBranch.status, 409, viaBranch.text);
  // the class still has room for the next student
  const bob = await api(server, "POST", "/api/v1/sessions", { name: "bob", class: code });
  assert.equal(bob.status, 201, bob.text);
  // removing a branch gives the quota back
  const removed = await api(server, "DELETE", `/api/v1/sessions/${made[2].id}`, undefined, { token: teacher });
  assert.equal(removed.status, 200, removed.text);
  assert.equal((await branch("ann 4")).status, 201);
});

test("a student answered 201 is durable: SIGKILL at once, and the restart has the session and its token", async () => {
  const data = mkdtempSync(join(tmpdir(), "psplab-durable-"));
  let server = await startServer(["--token", teacher, "--data", data]);
  const code = await codeOf(server);
  const joined = [];
  for (const name of ["ann", "bob", "cy"]) {
    const r = await api(server, "POST", "/api/v1/sessions", { name, class: code });
    assert.equal(r.status, 201, r.text);
    joined.push(r.json);
  }
  await server.stop("SIGKILL");  // 0 ms after the last 201
  server = await startServer(["--token", teacher, "--data", data]);
  try {
    const listed = (await api(server, "GET", "/api/v1/sessions")).json.sessions.map((s) => s.id);
    for (const s of joined) {
      assert.ok(listed.includes(s.id), `${s.name}'s session ${s.id} is back (${listed})`);
      const pause = await api(server, "POST", `/api/v1/sessions/${s.id}/sim/pause`, {}, { token: s.token });
      assert.equal(pause.status, 200, pause.text);
    }
  } finally {
    await server.stop();
  }
});

test("behind a trusted proxy the backoff counts the forwarded client, not the proxy", async (t) => {
  const server = await startServer(["--token", teacher, "--trusted-proxy", "127.0.0.1"]);
  t.after(() => server.stop());
  const code = await codeOf(server);
  const from = (address) => ({ headers: { "x-forwarded-for": `198.51.100.9, ${address}` } });
  for (let k = 0; k < 6; ++k)
    await api(server, "POST", "/api/v1/sessions", { name: "eve", class: "0000000000" }, from("203.0.113.7"));
  const eve = await api(server, "POST", "/api/v1/sessions", { name: "eve", class: code }, from("203.0.113.7"));
  assert.equal(eve.status, 429, "the guessing client backs off");
  const ann = await api(server, "POST", "/api/v1/sessions", { name: "ann", class: code }, from("203.0.113.8"));
  assert.equal(ann.status, 201, "a classmate behind the same proxy joins: " + ann.text);
  assert.match(server.log(), /from 203\.0\.113\.7: 429/);
});

/** The status of a /ws upgrade: 101 when it opened (then closed again), else the refusal's. */
function upgradeStatus(server, query) {
  return new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws${query}`);
    ws.once("open", () => resolve(101) || ws.close());
    ws.once("unexpected-response", (_, res) => resolve(res.statusCode));
    ws.once("error", () => {});
  });
}

test("a student token holds at most 4 sockets; the teacher's and token-less viewers more", async (t) => {
  const server = await startServer(["--token", teacher]);
  t.after(() => server.stop());
  const ann = (await api(server, "POST", "/api/v1/sessions", { name: "ann", class: await codeOf(server) })).json;
  const sockets = [];
  t.after(() => sockets.forEach((c) => c.ws.close()));
  for (let k = 0; k < 4; ++k) sockets.push(await connect(server, `?session=${ann.id}&token=${ann.token}`));
  assert.equal(await upgradeStatus(server, `?session=${ann.id}&token=${ann.token}`), 429);
  assert.equal(await upgradeStatus(server, `?token=${ann.token}`), 429, "on any session's socket");
  sockets.pop().ws.close();
  await new Promise((r) => setTimeout(r, 300));
  sockets.push(await connect(server, `?session=${ann.id}&token=${ann.token}`));  // a closed one makes room
  for (let k = 0; k < 6; ++k) sockets.push(await connect(server, `?token=${teacher}`), await connect(server));
});
