#pragma once
// A server's class side without sockets for the net unit tests, wired as psplab serve wires it
// (server/cli/serve.cpp): the classroom tests' class (the main session, started, and the
// classroom), one router with the session and class routes, the site on it, and each session's
// endpoint (its socket hub, whose commands come back through the site).
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "server/net/class_routes.hpp"
#include "server/net/session_endpoint.hpp"
#include "server/net/session_routes.hpp"
#include "server/net/site.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {

struct ClassRig {
  /// `token`: the teacher's (none: writes open on loopback); at most `max_sessions` students;
  /// `removed`: the classroom's hook for a removed session.
  ClassRig(std::optional<std::string> token, std::size_t max_sessions,
           std::function<void(const std::string&)> removed = {})
      : bench(std::move(token), max_sessions, std::move(removed)) {
    add_session_routes(router, routes);
    add_class_routes(router, room);
    room.set_attach(attach_endpoints(endpoints), main_endpoint);
  }
  ~ClassRig() {  // no session's handler runs once the parts below it go
    bench.main.stop();
    for (const classroom::Member& m : room.members()) m.session->stop();
  }
  ClassRig(const ClassRig&) = delete;
  ClassRig& operator=(const ClassRig&) = delete;

  /// One request through the site, waiting for its (maybe later) answer.
  HttpResponse call(const std::string& method, const std::string& target, const nlohmann::json& body = nullptr,
                    const std::string& token = kTeacherToken) {
    return answer(site, request(method, target, body.is_null() ? "" : body.dump(), token));
  }

  static void quiet(const std::string&) {}
  classroom::testing::ClassBench bench;
  live::LiveSession& main = bench.main;
  live::HistoryRecorder& recorder = bench.recorder;
  classroom::Classroom& room = bench.room;
  OriginPolicy origins{{"127.0.0.1"}, {}};
  RateLimiter limiter{0, 1};
  NetMetrics metrics;
  Router router{room, limiter};
  SessionRoutesContext routes{room, recorder, metrics, std::chrono::steady_clock::now()};
  Site site{router, StaticFiles({}), origins, quiet};
  EndpointContext endpoints{room, bench.access, origins, site, metrics, quiet};
  std::shared_ptr<SessionEndpoint> main_endpoint =
      std::make_shared<SessionEndpoint>(endpoints, std::string(classroom::kMainSessionId), main);
  StreamHub& hub = main_endpoint->hub();
};

}  // namespace psplab::net
