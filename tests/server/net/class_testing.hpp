#pragma once
// A server's class side without sockets for the net unit tests: the main session (started), its
// routes, site and hub, and the directory of student sessions attached to the site.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <future>
#include <optional>
#include <string>

#include "server/net/session_directory.hpp"
#include "server/net/site.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {

struct ClassRig {
  /// `token`: the teacher's (none: writes open on loopback); at most `max_sessions` students;
  /// `removed`: the directory's hook for a removed session.
  ClassRig(std::optional<std::string> token, std::size_t max_sessions,
           std::function<void(const std::string&)> removed = {})
      : access(std::move(token), false, true),
        directory({main, api, hub, recorder, test_session_config(), access, origins, limiter, metrics,
                   std::chrono::steady_clock::now(), quiet, max_sessions, "c0de42", std::move(removed)}) {
    main.start();
    directory.set_site(site);
    site.attach(directory);
  }

  /// One request through the site, waiting for its (maybe later) answer.
  HttpResponse call(const std::string& method, const std::string& target, const nlohmann::json& body = nullptr,
                    const std::string& token = "teacher-token") {
    HttpRequest r;
    r.method = method;
    EXPECT_TRUE(parse_target(target, r.path, r.query));
    if (!body.is_null()) r.body = body.dump();
    r.content_type = "application/json";
    r.host = "127.0.0.1:8080";
    if (!token.empty()) r.authorization = "Bearer " + token;
    r.client = r.client_key = "127.0.0.1";
    auto answered = std::make_shared<std::promise<HttpResponse>>();
    auto future = answered->get_future();
    site.handle(r, [answered](HttpResponse x) { answered->set_value(std::move(x)); });
    EXPECT_EQ(future.wait_for(std::chrono::seconds(10)), std::future_status::ready) << method << " " << target;
    return future.get();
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
