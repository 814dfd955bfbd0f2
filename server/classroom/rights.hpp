#pragma once
// Who may do what in a class (docs/protocol.md, "Access" and "Sessions"), decided once, on typed
// calls: a caller (the teacher, the student of one session, someone without a token, or a token
// the class does not know) and an act (read, write a session, change a session's controller,
// branch a session, teach). The rule is a pure function of those and the class's switches (writes
// open, gains locked), so it is tested without a server. A command's act comes from its type
// (act_of), never from the path or the socket message that carried it.
#include <optional>
#include <string>
#include <string_view>

#include "server/classroom/refusal.hpp"
#include "server/live/command.hpp"

namespace psplab::classroom {

/// The main session's id in /api/v1/sessions and ?session=.
inline constexpr std::string_view kMainSessionId = "main";

/// Who calls, from the token it presents (Classroom::identify).
struct Caller {
  enum class Kind {
    teacher,        ///< the server's token
    student,        ///< a student session's token: `session` is that session
    anonymous,      ///< no token
    unknown_token,  ///< a token that is neither
  };
  Kind kind = Kind::anonymous;
  std::string session;  ///< the student's own session (Kind::student only)

  static Caller teacher() { return {Kind::teacher, {}}; }
  static Caller student(std::string session) { return {Kind::student, std::move(session)}; }
  static Caller anonymous() { return {Kind::anonymous, {}}; }
  static Caller unknown() { return {Kind::unknown_token, {}}; }
};

/// What a call asks to do.
enum class Act {
  read,               ///< look: open to everyone
  write,              ///< change a session (pause, a push, a trajectory, a ghost, …)
  change_controller,  ///< change a session's controller: a gain, a preset, a kind, rules, a scenario
  branch,             ///< make a new session from a session's past
  teach,              ///< the class's own business: sessions, the lock, the challenge, the library
};

/// The class's switches the rule reads.
struct ClassSwitches {
  bool writes_open = false;   ///< the server needs no token (--open-writes)
  bool gains_locked = false;  ///< the teacher locked the students' controllers
};

/// The act of a live command: Act::read for the commands that only read (rules, snapshots, the
/// export), Act::change_controller for every command that changes a controller (an action list
/// with a controller, controller_param or rules action, a scenario load), Act::write otherwise.
Act act_of(const live::Command& command);

/// Nothing when `caller` may do `act` on session `session` ("" for the class as a whole); otherwise
/// the refusal. `what` names a teacher's act in the refusal ("changing the library").
std::optional<Refusal> decide(const Caller& caller, Act act, std::string_view session, const ClassSwitches& switches,
                              std::string_view what = "creating and removing sessions");

/// decide() that throws the refusal.
void require(const Caller& caller, Act act, std::string_view session, const ClassSwitches& switches,
             std::string_view what = "creating and removing sessions");

}  // namespace psplab::classroom
