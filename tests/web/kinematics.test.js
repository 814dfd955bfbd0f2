// The page's closed-form forward kinematics (web/src/model/kinematics.js) against the server:
// from the motor angles of real state rows, the tool tip it computes equals the tool tip the
// engine reports in the same rows, for the robot description of the hello.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, connect, frameSteps } from "../api/lib/server.js";
import { geometry, actuatorPositions, forwardKinematics } from "../../web/src/model/kinematics.js";
import { sampleLayout } from "../../web/src/model/fields.js";

let server;
before(async () => {
  server = await startServer();
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

test("FK of the streamed motor angles gives the streamed tool tip", async () => {
  const c = await connect(server, "?decimation=10");
  await c.next((m) => m.type === "state" && frameSteps(m).length > 0);
  await new Promise((r) => setTimeout(r, 1500));
  const L = sampleLayout(c.hello.sample_fields);
  const g = geometry(c.hello.robot);
  const rows = c.frames.flatMap((f) => f.robots.filter((r) => r.robot === 0).flatMap((r) => r.rows));
  assert.ok(rows.length > 50, `${rows.length} rows`);
  let worst = 0;
  for (const row of rows) {
    const pose = forwardKinematics(g, actuatorPositions(g, L.theta.map((i) => row[i])));
    for (let k = 0; k < 3; k++) worst = Math.max(worst, Math.abs(pose.tool[k] - row[L.tool[k]]));
    for (const s of pose.slides) assert.ok(s >= c.hello.robot.slide_min && s <= c.hello.robot.arm_length, `slide ${s}`);
  }
  assert.ok(worst < 1e-9, `largest tool-tip difference ${worst} m`);
  await c.close();
});
