#pragma once
// `psplab serve`: the live simulation behind the HTTP/WebSocket server (server/net/).
#include <ostream>
#include <span>
#include <string>

namespace psplab {

/// Usage lines of `psplab serve` for the CLI's help.
extern const char* const kServeUsage;

/// Runs the server until SIGINT/SIGTERM; returns the exit code (0 after a signal).
int cmd_serve(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace psplab
