// Reproducibility with --loop-timing modelled: a paused session stepped through /sim/step equals
// `psplab run` of the same scenario sample for sample; the exported session replays bit for bit;
// ghosts step in lockstep with the main robot.
import { test } from "node:test";
import assert from "node:assert/strict";
import { join } from "node:path";
import { readFileSync, writeFileSync } from "node:fs";
import { startServer, api, scenarioFile, runScenario, repo } from "./lib/server.js";

const STEPS = 600;

function baseScenario() {
  const s = JSON.parse(readFileSync(join(repo, "assets/scenarios/circle-dgfnc.json"), "utf8"));
  s.duration = STEPS * 1e-3;
  s.simulation = { loop_timing: "modelled" };
  s.output = { decimation: 1 };
  return s;
}

/** The columns that differ between reruns: the wall-clock times. */
const WALL_CLOCK = ["compute_time", "wall_ns"];

/** CSV lines without the columns named (the header line names them). */
function without(lines, names) {
  const drop = new Set(names.map((n) => lines[0].split(",").indexOf(n)));
  assert.ok(!drop.has(-1), `${names} in ${lines[0]}`);
  return lines.map((l) => l.split(",").filter((_, i) => !drop.has(i)).join(","));
}

async function historyCsv(server, robot = 0, count = STEPS) {
  const r = await api(server, "GET", `/api/v1/history?since=0&limit=${count}&format=csv&robot=${robot}`);
  assert.equal(r.status, 200, r.text);
  return r.text.trimEnd().split("\n");
}

async function ok(server, method, path, body) {
  const r = await api(server, method, path, body);
  assert.equal(r.status, 200, `${method} ${path}: ${r.text}`);
  return r.json;
}

test("a paused session stepped by /sim/step equals psplab run, sample for sample", async () => {
  const { dir, file } = scenarioFile(baseScenario());
  const expected = runScenario(file, join(dir, "run"));
  assert.equal(expected.length, STEPS + 1);
  const server = await startServer(["--scenario", file, "--loop-timing", "modelled", "--paused"]);
  try {
    const first = await ok(server, "POST", "/api/v1/sim/step", { steps: 250 });
    assert.equal(first.step, 250);
    await ok(server, "POST", "/api/v1/sim/step", { steps: STEPS - 250 });
    const got = await historyCsv(server);
    assert.equal(got[0], expected[0], "same columns");
    assert.deepEqual(without(got, WALL_CLOCK), without(expected, WALL_CLOCK));
    // JSON history holds the same doubles (full precision)
    const tool = ["tool_x", "tool_y", "tool_z"];
    const json = await api(server, "GET", `/api/v1/history?since=${STEPS - 1}&fields=${tool}`);
    const last = expected.at(-1).split(",").map(Number);
    const header = expected[0].split(",");
    assert.deepEqual(tool.map((k) => json.json.samples[0][k]), tool.map((k) => last[header.indexOf(k)]));
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("the exported session replays bit-identically with psplab run", async () => {
  const { dir, file } = scenarioFile(baseScenario());
  const server = await startServer(["--scenario", file, "--loop-timing", "modelled", "--paused"]);
  try {
    await ok(server, "POST", "/api/v1/sim/step", { steps: 150 });
    await ok(server, "PATCH", "/api/v1/controller", { params: { k1: 12 } });
    await ok(server, "POST", "/api/v1/sim/step", { steps: 100 });
    await ok(
      server, "POST", "/api/v1/disturbances",
      { channel: "tool_force", profile: "step", force: [0, 0.5, 0], duration: 0.05 });
    await ok(server, "POST", "/api/v1/sim/step", { steps: 100 });
    await ok(server, "PATCH", "/api/v1/controller", { joint: 2, params: { D1: 0.02 } });
    await ok(server, "POST", "/api/v1/sim/step", { steps: STEPS - 350 });
    const exported = await ok(server, "GET", "/api/v1/session/scenario");
    assert.ok(exported.timeline.length >= 3, JSON.stringify(exported.timeline));
    exported.output = { decimation: 1 };
    const replayFile = join(dir, "exported.json");
    writeFileSync(replayFile, JSON.stringify(exported));
    const replay = runScenario(replayFile, join(dir, "replay"));
    const live = await historyCsv(server);
    assert.equal(replay.length, live.length);
    assert.deepEqual(without(replay, WALL_CLOCK), without(live, WALL_CLOCK));
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test(
  "ghosts run in lockstep: same steps, trajectory and disturbances; the same controller gives the same samples",
  async () => {
    const { file } = scenarioFile(baseScenario());
    const server = await startServer(["--scenario", file, "--loop-timing", "modelled", "--paused"]);
    try {
      const twin = (await ok(server, "POST", "/api/v1/ghosts", { controller: { kind: "dgfnc" } })).robot;
      const pid = (await ok(server, "POST", "/api/v1/ghosts", { controller: { kind: "pid" } })).robot;
      await ok(server, "POST", "/api/v1/sim/step", { steps: 200 });
      await ok(
        server, "POST", "/api/v1/disturbances",
        { channel: "tool_force", profile: "impulse", force: [0.5, 0, 0], duration: 0.01 });
      await ok(server, "POST", "/api/v1/sim/step", { steps: 200 });
      const main = await historyCsv(server, 0, 400);
      const same = await historyCsv(server, twin, 400);
      assert.deepEqual(without(same, [...WALL_CLOCK, "robot"]), without(main, [...WALL_CLOCK, "robot"]));
      const other = (await historyCsv(server, pid, 400)).slice(1).map((l) => l.split(","));
      const mainRows = main.slice(1).map((l) => l.split(","));
      assert.equal(other.length, mainRows.length);
      const disturbances = main[0].split(",").indexOf("disturbances");
      for (let i = 0; i < other.length; i++) {
        assert.deepEqual(other[i].slice(0, 5), mainRows[i].slice(0, 5), `step and desired tool point at row ${i}`);
        assert.equal(other[i][disturbances], mainRows[i][disturbances], `disturbance flags at row ${i}`);
      }
      assert.notDeepEqual(
        other.map((r) => r[5]), mainRows.map((r) => r[5]), "a different controller moves differently");
    } finally {
      assert.equal(await server.stop(), 0);
    }
  });
