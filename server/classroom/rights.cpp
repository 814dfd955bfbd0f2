#include "server/classroom/rights.hpp"

#include <algorithm>
#include <type_traits>

#include "engine/overloaded.hpp"

namespace psplab::classroom {

Act act_of(const live::Command& command) {
  return std::visit(
      Overloaded{
          [](const live::ApplyActions& apply) {
            return std::any_of(apply.actions.begin(), apply.actions.end(), is_controller_action)
                       ? Act::change_controller
                       : Act::write;
          },
          [](const live::LoadScenario&) { return Act::change_controller; },  // a scenario carries a controller
          [](const live::GetController&) { return Act::read; },
          [](const live::GetRules&) { return Act::read; },
          [](const live::ExportSnapshot&) { return Act::read; },
          [](const live::ExportScenario&) { return Act::read; },
          [](const auto&) { return Act::write; },
      },
      command);
}

std::optional<Refusal> decide(const Caller& caller, Act act, std::string_view session, const ClassSwitches& switches,
                              std::string_view what) {
  if (act == Act::read) return std::nullopt;
  switch (caller.kind) {
    case Caller::Kind::teacher: return std::nullopt;
    case Caller::Kind::student: {
      const std::string whose = "this is the token of the student session '" + caller.session + "'";
      if (act == Act::teach)
        return Refusal{Reason::forbidden, "authorization",
                       whose + ": " + std::string(what) + " needs the teacher's (the server's) token"};
      if (session != caller.session)
        return Refusal{Reason::forbidden, "authorization", whose + ": it writes that session only"};
      if (act == Act::change_controller && switches.gains_locked)
        return Refusal{Reason::gains_locked, "authorization",
                       "the teacher locked the students' gains for now: no controller change (a gain, a preset, a "
                       "kind, rules or a scenario) until they are unlocked"};
      return std::nullopt;
    }
    case Caller::Kind::anonymous:
      if (switches.writes_open) return std::nullopt;
      return Refusal{Reason::unauthorized, "authorization",
                     act == Act::teach ? "this needs 'Authorization: Bearer <the teacher's token>'"
                                       : "writes on this server need 'Authorization: Bearer <token>'"};
    case Caller::Kind::unknown_token:
      if (switches.writes_open) return std::nullopt;
      return Refusal{Reason::forbidden, "authorization",
                     act == Act::teach ? "the bearer token is not the teacher's (the server's)"
                                       : "the bearer token is not valid for this server"};
  }
  return Refusal{Reason::internal, "", "unknown caller"};
}

void require(const Caller& caller, Act act, std::string_view session, const ClassSwitches& switches,
             std::string_view what) {
  if (auto refusal = decide(caller, act, session, switches, what)) throw Refused(std::move(*refusal));
}

}  // namespace psplab::classroom
