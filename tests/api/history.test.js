// GET /history?window= against a real server at 10× speed: a window longer than the sample ring
// comes from the server's history in parts that name their decimation, with contiguous steps, for
// the main session (65 s ring) and a student session (4 s ring); it meets the live stream without
// a seam; every parameter is checked; /metrics names the bytes each session's history holds; a reset
// starts the history over.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, api, connect, errorOf, frameSteps, metric, sleep, TIMEOUT } from "./lib/server.js";

let server, student;
before(async () => {
  server = await startServer(["--speed", "10", "--rate-limit", "0"]);
  const made = await api(server, "POST", "/api/v1/sessions", { name: "Ada" });
  assert.equal(made.status, 201, made.text);
  student = made.json.id;
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

/** Waits until the session at `prefix` is at step `steps` (10 000 a second at 10×). */
async function ranFor(prefix, steps) {
  for (let k = 0; k < 240; ++k) {
    const step = (await api(server, "GET", `${prefix}/sim`)).json.step;
    if (step >= steps) return step;
    await sleep(500);
  }
  throw new Error(`${prefix} did not run ${steps} steps in 120 s`);
}

/** Asserts that a part's samples follow each other by exactly its decimation. */
function assertContiguous(part) {
  const steps = part.samples.map((s) => s.step);
  assert.equal(steps[0], part.from_step);
  assert.equal(steps.at(-1), part.to_step);
  for (let i = 1; i < steps.length; i++)
    assert.equal(steps[i] - steps[i - 1], part.decimation, `a gap before step ${steps[i]}`);
  for (const s of steps) assert.equal(s % part.decimation, 0);
}

/** The oldest step the ring of a session's robot still holds. */
async function ringOldest(prefix) {
  const r = await api(server, "GET", `${prefix}/history?since=0&limit=1`);
  assert.equal(r.status, 200);
  assert.ok(r.json.missed > 0, "the ring no longer holds step 0");
  return r.json.samples[0].step;
}

test("a window older than the main session's ring comes from the history: decimated, then full rate", async () => {
  await ranFor("/api/v1", 95_000);
  const r = await api(server, "GET", "/api/v1/history?window=90&decimation=10");
  assert.equal(r.status, 200, r.text);
  const { parts, from_step: from, next_step: next } = r.json;
  assert.equal(Number(r.headers.get("x-next-step")), next);
  assert.equal(next - 1 - from, 90_000, "90 s at 1 ms");
  assert.equal(parts.length, 2);
  const [coarse, fine] = parts;
  assert.equal(coarse.decimation, 100, "the coarse tier: every 100th step");
  assert.equal(fine.decimation, 10, "the fine tier at full rate, at the asked decimation");
  assertContiguous(coarse);
  assertContiguous(fine);
  assert.ok(coarse.from_step - from < 100, "the window starts with the coarse part");
  const joint = fine.from_step - coarse.to_step;
  assert.ok(joint > 0 && joint <= 100, `the coarse part ends at most one coarse step before the fine one (${joint})`);
  assert.ok(next - 1 - fine.to_step < 10, "up to the newest step");
  assert.ok(next - fine.from_step >= 60_000, "the fine part holds 60 s");
  const oldest = await ringOldest("/api/v1");
  assert.ok(from < oldest - 20_000, `the window (from ${from}) reaches 20 s past the ring's oldest step ${oldest}`);
  assert.deepEqual(Object.keys(fine.samples[0]).sort(), [...r.json.fields].sort(), "the history's fields");
  assert.ok(!r.json.fields.includes("wall_ns") && r.json.fields.includes("tool_x"));
  assert.ok(fine.samples.every((s) => s.robot === 0 && Number.isFinite(s.tool_error) && s.tool_z > 0.3));
});

test("a student session's history outlasts its 4 s ring", async () => {
  const prefix = `/api/v1/sessions/${student}`;
  await ranFor(prefix, 33_000);  // forked from the main session near step 0
  const r = await api(server, "GET", `${prefix}/history?window=30&decimation=10&fields=tool_error,theta_1`);
  assert.equal(r.status, 200, r.text);
  assert.deepEqual(r.json.fields, ["step", "tool_error", "theta_1", "robot"], "in the sample table's order");
  assert.equal(r.json.parts.length, 1, "30 s are within the fine tier");
  const [fine] = r.json.parts;
  assert.equal(fine.decimation, 10);
  assertContiguous(fine);
  assert.ok(fine.to_step - fine.from_step >= 29_980);
  const oldest = await ringOldest(prefix);
  assert.ok(fine.from_step < oldest - 10_000, `from ${fine.from_step}, the ring's oldest ${oldest}`);
  assert.equal(fine.samples[0].step, fine.from_step);
});

test("the history meets the live stream without a gap or a step twice", async () => {
  const ws = await connect(server, "?decimation=10&rate=60");
  try {
    const frame = await ws.waitFor((m) => m.type === "state" && frameSteps(m).length > 0, TIMEOUT, "a state frame");
    const live = frameSteps(frame);
    const r = await api(server, "GET", `/api/v1/history?window=5&decimation=10&until=${live[0]}`);
    const history = r.json.parts.flatMap((p) => p.samples.map((s) => s.step));
    assert.equal(history.at(-1), live[0], "the history ends at the step asked for: the frame's first");
    assert.equal(r.json.next_step, live[0] + 1);
    const steps = [...history.filter((s) => s < live[0]), ...live];
    for (let i = 1; i < steps.length; i++) assert.equal(steps[i] - steps[i - 1], 10, `at step ${steps[i]}`);
    assert.equal(steps[0], live[0] - 5000, "5 s before the stream's first step");
  } finally {
    ws.close();
  }
});

test("every window parameter is checked, naming the field and its limit", async () => {
  for (const prefix of ["/api/v1", `/api/v1/sessions/${student}`])
    for (const [query, field, words] of [
      ["window=0", "query.window", /\[0\.001, 600\]/],
      ["window=601", "query.window", /\[0\.001, 600\]/],
      ["window=soon", "query.window", /got 'soon'/],
      ["window=5&since=10", "query.since", /not both/],
      ["window=5&format=csv", "query.format", /JSON only/],
      ["window=5&fields=wall_ns", "query.fields", /does not keep "wall_ns"/],
      ["window=5&decimation=0", "query.decimation", /\[1, 100000\]/],
      ["window=5&until=x", "query.until", /whole number/],
      ["until=5", "query.until", /give window=S too/],
      ["window=5&limit=0", "query.limit", /\[1, 65536\]/],
      ["window=90&decimation=1&limit=1000", "query.limit", /more than limit = 1000/],
    ]) {
      const r = await api(server, "GET", `${prefix}/history?${query}`);
      assert.equal(r.status, 400, `${prefix} ${query}: ${r.text}`);
      const e = errorOf(r);
      assert.equal(e.field, field, query);
      assert.match(e.message, words, query);
    }
  const ghost = await api(server, "GET", "/api/v1/history?window=5&robot=7");
  assert.equal(ghost.status, 404);
  assert.equal(errorOf(ghost).field, "query.robot");
});

test("/metrics names the bytes every session's history holds, within the budget", async () => {
  const text = (await api(server, "GET", "/api/v1/metrics")).text;
  const budget = metric(text, "psplab_history_budget_bytes");
  assert.equal(budget, 16e6);
  const main = metric(text, 'psplab_history_bytes{session="main"}');
  const ada = metric(text, `psplab_history_bytes{session="${student}"}`);
  assert.equal(main, 67_010 * 56, "one robot: 61 000 fine and 6 010 coarse rows of 56 bytes");
  assert.equal(ada, main);
  assert.ok(main <= budget);
  assert.ok(metric(text, "psplab_history_polls_total") > 0);
  const same = (await api(server, "GET", `/api/v1/sessions/${student}/metrics`)).text;
  assert.equal(metric(same, `psplab_history_bytes{session="${student}"}`), ada, "every session's /metrics lists all");
});

test("a reset starts the history over with the run", async () => {
  const reset = await api(server, "POST", "/api/v1/sim/reset");
  assert.equal(reset.status, 200, reset.text);
  await sleep(600);  // a poll or two
  const r = await api(server, "GET", "/api/v1/history?window=600&decimation=100");
  assert.equal(r.status, 200, r.text);
  const steps = r.json.parts.flatMap((p) => p.samples.map((s) => s.step));
  assert.equal(r.json.from_step, 0);
  assert.equal(steps[0], 0, "from the new run's first step");
  assert.ok(steps.at(-1) < 60_000, `none of the old run's ${steps.at(-1)} steps`);
});
