// deploy/nginx/psplab.conf in front of a real server (docs/protocol.md, "Behind a proxy"): Debian's
// nginx with a throwaway openssl certificate on a loopback port, psplab with --public-url and
// --trusted-proxy 127.0.0.1. The page and /ws over https/wss; writes need the token through the
// proxy and directly; 200 sockets from 200 loopback addresses all get frames at the default rate; a
// direct client's forged X-Forwarded-For changes nothing; the printed links name the public URL.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { spawn, spawnSync } from "node:child_process";
import { mkdtempSync, readFileSync, writeFileSync, rmSync } from "node:fs";
import https from "node:https";
import { createServer, connect as tcpConnect } from "node:net";
import { tmpdir, userInfo } from "node:os";
import { join } from "node:path";
import WebSocket from "ws";
import { repo, startServer, api, rawRequest, sleep, withTimeout, TIMEOUT } from "./lib/server.js";

const NAME = "psplab.test";
const nginxBinary = ["/usr/sbin/nginx", "/usr/bin/nginx"].find((p) => spawnSync(p, ["-v"]).status === 0);
let dir, cert, nginx, nginxExited, port, server, publicUrl;

function freePort() {
  return new Promise((resolve) => {
    const s = createServer().listen(0, "127.0.0.1", () => {
      const p = s.address().port;
      s.close(() => resolve(p));
    });
  });
}

/** psplab.conf with this test's port, name, certificate and upstream; fails if a line moved. */
function nginxSite(upstreamPort) {
  let conf = readFileSync(join(repo, "deploy/nginx/psplab.conf"), "utf8");
  for (const [from, to] of [
    ["listen 443 ssl;", `listen 127.0.0.1:${port} ssl;`],
    ["server_name psplab.school.edu;", `server_name ${NAME};`],
    ["/etc/ssl/certs/psplab.school.edu.pem", join(dir, "cert.pem")],
    ["/etc/ssl/private/psplab.school.edu.key", join(dir, "key.pem")],
    ["server 127.0.0.1:8080;", `server 127.0.0.1:${upstreamPort};`],
  ]) {
    assert.ok(conf.includes(from), `psplab.conf has '${from}'`);
    conf = conf.replace(from, to);
  }
  return conf;
}

/** Everything nginx writes goes to the temporary folder; as root its workers stay root (`user`). */
function nginxMain() {
  const temp = ["client_body", "proxy", "fastcgi", "uwsgi", "scgi"]
    .map((t) => `  ${t}_temp_path ${join(dir, t)};`).join("\n");
  return `daemon off;
user ${userInfo().username};
worker_processes 1;
worker_rlimit_nofile 4096;
pid ${join(dir, "nginx.pid")};
error_log ${join(dir, "error.log")} warn;
events { worker_connections 2048; }
http {
  access_log off;
${temp}
  include ${join(dir, "psplab.conf")};
}
`;
}

/** One https request to the proxy, as a browser at the public URL sends it. */
function viaProxy(method, path, { token, localAddress } = {}) {
  const headers = { host: `${NAME}:${port}` };
  if (token) headers.authorization = `Bearer ${token}`;
  if (method !== "GET") headers["content-type"] = "application/json";
  return withTimeout(new Promise((resolve, reject) => {
    const req = https.request({ host: "127.0.0.1", port, path, method, headers, ca: cert, servername: NAME,
      localAddress, agent: false }, (res) => {
      let text = "";
      res.on("data", (d) => (text += d));
      res.on("end", () => resolve({ status: res.statusCode, headers: res.headers, text }));
    });
    req.on("error", reject);
    req.end();
  }), TIMEOUT, `${method} ${path} through nginx`);
}

