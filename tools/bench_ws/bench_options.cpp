#include "tools/bench_ws/bench_options.hpp"

#include "server/io/cli_options.hpp"
#include "server/io/json_input.hpp"

namespace psplab {

BenchOptions parse_bench_options(std::span<const std::string> args) {
  const CliOptions o(args, {"mode", "host", "port", "clients", "rate", "duration", "warmup", "format", "server-pid",
                            "sessions", "token"});
  if (!o.positional().empty()) throw InputError(o.positional()[0], "unexpected argument");
  BenchOptions b;
  b.mode = o.get("mode").value_or(b.mode);
  if (b.mode != "ws" && b.mode != "state") throw InputError("--mode", "must be ws or state, got '" + b.mode + "'");
  b.host = o.get("host").value_or(b.host);
  b.port = std::to_string(o.integer("port", 8080, 1, 65535));
  b.sessions = static_cast<int>(o.integer("sessions", 0, 0, 200));
  if (b.sessions > 0 && b.mode != "ws") throw InputError("--sessions", "needs --mode ws");
  b.token = o.get("token").value_or("");
  // with sessions: one client each unless --clients says otherwise
  b.clients = static_cast<int>(o.integer("clients",
                                         b.sessions > 0   ? b.sessions + 1
                                         : b.mode == "ws" ? 100
                                                          : 32,
                                         1, 10000));
  b.rate = o.number("rate", b.rate, 1, 250);
  b.duration = o.number("duration", b.duration, 0.1, 3600);
  b.warmup = o.number("warmup", b.warmup, 0, 60);
  b.format = o.get("format").value_or(b.format);
  if (b.format != "binary" && b.format != "json")
    throw InputError("--format", "must be binary or json, got '" + b.format + "'");
  b.server_pid = static_cast<int>(o.integer("server-pid", 0, 0, 1 << 30));
  return b;
}

}  // namespace psplab
