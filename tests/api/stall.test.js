// A client that stops reading (its socket paused) delays neither the simulation loop nor the
// other clients: its stale state frames are dropped (counted in /metrics) and the server's memory
// stays bounded.
import { test } from "node:test";
import assert from "node:assert/strict";
import { startServer, api, connect, metric, rss, sleep } from "./lib/server.js";

async function metrics(server) {
  return (await api(server, "GET", "/api/v1/metrics")).text;
}

test("a stalled client is dropped frames, not waited for", async () => {
  const server = await startServer(["--rate-limit", "0"]);
  try {
    for (const kind of ["pid", "smc", "dgfnc"])
      assert.equal((await api(server, "POST", "/api/v1/ghosts", { controller: { kind } })).status, 200);
    const stalled = await connect(server, "?rate=250&format=json");
    const healthy = await connect(server, "?rate=30");
    await sleep(500);
    stalled.ws._socket.pause();  // stop reading: the kernel buffers fill, then the server's queue

    let dropped = 0;
    for (let i = 0; i < 120 && dropped === 0; i++) {
      await sleep(250);
      dropped = metric(await metrics(server), "psplab_ws_frames_dropped_total");
    }
    assert.ok(dropped > 0, "frames to the stalled client are dropped");

    const m0 = await metrics(server);
    const state0 = (await api(server, "GET", "/api/v1/state")).json;
    const frames0 = healthy.frames.length;
    const rss0 = rss(server.proc.pid);
    const t0 = Date.now();
    await sleep(4000);
    const seconds = (Date.now() - t0) / 1000;
    const m1 = await metrics(server);
    const state1 = (await api(server, "GET", "/api/v1/state")).json;
    const rss1 = rss(server.proc.pid);

    const frames = healthy.frames.length - frames0;
    const steps = state1.step - state0.step;
    const overruns = metric(m1, "psplab_loop_overruns_total") - metric(m0, "psplab_loop_overruns_total");
    console.log(
      `stall: ${frames} frames to the healthy client in ${seconds.toFixed(1)} s at 30 Hz, ${steps} steps, ` +
      `${overruns} overruns, dropped ${
        metric(m1, "psplab_ws_frames_dropped_total") - metric(m0, "psplab_ws_frames_dropped_total")} frames, ` +
      `RSS ${(rss0 / 2 ** 20).toFixed(1)} → ${(rss1 / 2 ** 20).toFixed(1)} MiB`);
    assert.ok(frames >= 30 * seconds * 0.3, `the healthy client keeps receiving (${frames} frames)`);
    assert.ok(steps >= 1000 * seconds * 0.5, `the loop keeps real time (${steps} steps)`);
    assert.ok(
      metric(m1, "psplab_ws_frames_dropped_total") > metric(m0, "psplab_ws_frames_dropped_total"), "drops continue");
    assert.ok(rss1 - rss0 < 64 * 2 ** 20, `memory stays bounded (${rss0} → ${rss1})`);

    // Events still reach the healthy client while the other one is stalled.
    const change = await api(server, "PATCH", "/api/v1/controller", { params: { k1: 9 } });
    await healthy.waitFor((m) => m.type === "event" && m.event.seq === change.json.event_seq, 10_000, "event");

    stalled.ws._socket.resume();
    await healthy.close();
    stalled.ws.terminate();
    assert.equal((await api(server, "GET", "/api/v1/healthz")).status, 200);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});
