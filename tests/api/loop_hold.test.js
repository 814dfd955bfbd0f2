// No request holds the simulation loop: a long step request runs in slices between other commands,
// and the disturbances a session holds are capped (docs/protocol.md, "Limits"). Both are
// checked from outside, against a real server.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, api, errorOf } from "./lib/server.js";

let server;
before(async () => (server = await startServer(["--paused", "--rate-limit", "0"])));
after(async () => assert.equal(await server.stop(), 0));

test("a read behind 100 000 steps with three ghosts is answered while the steps run", async () => {
  for (const kind of ["pid", "smc", "sofnn"])
    assert.equal((await api(server, "POST", "/api/v1/ghosts", { controller: { kind } })).status, 200);
  let stepDone = 0;
  const stepping = api(server, "POST", "/api/v1/sim/step", { steps: 100000 }).then((r) => {
    stepDone = performance.now();
    return r;
  });
  // wait until the steps have begun, then read
  for (let k = 0; k < 200; ++k) {
    const state = await api(server, "GET", "/api/v1/state");
    if (state.json.step > 0) break;
  }
  const asked = performance.now();
  const rules = await api(server, "GET", "/api/v1/controller/rules");
  const answered = performance.now();
  assert.equal(rules.status, 200);
  const step = await stepping;
  assert.equal(step.status, 200, step.text);
  assert.equal(step.json.step, 100000);
  assert.ok(stepDone === 0 || answered < stepDone, "the read was answered before the long request finished");
  assert.ok(answered - asked < 250, `the read waited ${(answered - asked).toFixed(0)} ms`);
  // a second long request while one runs is refused, naming the field
  const first = api(server, "POST", "/api/v1/sim/step", { steps: 100000 });
  let second;
  for (let k = 0; k < 200; ++k) {
    second = await api(server, "POST", "/api/v1/sim/step", { steps: 1 });
    if (second.status === 409) break;
  }
  assert.equal(second.status, 409);
  assert.equal(errorOf(second).field, "steps");
  assert.equal((await first).status, 200);
  for (const g of (await api(server, "GET", "/api/v1/ghosts")).json.ghosts)
    await api(server, "DELETE", `/api/v1/ghosts/${g.robot}`);
});

test("at most 256 disturbances are held; the next is 409 naming the limit, and finished ones make room",
     async () => {
  await api(server, "POST", "/api/v1/sim/reset");
  const push = { channel: "tool_force", profile: "step", force: [0.01, 0, 0], duration: 0.01 };
  for (let k = 0; k < 256; ++k) {
    const r = await api(server, "POST", "/api/v1/disturbances", push);
    assert.equal(r.status, 200, r.text);
  }
  const over = await api(server, "POST", "/api/v1/disturbances", push);
  assert.equal(over.status, 409);
  const e = errorOf(over);
  assert.equal(e.field, "disturbance");
  assert.match(e.message, /at most 256/);
  // 20 steps: every one of them ended and was dropped
  assert.equal((await api(server, "POST", "/api/v1/sim/step", { steps: 20 })).status, 200);
  const again = await api(server, "POST", "/api/v1/disturbances", push);
  assert.equal(again.status, 200, again.text);
  const listed = (await api(server, "GET", "/api/v1/disturbances")).json.disturbances;
  assert.ok(listed.length <= 65, `GET /disturbances lists ${listed.length}: the held one and the newest ended`);
  assert.equal(listed.at(-1).id, 257);
});
