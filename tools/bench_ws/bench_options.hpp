#pragma once
// The command line of `psplab bench-ws` (docs/load.md).
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace psplab {

/// What the command line asks for.
struct BenchOptions {
  std::string mode = "ws";  ///< "ws" or "state"
  std::string host = "127.0.0.1";
  std::string port = "8080";
  int clients = 100;              ///< WebSocket clients or HTTP connections
  double rate = 60;               ///< state frames per second asked by each client [Hz]
  double duration = 10;           ///< measured window [s]
  double warmup = 1;              ///< time between the last client's hello and the window [s]
  std::string format = "binary";  ///< state frame encoding asked for
  int server_pid = 0;             ///< 0: no CPU figure
  /// ws mode: student sessions to create first (POST /api/v1/sessions) and remove after; the clients
  /// go to the main session and these in turn (client k to session k mod (sessions + 1)).
  int sessions = 0;
  std::string token;  ///< the teacher's token for creating them ("" on an open server)
  /// --bind-from A.B.C.D/N: client k connects from the (k+1)-th address of that IPv4 block, so that
  /// each is a student of its own address (loopback blocks such as 127.0.0.0/16 need no set-up).
  struct AddressBlock {
    std::uint32_t first = 0;  ///< the block's first address, host byte order
    std::uint32_t size = 0;   ///< addresses in the block (2^(32−N))
  };
  std::optional<AddressBlock> bind_from;
};

/// The block of "A.B.C.D/N" (N in [8, 30]; host bits of A.B.C.D are ignored); throws InputError
/// naming `option` otherwise.
BenchOptions::AddressBlock parse_address_block(const std::string& text, const std::string& option);

/// Reads the options after "bench-ws"; throws InputError naming a bad one.
BenchOptions parse_bench_options(std::span<const std::string> args);

}  // namespace psplab
