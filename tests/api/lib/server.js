// Helpers of the API tests: start a real `psplab serve` process on a free port, talk to it with
// Node's fetch and the `ws` client, decode binary state frames (docs/protocol.md).
import { spawn, spawnSync } from "node:child_process";
import http from "node:http";
import { readFileSync, mkdtempSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import WebSocket from "ws";

/** The psplab binary: $PSPLAB_BINARY (ctest sets it) or the release build. */
export const binary =
  process.env.PSPLAB_BINARY ?? new URL("../../../build/release/server/psplab", import.meta.url).pathname;
/** The repository root (for assets/scenarios). */
export const repo = process.env.PSPLAB_SOURCE_DIR ?? new URL("../../..", import.meta.url).pathname;

/** Generous timeouts: the machine may be a loaded 2-core box. */
export const TIMEOUT = 30_000;

/**
 * Starts `psplab serve --port 0 …args` and waits for the URL it prints. Writes need the token the
 * server generates unless args name --token or --open-writes; the helper adds --open-writes then,
 * unless `defaultAccess` asks for the server's own default (a generated token).
 * Returns { url, origin, token, proc, log(): stderr so far, stop(signal) → exit code }.
 */
export async function startServer(args = [], { host = "127.0.0.1", defaultAccess = false } = {}) {
  // Every server its own store, unless the test names one (a restart on the same --data restores it).
  const data = args.includes("--data") ? [] : ["--data", mkdtempSync(join(tmpdir(), "psplab-data-"))];
  // The pages of this checkout (PSPLAB_SOURCE_DIR), not those of the tree the binary was built from.
  const web = args.includes("--web") ? [] : ["--web", join(repo, "web")];
  const access = defaultAccess || args.includes("--token") || args.includes("--open-writes") ? [] : ["--open-writes"];
  const proc = spawn(binary, ["serve", "--host", host, "--port", "0", ...data, ...web, ...access, ...args],
                     { stdio: ["ignore", "pipe", "pipe"] });
  let stderr = "";
  proc.stderr.on("data", (d) => (stderr += d));
  const exited = new Promise((resolve) => proc.on("exit", (code, signal) => resolve({ code, signal })));
  let out = "";
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no URL within ${TIMEOUT} ms; stderr:\n${stderr}`)), TIMEOUT);
    const check = () => {
      const m = out.match(/^(https?:\/\/\S+)\n/);
      const withToken = m?.[1].includes("?token=");
      const linksDone = /class link: \S+\n/.test(out) && (!withToken || /teacher's view: \S+\n/.test(out));
      if (m && linksDone && /started on \S+:\d+,/.test(stderr)) {
        clearTimeout(timer);
        resolve(m[1]);
      }
    };
    proc.stdout.on("data", (d) => {
      out += d;
      check();
    });
    proc.stderr.on("data", check);
    exited.then(({ code }) => {
      clearTimeout(timer);
      reject(new Error(`psplab serve exited with ${code}; stderr:\n${stderr}`));
    });
  });
  const parsed = new URL(url);
  // Connect through loopback whatever the listening address (0.0.0.0 included) or --public-url.
  const port = stderr.match(/started on \S+:(\d+),/)[1];
  const origin = `http://127.0.0.1:${port}`;
  const server = {
    url,
    origin,
    port: Number(port),
    /** Everything on stdout so far (the start links). */
    stdout: () => out,
    token: parsed.searchParams.get("token"),
    proc,
    exited,
    log: () => stderr,
    /** The class link the start lines print (waits for it). */
    async classLink() {
      for (let k = 0; k < 100 && !/class link: (\S+)\n/.test(out); ++k) await sleep(50);
      return out.match(/class link: (\S+)\n/)[1];
    },
    async stop(signal = "SIGTERM") {
      if (proc.exitCode === null && proc.signalCode === null) proc.kill(signal);
      const r = await withTimeout(exited, TIMEOUT, "server did not exit");
      return r.code;
    },
  };
  return server;
}

/** A student session joined with the class link, as the join page does: { id, name, token, url }. */
export async function joinClass(server, name) {
  const code = new URL(await server.classLink()).searchParams.get("class");
  const joined = await api(server, "POST", "/api/v1/sessions", { name, class: code });
  if (joined.status !== 201) throw new Error(`joining the class: ${joined.status} ${joined.text}`);
  return joined.json;
}

export function withTimeout(promise, ms, what) {
  let timer;
  return Promise.race([
    promise.finally(() => clearTimeout(timer)),
    new Promise((_, reject) => (timer = setTimeout(() => reject(new Error(`${what} (after ${ms} ms)`)), ms))),
  ]);
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** One request: returns { status, headers, text, json }. `body` objects are sent as JSON. */
export async function api(server, method, path, body, { token, headers = {}, raw } = {}) {
  const h = { ...headers };
  if (token) h.authorization = `Bearer ${token}`;
  if (method !== "GET" && method !== "HEAD") h["content-type"] ??= "application/json";  // writes must say JSON
  let payload;
  if (raw !== undefined) payload = raw;
  else if (body !== undefined) payload = JSON.stringify(body);
  const res = await fetch(server.origin + path, { method, headers: h, body: payload });
  const text = await res.text();
  let json;
  try {
    json = JSON.parse(text);
  } catch {
    json = undefined;
  }
  return { status: res.status, headers: res.headers, text, json };
}

/**
 * One request sent with node:http exactly as `options` say (method, path, headers, agent,
 * localAddress…; host and port are the server's); resolves { status, headers, text, json }.
 */
export function rawRequest(server, options, body) {
  const what = `${options.method ?? "GET"} ${options.path}`;
  return withTimeout(new Promise((resolve, reject) => {
    const req = http.request({ host: "127.0.0.1", port: server.port, ...options }, (res) => {
      let text = "";
      res.on("data", (d) => (text += d));
      res.on("end", () => {
        let json;
        try {
          json = JSON.parse(text);
        } catch {
          json = undefined;
        }
        resolve({ status: res.statusCode, headers: res.headers, text, json });
      });
    });
    req.on("error", reject);
    if (body !== undefined) req.write(body);
    req.end();
  }), TIMEOUT, what);
}

/** Expects the error shape {"error": {"code", "message", "field"}}. */
export function errorOf(res) {
  const e = res.json?.error;
  if (!e || typeof e.code !== "string" || typeof e.message !== "string" || !("field" in e))
    throw new Error(`not an error body (${res.status}): ${res.text}`);
  return e;
}

/** Decodes a binary state frame (docs/protocol.md) into { seq, robots: [{ robot, rows: [Float64Array] }] }. */
export function decodeBinaryFrame(buf, rowSize) {
  const bytes = new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
  const copy = new ArrayBuffer(bytes.length);
  new Uint8Array(copy).set(bytes);  // aligned copy
  const view = new DataView(copy);
  const magic = String.fromCharCode(...new Uint8Array(copy, 0, 4));
  if (magic !== "PSF1") throw new Error(`bad magic ${magic}`);
  const count = view.getUint32(4, true);
  const seq = view.getFloat64(8, true);
  let offset = 16;
  const robots = [];
  for (let r = 0; r < count; r++) {
    const robot = view.getUint32(offset, true);
    const n = view.getUint32(offset + 4, true);
    offset += 8;
    const rows = [];
    for (let i = 0; i < n; i++) {
      rows.push(new Float64Array(copy, offset, rowSize));
      offset += rowSize * 8;
    }
    robots.push({ robot, rows });
  }
  if (offset !== copy.byteLength) throw new Error(`frame length ${copy.byteLength}, layout says ${offset}`);
  return { seq, robots };
}

/**
 * A WebSocket client that records everything: hello, state frames (decoded), events, replies.
 * `next(pred)` waits for the next recorded message matching pred.
 */
export async function connect(server, query = "", { headers } = {}) {
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws${query}`, { headers });
  const client = {
    ws,
    hello: null,
    messages: [],
    frames: [],
    events: [],
    bytes: 0,
    closed: null,
    waiters: [],
    record(m) {
      this.messages.push(m);
      for (const w of [...this.waiters]) if (w.pred(m)) {
        this.waiters.splice(this.waiters.indexOf(w), 1);
        w.resolve(m);
      }
    },
    /** Like next(), but a message already received counts too. */
    waitFor(pred, ms = TIMEOUT, what = "message") {
      const seen = this.messages.find(pred);
      return seen ? Promise.resolve(seen) : this.next(pred, ms, what);
    },
    next(pred, ms = TIMEOUT, what = "message") {
      return withTimeout(new Promise((resolve) => this.waiters.push({ pred, resolve })), ms, `no ${what}`);
    },
    send(obj) {
      ws.send(typeof obj === "string" ? obj : JSON.stringify(obj));
    },
    /** Sends {"id", "method", "path", "body"} and waits for the reply with that id. */
    async request(method, path, body, extra = {}) {
      const id = `r${Math.random().toString(36).slice(2)}`;
      const reply = this.next(
        (m) => (m.type === "reply" || m.type === "error") && m.id === id, TIMEOUT, `reply to ${method} ${path}`);
      this.send({ id, method, path, ...(body !== undefined ? { body } : {}), ...extra });
      return reply;
    },
    close() {
      ws.close();
      return this.closedPromise;
    },
  };
  client.closedPromise = new Promise((resolve) =>
    ws.on("close", (code, reason) => {
      client.closed = { code, reason: reason.toString() };
      resolve(client.closed);
    }),
  );
  ws.on("message", (data, isBinary) => {
    client.bytes += data.length;
    if (isBinary) {
      const frame = decodeBinaryFrame(data, client.hello.sample_fields.length);
      frame.type = "state";
      frame.format = "binary";
      frame.received = Date.now();
      client.frames.push(frame);
      return client.record(frame);
    }
    const m = JSON.parse(data.toString());
    if (m.type === "hello") client.hello = m;
    if (m.type === "state") {
      m.format = "json";
      m.received = Date.now();
      client.frames.push(m);
    }
    if (m.type === "event") client.events.push(m.event);
    client.record(m);
  });
  await withTimeout(
    new Promise((resolve, reject) => {
      ws.once("error", reject);
      client.next((m) => m.type === "hello").then(resolve);
    }),
    TIMEOUT,
    "no hello",
  );
  return client;
}

/** The steps of a state frame's robot. */
export function frameSteps(frame, robot = 0) {
  const r = frame.robots.find((x) => x.robot === robot);
  return r ? r.rows.map((row) => row[0]) : [];
}

/** A scenario file in a fresh temporary folder. */
export function scenarioFile(scenario) {
  const dir = mkdtempSync(join(tmpdir(), "psplab-api-"));
  const file = join(dir, "scenario.json");
  writeFileSync(file, JSON.stringify(scenario, null, 2));
  return { dir, file };
}

/** `psplab run FILE --out DIR`; returns samples.csv as lines. */
export function runScenario(file, outDir) {
  const r = spawnSync(binary, ["run", file, "--out", outDir], { encoding: "utf8", timeout: 120_000 });
  if (r.status !== 0) throw new Error(`psplab run exited ${r.status}: ${r.stderr}`);
  return readFileSync(join(outDir, "samples.csv"), "utf8").trimEnd().split("\n");
}

/** The resident set size of a process [bytes] from /proc. */
export function rss(pid) {
  const status = readFileSync(`/proc/${pid}/status`, "utf8");
  return Number(status.match(/VmRSS:\s+(\d+) kB/)[1]) * 1024;
}

/** The value of a Prometheus sample line `name{labels} value`. */
export function metric(text, name) {
  const line = text.split("\n").find((l) => l.startsWith(name + " ") || l.startsWith(name + "{"));
  return line === undefined ? undefined : Number(line.slice(line.lastIndexOf(" ") + 1));
}
