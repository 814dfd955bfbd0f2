#pragma once
// What `psplab serve --data DIR` brings back from its store at start: the main session and every
// student session at their last checkpoint, the class code, the gains lock and the last challenge's
// results. A file that is there but cannot be read back is an error naming it (and the session and
// field), never a silent fresh start.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "server/live/session_checkpoint.hpp"
#include "server/store/store.hpp"

namespace psplab {

/// One stored session read back.
struct StoredSession {
  store::SessionRecord record;  ///< its row (the checkpoint's text included)
  live::RestoredStart start;    ///< its robots, paused, speed, step
};

/// The class as the store holds it.
struct StoredClass {
  std::optional<StoredSession> main;      ///< the main session, if it was ever checkpointed
  std::vector<StoredSession> students;    ///< by serial
  std::optional<std::string> class_code;  ///< the class link's code
  bool gains_locked = false;
  std::optional<nlohmann::json> challenge;  ///< the last finished challenge's results document
};

/// Reads everything back onto `model` (the robot the server runs). Throws InputError("--data", …)
/// naming the file, the session and the field of anything that does not read back.
StoredClass read_stored_class(store::Store& store, const std::shared_ptr<const RobotModel>& model);

}  // namespace psplab
