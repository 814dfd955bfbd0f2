// `psplab bench-ws` (tools/bench_ws/bench_ws.cpp) against a real `psplab serve`: a few clients for a
// second in each mode. Checks that the tool connects, decodes the frames' wall_ns stamps, reads
// the metrics and the server's CPU — never how fast anything is (docs/load.md has the figures).
import { test } from "node:test";
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import { startServer, binary, TIMEOUT } from "./lib/server.js";

/** Runs psplab with `args`; resolves { code, stdout, stderr }. */
function psplab(args) {
  return new Promise((resolve, reject) => {
    const proc = spawn(binary, args, { stdio: ["ignore", "pipe", "pipe"] });
    let stdout = "";
    let stderr = "";
    proc.stdout.on("data", (d) => (stdout += d));
    proc.stderr.on("data", (d) => (stderr += d));
    const timer = setTimeout(() => reject(new Error(`bench-ws did not finish; stderr:\n${stderr}`)), TIMEOUT);
    proc.on("exit", (code) => {
      clearTimeout(timer);
      resolve({ code, stdout, stderr });
    });
  });
}

test("bench-ws --mode ws counts stamped frames, reads the loop metrics and the server CPU", async () => {
  const server = await startServer();
  try {
    const r = await psplab(["bench-ws", "--port", String(server.port), "--clients", "4", "--rate", "30",
                            "--duration", "1", "--warmup", "0.2", "--server-pid", String(server.proc.pid)]);
    assert.equal(r.code, 0, r.stderr);
    const report = JSON.parse(r.stdout);
    assert.equal(report.clients_failed, 0);
    assert.ok(report.frames.total > 0, r.stdout);
    assert.equal(report.frames.without_stamp, 0);
    assert.equal(report.latency_ms.count, report.frames.total);
    assert.ok(report.latency_ms.p50 >= 0 && report.latency_ms.p99 >= report.latency_ms.p50);
    assert.equal(report.frames.expected_per_client, 30);
    assert.ok(report.bytes_per_s > 0);
    assert.equal(report.loop.metrics_read, true);
    assert.ok(report.loop.steps > 0);
    assert.equal(typeof report.loop.overruns, "number");
    assert.equal(typeof report.server_cpu_percent, "number");
    // The server's counter is read just before and after the window, the clients count what arrives in
    // it: frames in flight at either edge fall on one side only (a few per client at 30 Hz).
    const slack = 4 * 30 * 0.25;
    assert.ok(report.server_ws.frames_sent >= report.frames.total - slack,
              `server sent ${report.server_ws.frames_sent}, clients counted ${report.frames.total}`);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("bench-ws --mode state counts GET /api/v1/state responses", async () => {
  const server = await startServer();
  try {
    const r = await psplab(["bench-ws", "--mode", "state", "--port", String(server.port), "--clients", "2",
                            "--duration", "1", "--warmup", "0"]);
    assert.equal(r.code, 0, r.stderr);
    const report = JSON.parse(r.stdout);
    assert.equal(report.non_200, 0);
    assert.ok(report.latency_ms.count > 0 && report.requests_per_s > 0, r.stdout);
    assert.equal(report.server_cpu_percent, undefined);  // no --server-pid
  } finally {
    await server.stop();
  }
});

test("bench-ws refuses bad options and an unreachable port with exit 2", async () => {
  const bad = await psplab(["bench-ws", "--clients", "0"]);
  assert.equal(bad.code, 2);
  assert.match(bad.stderr, /--clients/);
  const unreachable =
    await psplab(["bench-ws", "--port", "18399", "--clients", "1", "--duration", "0.2", "--warmup", "0"]);
  assert.equal(unreachable.code, 2);
  assert.match(unreachable.stderr, /no client could connect/);
});