/** A wss socket through the proxy from `localAddress`; resolves once the hello came, then counts frames. */
function socketViaProxy(query, localAddress) {
  const ws = new WebSocket(`wss://127.0.0.1:${port}/ws${query}`, {
    ca: cert, servername: NAME, localAddress, headers: { host: `${NAME}:${port}` }, origin: publicUrl.slice(0, -1) });
  const s = { ws, hello: null, frames: 0 };
  return withTimeout(new Promise((resolve, reject) => {
    ws.on("message", (data, binary) => {
      if (binary) return void ++s.frames;
      const m = JSON.parse(data.toString());
      if (m.type === "hello") {
        s.hello = m;
        resolve(s);
      }
    });
    ws.once("error", reject);
    ws.once("unexpected-response", (_, res) => reject(new Error(`upgrade answered ${res.statusCode}`)));
  }), TIMEOUT, `no hello through nginx from ${localAddress}`);
}

/** A plain socket straight to the server from `localAddress` with a forged X-Forwarded-For. */
function directSocket(localAddress, forged) {
  const headers = { "x-forwarded-for": forged };
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws`, { localAddress, headers });
  return withTimeout(new Promise((resolve) => {
    ws.on("message", (data, binary) => {
      if (!binary && JSON.parse(data.toString()).type === "hello") resolve({ ws, status: 101 });
    });
    ws.once("unexpected-response", (_, res) => resolve({ ws, status: res.statusCode }));
    ws.once("error", () => {});
  }), TIMEOUT, "direct socket");
}

before(async () => {
  if (!nginxBinary) return;
  dir = mkdtempSync(join(tmpdir(), "psplab-nginx-"));
  const made = spawnSync("openssl", ["req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
    "-nodes", "-days", "1", "-subj", `/CN=${NAME}`, "-addext", `subjectAltName=DNS:${NAME}`,
    "-keyout", join(dir, "key.pem"), "-out", join(dir, "cert.pem")], { encoding: "utf8" });
  assert.equal(made.status, 0, made.stderr);
  cert = readFileSync(join(dir, "cert.pem"));
  port = await freePort();
  publicUrl = `https://${NAME}:${port}/`;
  // modelled loop timing: a loaded machine's late steps do not change the robot (no fault stops the frames)
  server = await startServer(["--public-url", publicUrl, "--trusted-proxy", "127.0.0.1", "--max-clients-per-address",
    "4", "--loop-timing", "modelled"], { defaultAccess: true });
  writeFileSync(join(dir, "psplab.conf"), nginxSite(server.port));
  writeFileSync(join(dir, "nginx.conf"), nginxMain());
  let errors = "";
  nginx = spawn(nginxBinary, ["-p", dir, "-e", join(dir, "error.log"), "-c", join(dir, "nginx.conf")],
    { stdio: ["ignore", "ignore", "pipe"] });
  nginx.stderr.on("data", (d) => (errors += d));
  nginxExited = new Promise((resolve) => nginx.on("exit", resolve));
  for (let k = 0; ; ++k) {
    const up = await new Promise((resolve) => {
      const c = tcpConnect({ host: "127.0.0.1", port }, () => resolve(c.end() && true));
      c.on("error", () => resolve(false));
    });
    if (up) break;
    if (k > 200 || nginx.exitCode !== null) throw new Error(`nginx did not start: ${errors}`);
    await sleep(50);
  }
});

after(async () => {
  if (nginx && nginx.exitCode === null) nginx.kill("SIGQUIT");
  if (nginxExited) await withTimeout(nginxExited, TIMEOUT, "nginx did not stop");
  if (server) assert.equal(await server.stop(), 0);
  if (dir) rmSync(dir, { recursive: true, force: true });
});

const skip = !nginxBinary && "no nginx (scripts/install-deps.sh installs it)";

test("the printed links name the public URL and nothing else", { skip }, () => {
  const out = server.stdout();
  assert.equal(server.url, `${publicUrl}?token=${server.token}`);
  assert.match(out, new RegExp(`^class link: ${publicUrl}join\\?class=\\w+$`, "m"));
  assert.match(out, new RegExp(`^teacher's view: ${publicUrl}teacher\\?token=${server.token}$`, "m"));
  const urls = out.match(/\w+:\/\/\S+/g);
  assert.equal(urls.length, 3);
  assert.ok(urls.every((u) => u.startsWith(publicUrl)), out);
});

