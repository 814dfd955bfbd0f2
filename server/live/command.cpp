#include "server/live/command.hpp"

#include <array>

namespace psplab::live {

std::string_view command_name(const Command& command) {
  constexpr std::array<std::string_view, std::variant_size_v<Command>> kNames = {
      "apply",           "pause",           "resume",        "step",           "reset",
      "speed",           "add_ghost",       "remove_ghost",  "get_controller", "get_rules",
      "export_snapshot", "export_scenario", "load_scenario", "fork",           "take_anchor"};
  return kNames[command.index()];
}

Reply refusal(ErrorCode code, std::string field, std::string message) {
  Reply r;
  r.ok = false;
  r.error = {code, std::move(field), std::move(message)};
  return r;
}

}  // namespace psplab::live
