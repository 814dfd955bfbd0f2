#pragma once
// A server's class side without sockets for the net unit tests: the main session (started), its
// routes, site and hub, and the directory of student sessions attached to the site.
#include <chrono>
#include <optional>
#include <string>

#include "server/net/session_directory.hpp"
#include "server/net/site.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {

struct ClassRig {
  /// `token`: the teacher's (none: writes open on loopback); at most `max_sessions` students.
  ClassRig(std::optional<std::string> token, std::size_t max_sessions)
      : access(std::move(token), false, true),
        directory({main, api, hub, recorder, test_session_config(), access, origins, limiter, metrics,
                   std::chrono::steady_clock::now(), quiet, max_sessions, "c0de42"}) {
    main.start();
    directory.set_site(site);
    site.attach(directory);
  }

  static void quiet(const std::string&) {}
  live::LiveSession main{test_session_config()};
  AccessPolicy access;
  OriginPolicy origins{{"127.0.0.1"}, {}};
  RateLimiter limiter{0, 1};
  NetMetrics metrics;
  live::HistoryRecorder recorder{quiet};
  live::HistoryRecorder::Registration main_history = recorder.add("main", main);
  ApiRoutes api{{main, main_history.history(), recorder, access, limiter, metrics, std::chrono::steady_clock::now()}};
  Site site{api, StaticFiles({}), origins, quiet};
  StreamHub hub{main, access, origins, site, metrics, quiet};
  SessionDirectory directory;
};

}  // namespace psplab::net
