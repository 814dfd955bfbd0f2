#pragma once
// A session's full state and its scenario export at one step, taken through its command queue: a
// Fork command (the loop copies its robots at a step boundary, nothing more) and then an
// ExportScenario command. What the store keeps of a session — the keeper's checkpoints and the
// library's saved sessions — is taken this way; nothing in the real-time step waits for it.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "server/live/live_session.hpp"
#include "server/live/scenario_start.hpp"

namespace psplab::classroom {

/// What capture_session() took.
struct SessionCapture {
  std::shared_ptr<live::ScenarioStart> forked;  ///< the robots the Fork copied (main first)
  live::SessionState state;                     ///< the session's state, step and time those of the Fork
  nlohmann::json export_scenario;               ///< its scenario export up to that step
  /// live::session_checkpoint() of it: serialise off the session's threads (the store's writer does).
  /// Throws CheckpointError for a robot JSON cannot hold.
  nlohmann::json checkpoint() const;
};

/// Called once with the capture, or with null and why not ("the session is busy or stopped", or
/// the command's refusal).
using CaptureDone = std::function<void(std::shared_ptr<SessionCapture> capture, const std::string& why_not)>;

/// Submits the Fork and, from its reply, the export; `done` runs on the session's worker, or here
/// when the session refuses the first command at once (then this returns false). The handlers hold
/// no reference to the session: one that stops meanwhile refuses the export, and `done` gets null.
bool capture_session(live::LiveSession& session, CaptureDone done);

}  // namespace psplab::classroom
