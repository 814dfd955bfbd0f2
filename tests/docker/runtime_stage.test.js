// The Docker image without a Docker engine: scripts/stage-runtime.sh copies the runtime stage's
// files into a temporary folder, which is then run the way the Dockerfile's CMD runs it (port 0
// instead of 8080, the staged web/), as the unprivileged user `nobody` when the test runs as root
// (CI) — and the page, its npm modules, /api/v1/healthz and a state frame are fetched from it.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, chmodSync, readdirSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { repo, api, connect, withTimeout, TIMEOUT } from "../api/lib/server.js";

const stage = mkdtempSync(join(tmpdir(), "psplab-stage-"));
const data = mkdtempSync(join(tmpdir(), "psplab-data-"));  // the image's /data volume
const asRoot = process.getuid() === 0;
let proc, server, exited;

/** The Dockerfile's ENTRYPOINT + CMD, as arrays. */
function dockerCommand() {
  const text = readFileSync(join(repo, "Dockerfile"), "utf8");
  const read = (key) => JSON.parse(text.match(new RegExp(`^${key} (\\[.*\\])$`, "m"))[1]);
  return [...read("ENTRYPOINT"), ...read("CMD")];
}

/** The Dockerfile's build stage RUN line. */
function buildCommand() {
  return readFileSync(join(repo, "Dockerfile"), "utf8").match(/^FROM debian:bookworm AS build$[\s\S]*?^RUN (.*)$/m)[1];
}

before(async () => {
  chmodSync(stage, 0o755);
  chmodSync(data, 0o777);
  // The image's build stage, as the image runs it: the binary only (after test.sh's full build this
  // only checks that it is current), then the staging.
  assert.equal(buildCommand(), "bash scripts/build.sh --app-only && bash scripts/stage-runtime.sh /stage");
  execFileSync("bash", [join(repo, "scripts/build.sh"), "--app-only"], { stdio: "inherit" });
  execFileSync("bash", [join(repo, "scripts/stage-runtime.sh"), stage], { stdio: "inherit" });
  const [entry, ...args] = dockerCommand();
  assert.equal(entry, "/opt/psplab/bin/psplab");
  assert.deepEqual(args.slice(-2), ["--data", "/data"], "the store in the /data volume");
  const staged = args.map((a) => (a === "8080" ? "0" : a === "/data" ? data : a.replace("/opt/psplab", stage)));
  const binary = join(stage, "bin/psplab");
  const command = asRoot ? ["setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups", binary, ...staged] :
                           [binary, ...staged];
  proc = spawn(command[0], command.slice(1), { cwd: stage, stdio: ["ignore", "pipe", "pipe"] });
  let stderr = "";
  proc.stderr.on("data", (d) => (stderr += d));
  exited = new Promise((resolve) => proc.on("exit", (code) => resolve(code)));
  const url = await withTimeout(new Promise((resolve, reject) => {
    let out = "";
    proc.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/(http:\/\/\S+)\n/);
      if (m) resolve(m[1]);
    });
    exited.then((code) => reject(new Error(`the staged psplab exited with ${code}: ${stderr}`)));
  }), TIMEOUT, "no URL from the staged psplab");
  const parsed = new URL(url);
  server = {
    url,
    port: Number(parsed.port),
    origin: `http://127.0.0.1:${parsed.port}`,
    token: parsed.searchParams.get("token")
  };
});

after(async () => {
  if (proc && proc.exitCode === null) proc.kill("SIGTERM");
  if (exited) assert.equal(await withTimeout(exited, TIMEOUT, "the staged psplab did not stop"), 0);
  rmSync(stage, { recursive: true, force: true });
  rmSync(data, { recursive: true, force: true });
});

test("the stage holds exactly the binary, web/ with its npm files, and assets/", () => {
  assert.deepEqual(readdirSync(stage).sort(), ["assets", "bin", "web"]);
  assert.deepEqual(readdirSync(join(stage, "bin")), ["psplab"]);
  assert.deepEqual(
    readdirSync(join(stage, "web")).sort(),
    ["index.html", "node_modules", "package-lock.json", "package.json", "src", "style.css"]);
  assert.deepEqual(
    readdirSync(join(stage, "web/node_modules")).filter((n) => !n.startsWith(".")).sort(), ["three", "uplot"]);
  assert.ok(readdirSync(join(stage, "assets/scenarios")).includes("circle-dgfnc.json"));
});

