#pragma once
// GET /history?window=S (docs/protocol.md, "History"): the last S seconds of one robot (up to its
// newest step, or to a step given), older than its sample ring if need be, from the session's
// history (live/session_history.hpp)
// and, for the steps the recorder has not read yet, the ring. The reply comes in parts, oldest
// first, each at one decimation it names: the coarse tier's rows, then the fine tier's and the
// ring's. Every part has the history's fields and precision (live/history_row.hpp).
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "server/live/live_session.hpp"
#include "server/live/session_history.hpp"
#include "server/net/http_message.hpp"

namespace psplab::net {

/// [s] the longest window: the coarse tier's span.
inline constexpr double kMaxHistoryWindow = live::kCoarseSeconds;
/// [s] the shortest window: one step at the fastest control period.
inline constexpr double kMinHistoryWindow = 1e-3;
/// Samples of one GET /history at most (?limit=), with or without a window.
inline constexpr std::size_t kMaxHistoryLimit = 1u << 16;
/// Numbers of one GET /history reply at most (samples × their fields, "step" and "robot" included):
/// about 20 MB of JSON, so that a reply's size and the memory it takes while it is written are bounded.
inline constexpr std::size_t kMaxHistoryValues = 1u << 20;

/// A window request, validated by history_response().
struct HistoryWindowRequest {
  live::RobotId robot = live::kMainRobot;  ///< a robot of the session now
  double window = 10;                      ///< [s] back from `until`, in [kMin, kMax]HistoryWindow
  /// The window's last step (a page passes its first live step); none, or past the newest: the newest.
  std::optional<std::int64_t> until;
  std::int64_t decimation = 1;      ///< every part keeps only steps divisible by it
  std::size_t limit = 10000;        ///< samples at most, over all parts
  std::vector<std::string> fields;  ///< of live::kHistoryFields (empty: all of them)
};

/// One part of a window: samples at one decimation, oldest first.
struct HistoryPart {
  std::int64_t decimation = 1;
  std::vector<StampedSample> samples;
};

/// A window's samples: its parts (the coarse tier's, then the fine tier's and the ring's; none
/// empty) from step `from` to `next_step` − 1. Throws ApiError 400 (field query.limit) when they
/// are more than the request's `limit`.
struct HistoryParts {
  std::int64_t from = 0;
  std::int64_t next_step = 0;
  std::vector<HistoryPart> parts;
};
HistoryParts history_parts(const live::LiveSession& session, const live::SessionHistory& history,
                           const HistoryWindowRequest& request);

/// The reply {"robot", "window", "from_step", "next_step", "fields", "parts": [{"decimation",
/// "from_step", "to_step", "samples"}]}. Throws ApiError 400 (field query.limit) when the window
/// holds more than `limit` samples.
nlohmann::json history_window(const live::LiveSession& session, const live::SessionHistory& history,
                              const HistoryWindowRequest& request);

/// GET /history of one session with its query: ?robot=, ?limit=, ?decimation=, ?fields=, and either
/// ?window=S[&until=STEP] (history_window(), JSON) or ?since=STEP (the ring's samples, JSON or
/// ?format=csv). Throws ApiError 400/404 naming the query parameter.
HttpResponse history_response(const live::LiveSession& session, const live::SessionHistory& history,
                              const std::map<std::string, std::string>& query);

}  // namespace psplab::net
