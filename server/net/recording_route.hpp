#pragma once
// GET /recording.mcap?window=S (docs/protocol.md, "Recordings"): the last S seconds of a session's
// history, every robot of it, as an MCAP file (io/recording_mcap.hpp), with the session's events of
// those seconds; each robot's channels name the decimation of each part of its window.
#include <cstdint>
#include <map>
#include <string>

#include "server/classroom/classroom.hpp"
#include "server/live/live_session.hpp"
#include "server/live/session_history.hpp"
#include "server/net/http_message.hpp"
#include "server/net/router.hpp"

namespace psplab::net {

/// [s] a recording's window unless ?window= says.
inline constexpr double kRecordingDefaultWindow = 60;
/// Samples of all robots one recording holds at most (≈ 2.5 KB of JSON each, built in memory).
inline constexpr std::size_t kMaxRecordingSamples = 1u << 17;

/// What a recording asks: ?window=S in [1 ms, 600 s], ?decimation=N (every part keeps the steps
/// divisible by it, as GET /history's).
struct RecordingRequest {
  double window = kRecordingDefaultWindow;  ///< [s]
  std::int64_t decimation = 1;
};
/// The query checked; throws ApiError 400 naming the parameter.
RecordingRequest recording_request(const std::map<std::string, std::string>& query);

/// foxglove.Log's level of an event (/psplab/events): faults are errors (4), disturbances and hard
/// stops warnings (3), the rest information (2).
int log_level(live::EventKind kind);

/// The recording of `session` (seconds of CPU for a long window at full rate). Throws ApiError 400
/// naming query.window when the robots' samples are more than kMaxRecordingSamples.
HttpResponse recording_response(const live::LiveSession& session, const live::SessionHistory& history,
                                const RecordingRequest& request);

}  // namespace psplab::net
