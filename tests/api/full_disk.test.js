// A store on a disk that fills up while the class runs: a real filesystem (a small tmpfs, mounted
// as root: CI runs as root; elsewhere the test is skipped, saying why), a real `psplab serve`.
// Writes that cannot be kept answer 507 insufficient_storage naming the store, /healthz turns 503
// with "store": "failing", /metrics counts the failures, a student is not answered 201 for a
// session the store does not hold, the final checkpoint says it failed and exits 5, and a start on
// the full folder stops with exit 2 naming it.
import { test } from "node:test";
import assert from "node:assert/strict";
import { closeSync, mkdtempSync, mkdirSync, openSync, rmSync, statfsSync, writeSync } from "node:fs";
import { spawnSync } from "node:child_process";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { startServer, api, errorOf, sleep } from "./lib/server.js";

const teacher = "teacher-token-1234";
const isRoot = process.getuid?.() === 0;

/** A tmpfs of `mib` MiB at a new folder; returns { dir, unmount() }. */
function smallDisk(mib) {
  const dir = mkdtempSync(join(tmpdir(), "psplab-full-"));
  const mounted = spawnSync("mount", ["-t", "tmpfs", "-o", `size=${mib}m`, "tmpfs", dir], { encoding: "utf8" });
  if (mounted.status !== 0) throw new Error(`mount failed: ${mounted.stderr}`);
  return { dir, unmount: () => spawnSync("umount", ["-l", dir]) };
}

/** Fills the filesystem of `dir` to its last byte (chunks ever smaller until none fits). */
function fillUp(dir) {
  const fd = openSync(join(dir, "filler"), "w");
  try {
    for (const chunk of [1 << 20, 1 << 16, 1 << 12, 1 << 9, 1]) {
      const bytes = Buffer.alloc(chunk);
      try {
        for (;;) writeSync(fd, bytes);
      } catch (e) {
        if (e.code !== "ENOSPC") throw e;
      }
    }
  } finally {
    closeSync(fd);
  }
  return statfsSync(dir).bavail;
}

test("a disk that fills up: 507 naming the store, /healthz 503, counted, the final checkpoint says so",
  { skip: isRoot ? false : "needs root to mount a small tmpfs (CI runs as root)" }, async () => {
    const disk = smallDisk(16);
    const data = join(disk.dir, "data");
    mkdirSync(data);
    const serve = () => startServer(["--token", teacher, "--data", data, "--rate-limit", "0"]);
    const server = await serve();
    const write = (method, path, body) => api(server, method, path, body, { token: teacher });
    try {
      const health = await api(server, "GET", "/api/v1/healthz");
      assert.equal(health.status, 200);
      assert.equal(health.json.store, "ok");
      assert.equal((await write("POST", "/api/v1/library/sessions", { name: "before" })).status, 201);
      await sleep(1500);  // a first checkpoint or two
      assert.equal(fillUp(disk.dir), 0, "no block left");

      // a saved session (a checkpoint) the store has no room for: 507, naming it
      const refused = await write("POST", "/api/v1/library/sessions", { name: "after" });
      assert.equal(refused.status, 507, refused.text);
      const e = errorOf(refused);
      assert.equal(e.code, "insufficient_storage");
      assert.equal(e.field, "store");
      assert.ok(e.message.includes(join(data, "psplab.db")), e.message);

      // /healthz says so while the writes fail
      let failing;
      for (let k = 0; k < 100 && failing?.status !== 503; ++k) {
        failing = await api(server, "GET", "/api/v1/healthz");
        if (failing.status !== 503) await sleep(100);
      }
      assert.equal(failing.status, 503, failing.text);
      assert.equal(failing.json.store, "failing");
      // the save and then the running session's checkpoints (about one a second) are counted
      let metrics, failures = 0;
      for (let k = 0; k < 100 && failures < 2; ++k) {
        if (k > 0) await sleep(100);
        metrics = (await api(server, "GET", "/api/v1/metrics")).text;
        failures = Number(metrics.match(/^psplab_store_write_failures_total (\S+)$/m)?.[1]);
      }
      assert.ok(failures >= 2, `psplab_store_write_failures_total ${failures}`);
      assert.match(metrics, /^psplab_store_failing 1$/m);

      // a student who joins is not answered 201 for a session the store does not hold
      const joined = await write("POST", "/api/v1/sessions", { name: "Ada" });
      assert.equal(joined.status, 507, joined.text);
      const listed = (await api(server, "GET", "/api/v1/sessions")).json.sessions;
      assert.deepEqual(listed.map((s) => s.name), ["teacher"], "no session left behind");
      const lines = server.log().split("\n").filter((l) => l.includes("store: a write failed"));
      assert.ok(lines.length < failures, `failures are logged in runs, not each (${lines.length} lines)`);
    } finally {
      const code = await server.stop("SIGTERM");
      try {
        assert.equal(code, 5, "the final checkpoint could not be written");
        assert.match(server.log(), /final checkpoint failed: \d+ of \d+ sessions not written to .*psplab\.db/);
        assert.doesNotMatch(server.log(), /final checkpoint of \d+ sessions written/);
        // a start on the full folder stops, naming it and what is wrong
        await assert.rejects(serve(), (err) => {
          assert.match(err.message, /exited with 2/);
          assert.ok(err.message.includes(join(data, "psplab.db")), err.message);
          assert.match(err.message, /the disk is full: \d+ KiB free, the store needs at least \d+ KiB/);
          return true;
        });
      } finally {
        rmSync(join(disk.dir, "filler"), { force: true });
        disk.unmount();
      }
    }
  });
