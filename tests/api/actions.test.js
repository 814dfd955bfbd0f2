// POST /api/v1/actions: timeline actions applied now (payload, noise, fault, friction), with the
// step they took effect at, broadcast as a change event, refused with the field and the limit.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, api, errorOf } from "./lib/server.js";

let server;
before(async () => {
  server = await startServer(["--rate-limit", "0"]);
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

test("payload, noise and a fault in one request take effect at one step", async () => {
  const r =
    await api(server, "POST", "/api/v1/actions", { payload: 1.5, noise: { angle_std: 1e-4 }, fault: [1, 0.5, 1] });
  assert.equal(r.status, 200, r.text);
  assert.ok(Number.isInteger(r.json.step) && r.json.step >= 0);
  const events = (await api(server, "GET", "/api/v1/events?since=0")).json.events;
  const change = events.find((e) => e.kind === "change_applied" && e.step === r.json.step);
  assert.deepEqual(change.data.actions.map((a) => Object.keys(a)[0]).sort(), ["fault", "noise", "payload"]);
});

test("bad actions are refused naming the field and the limit; nothing is applied", async () => {
  const changes = async () =>
    (await api(server, "GET", "/api/v1/events?since=0")).json.events.filter((x) => x.kind === "change_applied").length;
  const before = await changes();
  let e = errorOf(await api(server, "POST", "/api/v1/actions", { payload: 99 }));
  assert.equal(e.field, "payload");
  assert.match(e.message, /\[0, 20\]/);
  e = errorOf(await api(server, "POST", "/api/v1/actions", { payload: 1, fault: [1, 2, 1] }));
  assert.equal(e.field, "fault[1]");
  e = errorOf(await api(server, "POST", "/api/v1/actions", { launch: true }));
  assert.match(e.message, /unknown action/);
  e = errorOf(await api(server, "POST", "/api/v1/actions", {}));
  assert.match(e.message, /at least one action/);
  assert.equal(await changes(), before);
});
