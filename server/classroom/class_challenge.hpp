#pragma once
// The class's challenge (docs/protocol.md, "Sessions"): one scenario every session runs from its
// start with the controller kind and gains its student chose. Each session's run is scored headless
// by the code of `psplab run` (run_scenario, its summary's "score") on a thread of its own, under
// modelled loop timing, so that the result's scenario file replays to the same score bit for bit;
// the sessions also load it live, so that the students watch their robot run it. Results are
// ranked by ranks_before() (server/batch/run_score.hpp).
#include <cstddef>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "server/live/live_session.hpp"

namespace psplab::classroom {

/// One session taking part: who, and its controller as it is when the challenge starts.
struct Contestant {
  std::string session;
  std::string name;
  live::ControllerView controller;
};

/// The scenario `challenge` with `controller`'s kind and each joint's gains (t = 0 entries ahead of
/// the challenge's own timeline) and modelled loop timing: what the contestant runs and replays.
nlohmann::json contestant_scenario(const nlohmann::json& challenge, const live::ControllerView& controller);

class ClassChallenge {
 public:
  ClassChallenge() = default;
  ~ClassChallenge();  ///< waits for a running challenge's scoring
  ClassChallenge(const ClassChallenge&) = delete;
  ClassChallenge& operator=(const ClassChallenge&) = delete;

  /// Starts scoring `challenge` (already checked to parse) for every contestant on a thread of its
  /// own; throws ApiError 409 while another challenge is being scored.
  void start(nlohmann::json challenge, std::vector<Contestant> contestants);
  /// {"state": "none" | "running" | "done", "scenario": {"name", "title", "description"} (or null),
  ///  "scored", "contestants", "results": [{"rank", "session", "name", "score", "scenario"}] best first}.
  nlohmann::json results() const;
  /// The results as CSV: rank, session, name, the score's figures, fault.
  std::string results_csv() const;
  /// Brings back a finished challenge's results() (from the store, after a restart) when none is
  /// running. Throws InputError naming the field when `stored` is not such a document.
  void restore(const nlohmann::json& stored);

 private:
  void score_all(nlohmann::json challenge, std::vector<Contestant> contestants);

  mutable std::mutex mutex_;
  std::thread worker_;
  bool running_ = false;
  nlohmann::json info_;  ///< the challenge's name, title, description (null: none yet)
  std::size_t contestants_ = 0;
  std::vector<nlohmann::json> results_;  ///< ranked
};

}  // namespace psplab::classroom
