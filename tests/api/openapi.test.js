// GET /api/v1/openapi.json is a valid OpenAPI 3.1 document (checked by a real validator) and
// describes exactly the endpoints the server answers.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { Validator } from "@seriousme/openapi-schema-validator";
import { startServer, api } from "./lib/server.js";

let server, doc;
before(async () => {
  server = await startServer();
  doc = (await api(server, "GET", "/api/v1/openapi.json")).json;
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

test("the document validates as OpenAPI 3.1", async () => {
  const validator = new Validator();
  const result = await validator.validate(doc);
  assert.equal(validator.version, "3.1");
  assert.ok(result.valid, JSON.stringify(result.errors, null, 2));
});

test("it describes the error object and every documented operation exists on the server", async () => {
  assert.deepEqual(doc.components.schemas.Error.properties.error.required, ["code", "message", "field"]);
  const methods = ["get", "put", "post", "patch", "delete"];
  let checked = 0;
  for (const [path, item] of Object.entries(doc.paths)) {
    const concrete = path.replace("{id}", "999");
    const allowed = methods.filter((m) => m in item);
    // a method not documented for the path is refused with 405 naming the documented ones
    const probe = methods.find((m) => !allowed.includes(m));
    const r = await api(server, probe.toUpperCase(), `/api/v1${concrete}`);
    assert.equal(r.status, 405, `${probe} ${path}`);
    for (const m of allowed) assert.match(r.headers.get("allow"), new RegExp(m.toUpperCase()), `${path} allows ${m}`);
    checked++;
  }
  assert.ok(checked >= 20, `${checked} paths`);
});

test("responses of read endpoints carry the documented required members", async () => {
  const required = (name) => doc.components.schemas[name].required;
  for (const [path, schema] of [
         ["/state", "State"], ["/sim", "Sim"], ["/healthz", "Health"], ["/events?since=0", "Events"],
         ["/history?limit=2", "History"], ["/history?window=1", "HistoryWindow"]]) {
    const r = await api(server, "GET", `/api/v1${path}`);
    assert.equal(r.status, 200, path);
    for (const key of required(schema)) assert.ok(key in r.json, `${path} has ${key}`);
  }
});