test("the page and /ws over https and wss; a write needs the token through the proxy and directly", { skip },
  async () => {
    const page = await viaProxy("GET", "/");
    assert.equal(page.status, 200);
    assert.match(page.text, /<html/i);
    const s = await socketViaProxy("", "127.0.0.1");
    assert.equal(s.hello.writes.token_required, true);
    s.ws.close();
    const proxied = await viaProxy("POST", "/api/v1/sim/pause", { localAddress: "127.0.0.9" });
    assert.equal(proxied.status, 401, proxied.text);
    assert.equal((await api(server, "POST", "/api/v1/sim/pause")).status, 401, "directly");
    assert.equal((await viaProxy("POST", "/api/v1/sim/pause", { token: server.token })).status, 200);
    assert.equal((await viaProxy("POST", "/api/v1/sim/resume", { token: server.token })).status, 200);
    assert.match(server.log(), /refused POST \/api\/v1\/sim\/pause from 127\.0\.0\.9: 401/, "the client, not nginx");
  });

test("200 sockets from 200 addresses through the proxy all get the default frame rate", { skip }, async () => {
  const addresses = Array.from({ length: 200 }, (_, i) => `127.0.${1 + Math.floor(i / 100)}.${1 + (i % 100)}`);
  const sockets = [];
  for (let i = 0; i < addresses.length; i += 20)  // in steps, so that the handshakes do not time out
    sockets.push(...await Promise.all(addresses.slice(i, i + 20).map((a) => socketViaProxy("?decimation=10", a))));
  try {
    assert.ok(sockets.every((s) => s.hello.subscription.rate === 60));
    // Two seconds' worth of frames (120 at 60 a second) for every socket. On a free machine that
    // takes 2 s; on the 2-core machine with four builds running it took 3 s (43 frames a second)
    // and, when the I/O thread got no CPU for a while, longer: 20 s is the bound asserted.
    const start = sockets.map((s) => s.frames);
    const began = Date.now();
    while (Date.now() - began < 20_000 && sockets.some((s, i) => s.frames - start[i] < 120)) await sleep(100);
    const seconds = (Date.now() - began) / 1000;
    const got = sockets.map((s, i) => s.frames - start[i]).sort((a, b) => a - b);
    const sim = JSON.stringify((await api(server, "GET", "/api/v1/sim")).json);
    const figures = `frames per socket after ${seconds} s: min ${got[0]}, median ${got[100]}; sim ${sim}`;
    console.log(figures);
    assert.ok(sockets.every((s) => s.ws.readyState === WebSocket.OPEN), "every socket open");
    assert.ok(got[0] >= 120, figures);
    assert.match(server.log(), /ws client \d+ joined from 127\.0\.2\.100\b/, "each socket under its own address");
  } finally {
    for (const s of sockets) s.ws.close();
  }
});

test("a direct client's forged X-Forwarded-For is ignored: it is one address", { skip }, async () => {
  const sockets = [];
  try {
    for (let i = 0; i < 4; ++i) sockets.push(await directSocket("127.0.0.2", `10.9.9.${i}`));
    assert.deepEqual(sockets.map((s) => s.status), [101, 101, 101, 101]);
    const fifth = await directSocket("127.0.0.2", "10.9.9.200");
    sockets.push(fifth);
    assert.equal(fifth.status, 503, "the per-address limit (4) counts 127.0.0.2, not the forged addresses");
    assert.doesNotMatch(server.log(), /10\.9\.9\./);
    const health = await rawRequest(server, { path: "/healthz", localAddress: "127.0.0.3", agent: false,
      headers: { "x-forwarded-for": "10.9.9.9" } });
    assert.equal(health.status, 200);
  } finally {
    for (const s of sockets) s.ws.close();
  }
});
