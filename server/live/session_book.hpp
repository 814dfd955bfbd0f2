#pragma once
// The worker's books of one live session: what the clients read of it (the SessionView: trajectory,
// disturbances, scenario, robots), the export record, and every reply body and change description,
// all written on the worker thread from what the simulation thread left in fixed storage
// (PendingCommand's snapshot, ids and numbers). So the simulation thread builds no JSON, copies no
// list and describes nothing: a change costs it the same whatever the session's length.
#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/live/loop_snapshot.hpp"
#include "server/live/outbox.hpp"
#include "server/live/scenario_start.hpp"
#include "server/live/session_export.hpp"

namespace psplab::live {

/// Ended or removed disturbances GET /disturbances still lists (the newest ones).
inline constexpr std::size_t kEndedDisturbancesKept = 64;

class SessionBook {
 public:
  /// Starts from `start`'s trajectory and scenario (before the loop swaps its robots out), the
  /// loop's first snapshot and the main robot's warm-start sets; exports are named `export_name`.
  SessionBook(const ScenarioStart& start, const LoopSnapshot& first, const std::array<RuleSet, 3>& warm_start,
              std::string export_name);

  /// Writes what `item` needs: for a command its descriptions, reply body and (when it changed
  /// what a view shows) its view; for a fault event the view that names the fault.
  void take(OutItem& item);
  /// The latest view.
  const std::shared_ptr<const SessionView>& view() const { return view_; }

 private:
  void take_command(PendingCommand& p);
  void take_actions(PendingCommand& p, const ApplyActions& a);
  /// Follows the disturbance changes of `a` applied at simulated time `now` [s].
  void follow_disturbances(const PendingCommand& p, const ApplyActions& a, double now);
  /// Keeps the held disturbances and the newest kEndedDisturbancesKept others.
  void trim_disturbances(double now);
  void clear_disturbances();
  /// A new view from `snapshot` and the books.
  void publish(const LoopSnapshot& snapshot);
  /// The export baseline of the main robot in `snapshot` with its warm-start sets `rules`.
  nlohmann::json baseline(const LoopSnapshot& snapshot, const std::array<RuleSet, 3>& rules) const;

  std::string export_name_;
  ScenarioInfo info_;
  std::shared_ptr<const nlohmann::json> trajectory_;                         ///< shared by the views while unchanged
  std::vector<DisturbanceView> disturbances_;                                ///< by id
  std::shared_ptr<const std::vector<DisturbanceView>> shared_disturbances_;  ///< null: changed since the last view
  double control_period_ = 1e-3;
  std::uint64_t version_ = 0;
  std::shared_ptr<const SessionView> view_;
  SessionRecord record_;
};

}  // namespace psplab::live
