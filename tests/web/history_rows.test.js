// The page's history fill without a browser: a real GET /history?window= reply as rows of the
// hello's layout (web/src/model/history_rows.js), prepended to live rows by the sample store
// (web/src/model/sample_store.js) without a gap or a step twice.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { api, connect, frameSteps, sleep, startServer } from "../api/lib/server.js";
import { historyRows } from "../../web/src/model/history_rows.js";
import { sampleLayout } from "../../web/src/model/fields.js";
import { SampleStore } from "../../web/src/model/sample_store.js";

let server;
before(async () => {
  server = await startServer(["--speed", "5"]);
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

test("history rows go before the live ones, in the hello's columns", async () => {
  const c = await connect(server, "?decimation=10");
  const layout = sampleLayout(c.hello.sample_fields);
  await sleep(1500);
  const frame = await c.next((m) => m.type === "state" && frameSteps(m).length > 0);
  c.close();
  const live = frame.robots.find((r) => r.robot === 0).rows;
  const first = live[0][layout.step];
  const reply = (await api(server, "GET", `/api/v1/history?window=3&decimation=10&until=${first}`)).json;
  const { rows, count } = historyRows(reply, layout);
  assert.equal(count, reply.parts.reduce((n, p) => n + p.samples.length, 0));
  assert.ok(Number.isNaN(rows[layout.wall_ns]), "a column the history does not keep is NaN");
  assert.equal(rows[layout.error], reply.parts[0].samples[0].tool_error);
  assert.equal(rows[layout.theta[2]], reply.parts[0].samples[0].theta_3);

  const store = new SampleStore(layout, 1000);
  const flat = new Float64Array(live.length * layout.size);
  live.forEach((row, i) => flat.set(row, i * layout.size));
  store.add(0, flat, live.length);
  store.prepend(0, rows, count);
  const r = store.robots.get(0);
  const steps = Array.from({ length: r.length }, (_, i) => r.value(i, layout.step));
  assert.equal(steps[0], first - 3000, "3 s before the first live row");
  for (let i = 1; i < steps.length; i++) assert.equal(steps[i] - steps[i - 1], 10, `at step ${steps[i]}`);
  assert.equal(r.value(r.length - 1, layout.wall_ns), live.at(-1)[layout.wall_ns], "the live rows as they came");

  const small = new SampleStore(layout, 50);
  small.add(0, flat, live.length);
  small.prepend(0, rows, count);
  const s = small.robots.get(0);
  assert.equal(s.length, 50, "full: the oldest history rows go");
  assert.equal(s.value(s.length - 1, layout.step), live.at(-1)[layout.step], "the newest live row stays");
});
