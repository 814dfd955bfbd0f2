// Static files of --web: MIME types, caching validators, no path traversal (raw requests, since
// fetch would normalise "../"), the built-in page at / while there is no dashboard.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdtempSync, mkdirSync, writeFileSync } from "node:fs";
import { connect as tcpConnect } from "node:net";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { startServer, api, withTimeout, TIMEOUT } from "./lib/server.js";

const root = mkdtempSync(join(tmpdir(), "psplab-web-"));
const web = join(root, "web");
const files = {
  "index.html": ["<h1>dashboard</h1>", "text/html"],
  "app.js": ["export const a = 1;", "text/javascript"],
  "lib/mod.mjs": ["export {};", "text/javascript"],
  "style.css": ["body{}", "text/css"],
  "data.json": ["{}", "application/json"],
  "logo.png": ["\x89PNG", "image/png"],
  "icon.svg": ["<svg/>", "image/svg+xml"],
  "code.wasm": ["\0asm", "application/wasm"],
  "app.js.map": ["{}", "application/json"],
};
mkdirSync(join(web, "lib"), { recursive: true });
for (const [name, [content]] of Object.entries(files)) writeFileSync(join(web, name), content);
writeFileSync(join(root, "secret.txt"), "TOP SECRET");
const empty = join(root, "empty");
mkdirSync(empty);

let server;
before(async () => {
  server = await startServer(["--web", web]);
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

/** Sends one raw HTTP/1.1 request line and returns { status, text }. */
function raw(port, target) {
  return withTimeout(
    new Promise((resolve, reject) => {
      const socket = tcpConnect(port, "127.0.0.1", () =>
        socket.write(`GET ${target} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n`),
      );
      let data = "";
      socket.on("data", (d) => (data += d));
      socket.on("end", () => resolve({ status: Number(data.split(" ")[1]), text: data }));
      socket.on("error", reject);
    }),
    TIMEOUT,
    "no answer",
  );
}

test("every asset type is served with its MIME type", async () => {
  for (const [name, [content, type]] of Object.entries(files)) {
    const r = await api(server, "GET", `/${name}`);
    assert.equal(r.status, 200, name);
    assert.ok(r.headers.get("content-type").startsWith(type), `${name}: ${r.headers.get("content-type")}`);
    if (!name.endsWith(".png") && !name.endsWith(".wasm")) assert.equal(r.text, content, name);
  }
  const index = await api(server, "GET", "/");
  assert.equal(index.text, "<h1>dashboard</h1>");
});

test("ETag, Last-Modified and Cache-Control; If-None-Match gives 304", async () => {
  const r = await api(server, "GET", "/app.js");
  const etag = r.headers.get("etag");
  assert.ok(etag);
  assert.ok(r.headers.get("last-modified"));
  assert.match(r.headers.get("cache-control"), /no-cache/);
  const again = await api(server, "GET", "/app.js", undefined, { headers: { "if-none-match": etag } });
  assert.equal(again.status, 304);
  assert.equal(again.text, "");
});

test("no path traversal: ../, %2e%2e, encoded slashes, absolute paths and URLs", async () => {
  for (const target of
         ["/../secret.txt", "/lib/../../secret.txt", "/%2e%2e/secret.txt", "/lib/%2E%2E/%2e%2e/secret.txt",
          "/%2f..%2fsecret.txt", "/..%5csecret.txt"]) {
    const r = await raw(server.port, target);
    assert.equal(r.status, 400, `${target}: ${r.text.slice(0, 200)}`);
    assert.ok(!r.text.includes("TOP SECRET"), target);
  }
  for (const target of [`/${root}/secret.txt`, `//${root.slice(1)}/secret.txt`, "/etc/passwd", "/missing.js"]) {
    const r = await raw(server.port, target);
    assert.equal(r.status, 404, `${target}: ${r.text.slice(0, 200)}`);
    assert.ok(!r.text.includes("TOP SECRET"), target);
  }
  const url = await raw(server.port, "http://127.0.0.1/../secret.txt");
  assert.equal(url.status, 400);
  assert.equal((await raw(server.port, "/%zz")).status, 400);
});

test("only GET and HEAD on files; /ws needs an upgrade", async () => {
  const post = await api(server, "POST", "/index.html", {});
  assert.equal(post.status, 405);
  assert.match(post.headers.get("allow"), /GET, HEAD/);
  const ws = await api(server, "GET", "/ws");
  assert.equal(ws.status, 426);
});

test("without an index.html, / serves the built-in page with the API links and live state", async () => {
  const bare = await startServer(["--web", empty]);
  try {
    const r = await api(bare, "GET", "/");
    assert.equal(r.status, 200);
    assert.match(r.headers.get("content-type"), /text\/html/);
    assert.match(r.text, /\/api\/v1\/openapi\.json/);
    assert.match(r.text, /\/api\/v1\/state/);
  } finally {
    assert.equal(await bare.stop(), 0);
  }
});

test("the default web folder (the repository's web/) is found without --web", async () => {
  const plain = await startServer();
  try {
    const r = await api(plain, "GET", "/");
    assert.equal(r.status, 200);
    assert.match(r.headers.get("content-type"), /text\/html/);
    assert.match(plain.log(), /web \S*web\b/);
  } finally {
    assert.equal(await plain.stop(), 0);
  }
});
