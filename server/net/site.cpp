#include "server/net/site.hpp"

#include <nlohmann/json.hpp>
#include <utility>

#include "server/net/api_error.hpp"

namespace psplab::net {

void Site::handle(HttpRequest request, std::function<void(HttpResponse)> done) {
  auto logged = [this, done = std::move(done), what = request.method + " " + request.path, client = request.client,
                 cors = origins_.cors_headers(request)](HttpResponse r) {
    if (r.status >= 400) log_refusal(what, client, r);
    r.headers.insert(r.headers.end(), cors.begin(), cors.end());
    done(std::move(r));
  };
  if (auto refusal = origins_.check(request)) return logged(std::move(*refusal));
  // The REST paths are normalised once, before any matching (the static files refuse '..' themselves).
  std::string normal = normalise_path(request.path);
  // The probes' and Prometheus' default paths answer at the root too, as their /api/v1 twins.
  if (normal == "/healthz" || normal == "/metrics") normal = std::string(kApiPrefix) + normal;
  const bool api = normal == kApiPrefix || normal.starts_with(std::string(kApiPrefix) + "/");
  if (api) request.path = std::move(normal);
  const std::string_view path = request.path;
  if (request.method == "OPTIONS") {
    const std::string allow = api ? api_.allowed(path) : "GET, HEAD";
    if (allow.empty()) return logged(error_response(404, "not_found", "no such endpoint: " + request.path, "path"));
    return logged(origins_.options(request, allow));
  }
  if (api) return api_.handle(request, std::move(logged));
  if (path == "/ws" || path == "/foxglove")
    return logged(error_response(426, "upgrade_required", request.path + " is a WebSocket endpoint", "path"));
  logged(serve_file(request));
}

void Site::log_refusal(const std::string& what, const std::string& client, const HttpResponse& r) {
  const auto now = std::chrono::steady_clock::now();
  std::size_t left_out = 0;
  {
    const std::lock_guard lock(log_mutex_);
    if (logged_.size() > 1000)  // many paths: forget the quiet ones
      std::erase_if(logged_, [&](const auto& e) { return now - e.second.last > std::chrono::seconds(1); });
    Logged& l = logged_[std::to_string(r.status) + " " + what];
    if (now - l.last < std::chrono::seconds(1)) {
      ++l.left_out;
      return;
    }
    left_out = std::exchange(l.left_out, 0);
    l.last = now;
  }
  log_("refused " + what + " from " + client + ": " + std::to_string(r.status) + " " + r.error_message +
       (left_out > 0 ? " (and " + std::to_string(left_out) + " more like it in the last second)" : ""));
}

HttpResponse Site::serve_file(const HttpRequest& request) const {
  if (request.method != "GET" && request.method != "HEAD") {
    HttpResponse r =
        error_response(405, "method_not_allowed", request.method + " is not allowed on static files", "method");
    r.headers.emplace_back("Allow", "GET, HEAD");
    return r;
  }
  if (auto file = files_.serve(request)) return std::move(*file);
  if (request.path == "/" || request.path == "/index.html") {
    HttpResponse r;
    r.content_type = "text/html; charset=utf-8";
    r.headers.emplace_back("Cache-Control", "no-cache");
    r.body = fallback_index_page();
    r.head_only = request.method == "HEAD";
    return r;
  }
  return error_response(404, "not_found", "no such file: " + request.path, "path");
}

std::string_view fallback_index_page() {
  return R"html(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>psplab</title>
<style>
body{font:15px/1.5 system-ui,sans-serif;max-width:46em;margin:2em auto;padding:0 1em}
pre{background:#f4f4f4;padding:1em}
</style>
</head>
<body>
<h1>psplab</h1>
<p>A live simulation of a 3-PSP parallel robot under the DGFNC controller. The dashboard is not
installed in this server's web folder yet; the API is:</p>
<ul>
<li><a href="/api/v1/openapi.json">/api/v1/openapi.json</a> — the REST API (OpenAPI 3.1)</li>
<li><a href="/api/v1/state">/api/v1/state</a>, <a href="/api/v1/config">/api/v1/config</a>,
<a href="/api/v1/metrics">/api/v1/metrics</a>, <a href="/api/v1/schema">/api/v1/schema</a></li>
<li><code>ws://…/ws</code> — the WebSocket stream (docs/protocol.md)</li>
</ul>
<h2>Live state</h2>
<pre id="state">connecting…</pre>
<script>
const out = document.getElementById("state");
async function poll() {
  try {
    const s = await (await fetch("/api/v1/state")).json();
    const run = s.paused ? "paused" : "running";
    const lines = [`step ${s.step}   t = ${s.time.toFixed(3)} s   ${run}   speed ${s.speed}`];
    for (const r of s.robots) {
      const x = r.sample;
      if (!x) continue;
      const tool = [x.tool_x, x.tool_y, x.tool_z].map((c) => (c * 1e3).toFixed(3)).join(", ");
      const rules = [x.rules_1, x.rules_2, x.rules_3].join("/");
      const error = (x.tool_error * 1e3).toFixed(4);
      const fault = r.faulted ? "   FAULT" : "";
      lines.push(`robot ${r.robot}: tool [${tool}] mm   error ${error} mm   rules ${rules}${fault}`);
    }
    out.textContent = lines.join("\n");
  } catch (e) {
    out.textContent = "no answer from the server: " + e;
  }
  setTimeout(poll, 250);
}
poll();
</script>
</body>
</html>
)html";
}

}  // namespace psplab::net
