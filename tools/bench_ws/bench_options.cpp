#include "tools/bench_ws/bench_options.hpp"

#include <arpa/inet.h>

#include "server/io/cli_options.hpp"
#include "server/io/json_input.hpp"

namespace psplab {

BenchOptions::AddressBlock parse_address_block(const std::string& text, const std::string& option) {
  const auto slash = text.find('/');
  const auto refuse = [&] {
    return InputError(option, "must be an IPv4 block A.B.C.D/N with N in [8, 30], got '" + text + "'");
  };
  if (slash == std::string::npos) throw refuse();
  in_addr address{};
  if (::inet_pton(AF_INET, text.substr(0, slash).c_str(), &address) != 1) throw refuse();
  const std::string bits_text = text.substr(slash + 1);
  if (bits_text.empty() || bits_text.size() > 2 || bits_text.find_first_not_of("0123456789") != std::string::npos)
    throw refuse();
  const int bits = std::stoi(bits_text);
  if (bits < 8 || bits > 30) throw refuse();
  const std::uint32_t mask = ~(0xffffffffu >> bits);
  return {ntohl(address.s_addr) & mask, 1u << (32 - bits)};
}

BenchOptions parse_bench_options(std::span<const std::string> args) {
  const CliOptions o(args, {"mode", "host", "port", "clients", "rate", "duration", "warmup", "format", "server-pid",
                            "sessions", "token", "bind-from"});
  if (!o.positional().empty()) throw InputError(o.positional()[0], "unexpected argument");
  BenchOptions b;
  b.mode = o.get("mode").value_or(b.mode);
  if (b.mode != "ws" && b.mode != "state") throw InputError("--mode", "must be ws or state, got '" + b.mode + "'");
  b.host = o.get("host").value_or(b.host);
  b.port = std::to_string(o.integer("port", 8080, 1, 65535));
  b.sessions = static_cast<int>(o.integer("sessions", 0, 0, 1000));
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
  if (const auto block = o.get("bind-from")) {
    b.bind_from = parse_address_block(*block, "--bind-from");
    // the block's first address is its network address: client k takes first + 1 + k
    if (b.bind_from->size < static_cast<std::uint32_t>(b.clients) + 1)
      throw InputError("--bind-from", "holds " + std::to_string(b.bind_from->size - 1) +
                                          " client addresses, fewer than --clients " + std::to_string(b.clients));
  }
  return b;
}

}  // namespace psplab