/** Packages a bare debian:bookworm has that the binary may link against. */
const BASE_PACKAGES = ["libc6", "libstdc++6", "libgcc-s1"];

/** The `packages=(…)` of scripts/install-runtime.sh with everything they depend on. */
function runtimePackages() {
  const text = readFileSync(join(repo, "scripts/install-runtime.sh"), "utf8");
  const listed = text.match(/^packages=\(([^)]*)\)/m)[1].trim().split(/\s+/);
  const depends = execFileSync(
    "apt-cache",
    [
      "depends", "--recurse", "--no-recommends", "--no-suggests", "--no-conflicts", "--no-breaks", "--no-replaces",
      "--no-enhances", "--no-pre-depends", ...listed
    ],
    { encoding: "utf8" });
  return new Set([...listed, ...depends.split("\n").filter((l) => /^\w/.test(l)).map((l) => l.trim())]);
}

test("every shared library the binary links comes with the base image or install-runtime.sh", () => {
  const allowed = new Set([...BASE_PACKAGES, ...runtimePackages()]);
  const ldd = execFileSync("ldd", [join(stage, "bin/psplab")], { encoding: "utf8" });
  const libraries = [...ldd.matchAll(/=> (\/\S+)/g)].map((m) => m[1]);
  assert.ok(libraries.length > 0, ldd);
  for (const library of libraries) {
    const owner = packageOwning(library);
    assert.ok(allowed.has(owner), `${library} is in ${owner}, which the runtime stage does not install`);
  }
});

/** The Debian package that ships `file` (dpkg knows it under /lib or /usr/lib: usr-merge). */
function packageOwning(file) {
  const real = execFileSync("realpath", [file], { encoding: "utf8" }).trim();
  const candidates = [file, real, real.replace(/^\/usr\/lib\//, "/lib/"), real.replace(/^\/lib\//, "/usr/lib/")];
  for (const path of candidates) {
    try {
      return execFileSync("dpkg", ["-S", path], { encoding: "utf8", stdio: ["ignore", "pipe", "ignore"] })
        .split(":")[0];
    } catch {
      // not under this name
    }
  }
  assert.fail(`no Debian package ships ${file}`);
}

test("it runs unprivileged, on 0.0.0.0, and prints the token URL", () => {
  if (asRoot) {
    const uid = readFileSync(`/proc/${proc.pid}/status`, "utf8").match(/^Uid:\s+(\d+)/m)[1];
    assert.notEqual(uid, "0", "not root");
  }
  assert.match(server.url, /^http:\/\/0\.0\.0\.0:\d+\/\?token=\S+$/);
});

test("the page, its npm modules, /api/v1/healthz and a state frame", async () => {
  const page = await api(server, "GET", "/");
  assert.equal(page.status, 200);
  assert.match(page.text, /<script type="importmap">/);
  for (const path
         of ["/node_modules/three/build/three.module.js", "/node_modules/uplot/dist/uPlot.esm.js", "/src/main.js"]) {
    const r = await api(server, "GET", path);
    assert.equal(r.status, 200, path);
    assert.match(r.headers.get("content-type"), /^text\/javascript/, path);
  }
  const health = await api(server, "GET", "/api/v1/healthz");
  assert.equal(health.status, 200);
  assert.equal(health.json.status, "ok");
  const c = await connect(server);
  const frame = await c.waitFor((m) => m.type === "state" && m.robots.length > 0, TIMEOUT, "a state frame");
  assert.ok(frame.robots[0].rows.length > 0);
  await c.close();
  assert.equal((await api(server, "POST", "/api/v1/sim/pause")).status, 401, "writes need the token");
  assert.equal((await api(server, "POST", "/api/v1/sim/pause", undefined, { token: server.token })).status, 200);
});

test("the Demos menu's scenarios come from the staged assets", async () => {
  const demos = (await api(server, "GET", "/api/v1/demos")).json.demos;
  assert.ok(demos.some((d) => d.name === "push"), JSON.stringify(demos));
  const push = await api(server, "GET", "/api/v1/demos/push");
  assert.deepEqual(push.json, JSON.parse(readFileSync(join(stage, "assets/scenarios/push.json"), "utf8")));
});
