// One sample record, one table (docs/protocol.md "Sample fields"): the hello's sample_fields name
// the columns of state frames (binary and JSON), of GET /history?format=csv and of `psplab run`'s
// samples.csv, in that order, and the members of every sample of GET /history and GET /state.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { join } from "node:path";
import { readFileSync } from "node:fs";
import { startServer, api, connect, scenarioFile, runScenario, repo, sleep } from "./lib/server.js";

let server, fields;
before(async () => {
  server = await startServer(["--rate-limit", "0"]);
  const c = await connect(server);
  fields = c.hello.sample_fields;
  await c.close();
  await sleep(300);  // some samples in the ring
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

/** GET `path` as text lines (CSV). */
async function csvLines(path) {
  const r = await api(server, "GET", path);
  assert.equal(r.status, 200, r.text);
  assert.match(r.headers.get("content-type"), /text\/csv/);
  return r.text.trimEnd().split("\n");
}

test("the hello names every field once, today's frame names among them", () => {
  assert.equal(new Set(fields).size, fields.length);
  for (const name of ["step", "time", "tool_x", "tool_error", "theta_ref_1", "rules_3", "wall_ns", "robot"])
    assert.ok(fields.includes(name), name);
});

test("GET /history?format=csv: the header is the hello's names comma-joined, every line one number each", async () => {
  const lines = await csvLines("/api/v1/history?since=0&limit=20&format=csv");
  assert.equal(lines[0], fields.join(","));
  assert.equal(lines.length, 21);
  for (const line of lines.slice(1)) {
    const cells = line.split(",");
    assert.equal(cells.length, fields.length, line);
    assert.ok(cells.every((c) => Number.isFinite(Number(c))), line);
  }
});

test("GET /history JSON: a sample's members are exactly the hello's names, with the CSV's numbers", async () => {
  const since = (await api(server, "GET", "/api/v1/state")).json.step - 50;
  const query = `since=${since}&limit=5`;
  const samples = (await api(server, "GET", `/api/v1/history?${query}`)).json.samples;
  const lines = await csvLines(`/api/v1/history?${query}&format=csv`);
  assert.equal(samples.length, 5);
  assert.equal(lines.length, 6);
  samples.forEach((sample, i) => {
    assert.deepEqual(Object.keys(sample).sort(), [...fields].sort());
    const cells = lines[i + 1].split(",").map(Number);
    for (const [k, name] of fields.entries()) assert.equal(sample[name], cells[k], `${name} of step ${sample.step}`);
  });
  const state = (await api(server, "GET", "/api/v1/state")).json;
  assert.deepEqual(Object.keys(state.robots[0].sample).sort(), [...fields].sort(), "GET /state's sample too");
});

test("state frames, binary and JSON: one number per name, robot and step where the hello says", async () => {
  const [robot, step] = [fields.indexOf("robot"), fields.indexOf("step")];
  for (const format of ["binary", "json"]) {
    const c = await connect(server, `?format=${format}&rate=20`);
    assert.deepEqual(c.hello.sample_fields, fields);
    await c.next((m) => m.type === "state" && m.robots.some((r) => r.rows.length > 0));
    await c.close();
    const rows = c.frames.flatMap((f) => f.robots.flatMap((r) => r.rows.map((row) => [r.robot, Array.from(row)])));
    assert.ok(rows.length > 0, format);
    for (const [id, row] of rows) {
      assert.equal(row.length, fields.length, format);
      assert.equal(row[robot], id, `${format}: a row names its robot`);
      assert.ok(Number.isInteger(row[step]), format);
    }
  }
});

test("psplab run's samples.csv has the hello's names as its header", () => {
  const s = JSON.parse(readFileSync(join(repo, "assets/scenarios/circle-dgfnc.json"), "utf8"));
  s.duration = 0.05;
  s.output = { decimation: 5 };  // no report windows beyond the short run
  const { dir, file } = scenarioFile(s);
  const lines = runScenario(file, join(dir, "run"));
  assert.equal(lines[0], fields.join(","));
  assert.ok(lines.length > 1);
  assert.ok(lines.slice(1).every((l) => l.split(",").length === fields.length));
});
