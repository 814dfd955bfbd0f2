// GET /recording.mcap and `psplab run --out`'s run.mcap read back with @mcap/core's indexed reader
// (CRCs checked): the channels and their schemas, a robot's messages one per sample of GET /history's
// window (the same parts and decimations, named in the channel metadata), the scene at the window's
// start and once a second, the events of the window, and one sample equal to /history's (the
// server) or to samples.csv's row (psplab run); one recording is built at a time.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { McapIndexedReader } from "@mcap/core";
import { startServer, api, errorOf, scenarioFile, runScenario, repo, sleep } from "./lib/server.js";

let server;
before(async () => {
  server = await startServer(["--speed", "10", "--rate-limit", "0"]);
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

/** The file read by the indexed reader: its channels by topic and every message by topic, decoded. */
async function readMcap(bytes) {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const channels = new Map();
  for (const c of reader.channelsById.values())
    channels.set(c.topic, { ...c, schema: reader.schemasById.get(c.schemaId) });
  const messages = new Map([...channels.keys()].map((topic) => [topic, []]));
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const topic = reader.channelsById.get(m.channelId).topic;
    messages.get(topic).push({ time: Number(m.logTime) / 1e9, json: JSON.parse(new TextDecoder().decode(m.data)) });
  }
  return { reader, channels, messages };
}

async function recording(path) {
  const res = await fetch(server.origin + path);
  assert.equal(res.status, 200, path);
  assert.equal(res.headers.get("content-type"), "application/octet-stream");
  return readMcap(new Uint8Array(await res.arrayBuffer()));
}

const robotTopics = (p) => [`${p}/tf`, `${p}/joints`, `${p}/scene`];
const schemaOf = { tf: "foxglove.FrameTransforms", joints: "psplab.JointStates", scene: "foxglove.SceneUpdate" };

test("a session with a ghost: every robot's samples of the window, its scenes and events, as /history", async () => {
  assert.equal((await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "pid" } })).status, 200);
  for (let k = 0; k < 240 && (await api(server, "GET", "/api/v1/sim")).json.step < 66_000; ++k) await sleep(500);
  assert.equal((await api(server, "PATCH", "/api/v1/controller", { params: { k1: 9 } })).status, 200);
  await sleep(300);
  assert.equal((await api(server, "POST", "/api/v1/sim/pause")).status, 200);
  await sleep(1500);  // the history recorder has read the rings to the last step
  const window = 62, decimation = 20;
  const query = `window=${window}&decimation=${decimation}`;
  const { reader, channels, messages } = await recording(`/api/v1/recording.mcap?${query}`);

  const topics = [...robotTopics(""), "/psplab/sample", "/psplab/events", ...robotTopics("/ghost/1"),
    "/ghost/1/sample"];
  assert.deepEqual([...channels.keys()].sort(), topics.sort());
  for (const [topic, c] of channels) {
    assert.equal(c.messageEncoding, "json");
    assert.equal(c.schema.encoding, "jsonschema");
    const kind = topic.split("/").at(-1);
    if (schemaOf[kind]) assert.equal(c.schema.name, schemaOf[kind], topic);
  }
  assert.equal(channels.get("/psplab/events").schema.name, "foxglove.Log");
  const sampleSchema = JSON.parse(new TextDecoder().decode(channels.get("/psplab/sample").schema.data));
  assert.match(sampleSchema.properties.tau_1.description, /\[N·m\]/);

  for (const robot of [0, 1]) {
    const history = await api(server, "GET", `/api/v1/history?${query}&robot=${robot}&limit=65536`);
    assert.equal(history.status, 200, history.text);
    const { parts } = history.json;
    assert.equal(parts.length, 2, "the coarse tier, then the fine");
    const samples = parts.flatMap((p) => p.samples);
    const prefix = robot ? `/ghost/${robot}` : "";
    const sampleTopic = robot ? `${prefix}/sample` : "/psplab/sample";
    assert.equal(channels.get(`${prefix}/tf`).metadata.get("decimation"),
      parts.map((p) => `${p.decimation} from step ${p.from_step}`).join("; "));
    for (const topic of [`${prefix}/tf`, `${prefix}/joints`, sampleTopic])
      assert.equal(messages.get(topic).length, samples.length, topic);
    assert.equal(reader.statistics.channelMessageCounts.get(channels.get(`${prefix}/tf`).id), BigInt(samples.length));
    const last = messages.get(sampleTopic).at(-1).json;
    assert.deepEqual(last, samples.at(-1), "the newest sample as /history has it");
    assert.ok(Math.abs(messages.get(sampleTopic).at(-1).time - samples.at(-1).time) < 1e-9, "log time: simulated");
    const tf = messages.get(`${prefix}/tf`).at(-1).json.transforms;
    assert.deepEqual(tf.map((t) => t.child_frame_id),
      ["platform", "tool", "carriage_1", "carriage_2", "carriage_3"].map((f) => (robot ? `ghost_${robot}/${f}` : f)));

    const first = samples[0].time, end = samples.at(-1).time;
    for (const m of messages.get(`${prefix}/tf`)) assert.ok(m.time > first - 1e-9 && m.time < end + 1e-9);
    const scenes = messages.get(`${prefix}/scene`).map((m) => m.time);
    assert.ok(Math.abs(scenes[0] - first) < 1e-9, "a scene at the window's start");
    for (let i = 1; i < scenes.length; i++)
      assert.ok(scenes[i] - scenes[i - 1] > 1 - 1e-9 && scenes[i] - scenes[i - 1] < 1.1, "once a second");
    assert.ok(scenes.length >= window - 1);
    const entities = messages.get(`${prefix}/scene`)[0].json.entities.map((e) => e.id);
    assert.ok(entities.includes(robot ? "ghost_1/platform" : "platform"), entities.join());
  }
  const events = messages.get("/psplab/events");
  assert.ok(events.some((e) => e.json.name === "change_applied" && /k1/.test(e.json.message)), JSON.stringify(events));
  assert.equal((await api(server, "POST", "/api/v1/sim/resume")).status, 200);
});

