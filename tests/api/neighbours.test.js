// Two servers on one machine: each pins its simulation thread to the last CPU at the same SCHED_FIFO
// priority (as root). The first one at 10x speed must still leave the CPU to the second's thread,
// which otherwise stays at step 0 (docs/load.md, "On time").
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, api, sleep } from "./lib/server.js";

const servers = [];
after(async () => {
  for (const s of servers) assert.equal(await s.stop(), 0);
});

test("a server at 10x speed leaves the simulation CPU to a second server's loop", async () => {
  const fast = await startServer(["--speed", "10"]);
  servers.push(fast);
  const second = await startServer([]);
  servers.push(second);
  const first = (await api(second, "GET", "/api/v1/state")).json.step;
  await sleep(1000);
  const state = await api(second, "GET", "/api/v1/state");
  assert.equal(state.status, 200);
  const stepped = state.json.step - first;
  assert.ok(stepped > 500, `the second server stepped ${stepped} times in 1 s`);
  const fastState = await api(fast, "GET", "/api/v1/state");
  assert.ok(fastState.json.step > 5000, `the fast server is at step ${fastState.json.step}`);
  for (const s of [fast, second]) assert.match(s.log(), /simulation thread runs with/);
});