test("a student session's recording is its own; two at once are built one after the other; the window is checked",
  async () => {
  const made = await api(server, "POST", "/api/v1/sessions", { name: "Ada" });
  assert.equal(made.status, 201, made.text);
  await sleep(500);
  const prefix = `/api/v1/sessions/${made.json.id}`;
  assert.equal((await api(server, "POST", `${prefix}/sim/pause`, {}, { token: made.json.token })).status, 200);
  await sleep(1500);
  const { channels, messages } = await recording(`${prefix}/recording.mcap?window=1`);
  const ghosts = (await api(server, "GET", `${prefix}/ghosts`)).json.ghosts.map((g) => g.robot);
  assert.deepEqual([...channels.keys()].filter((t) => t.endsWith("/tf")).sort(),
    ["/tf", ...ghosts.map((k) => `/ghost/${k}/tf`)].sort(), "the student session's own robots");
  const history = (await api(server, "GET", `${prefix}/history?window=1`)).json;
  assert.deepEqual(messages.get("/psplab/sample").at(-1).json, history.parts.at(-1).samples.at(-1));
  // on the server's one thread for heavy requests (server/net/heavy_work), never on the I/O thread
  const both = await Promise.all([1, 2].map(() => fetch(`${server.origin}${prefix}/recording.mcap?window=3`)));
  assert.deepEqual(both.map((r) => r.status), [200, 200], "both built, one after the other");
  await Promise.all(both.map((r) => r.arrayBuffer()));
  for (const [q, field] of [["window=0", "query.window"], ["window=601", "query.window"],
    ["window=1&decimation=0", "query.decimation"]]) {
    const r = await api(server, "GET", `/api/v1/recording.mcap?${q}`);
    assert.equal(r.status, 400, q);
    assert.equal(errorOf(r).field, field);
  }
});

test("psplab run --out writes run.mcap beside samples.csv: one message per row, the row's values", async () => {
  const scenario = JSON.parse(readFileSync(join(repo, "assets/scenarios/circle-pid.json"), "utf8"));
  scenario.duration = 1.5;
  delete scenario.output.windows;
  const { dir, file } = scenarioFile(scenario);
  const csv = runScenario(file, join(dir, "out"));
  const { channels, messages } = await readMcap(readFileSync(join(dir, "out", "run.mcap")));
  assert.equal(channels.get("/tf").metadata.get("decimation"), "10 from step 0");
  const names = csv[0].split(",");
  const rows = csv.slice(1);
  assert.equal(messages.get("/psplab/sample").length, rows.length);
  assert.equal(messages.get("/joints").length, rows.length);
  const row = Object.fromEntries(rows[77].split(",").map((v, i) => [names[i], Number(v)]));
  const sample = messages.get("/psplab/sample")[77].json;
  for (const name of names) if (name !== "wall_ns") assert.equal(sample[name], row[name], name);
  const joints = messages.get("/joints")[77].json;
  assert.deepEqual(joints.position, [row.theta_1, row.theta_2, row.theta_3]);
  assert.deepEqual(joints.effort, [row.tau_1, row.tau_2, row.tau_3]);
  assert.ok(messages.get("/scene").length >= 2);
});
