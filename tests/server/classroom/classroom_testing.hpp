#pragma once
// A class without a transport for the classroom tests (and the net tests' rig on top of it): a
// small live session (the circle with DGFNC, no real-time priority, small rings) as the teacher's
// main session, started; the history recorder; a Classroom with the class code "c0de42"; and calls
// that wait for the classroom's (maybe later) answers.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "server/classroom/classroom.hpp"
#include "server/live/command_json.hpp"
#include "server/live/live_session.hpp"

namespace psplab::classroom::testing {

inline live::LiveConfig test_session_config(bool start_paused = false) {
  live::LiveConfig c;
  c.scenario = {{"duration", 1},
                {"trajectory", {{"kind", "circle"}, {"centre", {0, 0, 0.4}}, {"radius", 0.03}, {"period", 4}}},
                {"controller", {{"kind", "dgfnc"}}}};
  c.realtime_priority = false;
  c.start_paused = start_paused;
  c.sample_capacity = 1024;
  return c;
}

/// The teacher's token of every class here.
inline const std::string kTeacherToken = "teacher-token";
/// The class code of every class here.
inline const std::string kClassCode = "c0de42";

/// The command `op` with a REST body, parsed for `session` as the REST API parses it.
inline live::Command command(const live::LiveSession& session, std::string_view op,
                             const nlohmann::json& body = nlohmann::json::object()) {
  return live::parse_command(op, body, session.action_context(), "");
}

/// A session to make: `name`, from `from`, with the class code `class_code` if any.
inline NewSession new_session(std::string name, Origin from = FromSession{std::string(kMainSessionId)},
                              std::optional<std::string> class_code = std::nullopt) {
  NewSession request;
  request.name = std::move(name);
  request.from = std::move(from);
  request.class_code = std::move(class_code);
  return request;
}

/// The refusal `f` throws (Refused); a failure and an internal refusal when it throws none.
template <class F>
Refusal refusal_of(F&& f) {
  try {
    f();
  } catch (const Refused& e) {
    return e.refusal();
  }
  ADD_FAILURE() << "not refused";
  return Refused(Reason::internal, "", "not refused").refusal();
}

class ClassBench {
 public:
  /// `token`: the teacher's (none: --open-writes); at most `max_sessions` students;
  /// `removed`: the classroom's hook for a removed session; `main_config`: the main session's; at
  /// most `max_robots` robots in all.
  explicit ClassBench(std::optional<std::string> token = kTeacherToken, std::size_t max_sessions = 3,
                      std::function<void(const std::string&)> removed = {},
                      live::LiveConfig main_config = test_session_config(), std::size_t max_robots = SIZE_MAX)
      : main(std::move(main_config)),
        access(token, !token),
        room({.main = main,
              .main_history = main_history.history(),
              .recorder = recorder,
              .config = test_session_config(),
              .access = access,
              .max_sessions = max_sessions,
              .max_robots = max_robots,
              .class_code = kClassCode,
              .log =
                  [this](const std::string& line) {
                    const std::lock_guard lock(log_mutex);
                    log.push_back(line);
                  },
              .removed = std::move(removed)}) {
    main.start();
  }
  ~ClassBench() { main.stop(); }  // before anything its handlers use goes
  ClassBench(const ClassBench&) = delete;
  ClassBench& operator=(const ClassBench&) = delete;

  /// Classroom::create, waiting for its answer: what it made, or why not (thrown or handed over).
  std::variant<Created, Refusal> create(const Caller& caller, NewSession request) {
    auto answered = std::make_shared<std::promise<std::variant<Created, Refusal>>>();
    auto future = answered->get_future();
    try {
      room.create(caller, std::move(request),
                  [answered](std::variant<Created, Refusal> r) { answered->set_value(std::move(r)); });
    } catch (const Refused& e) {
      return e.refusal();
    }
    EXPECT_EQ(future.wait_for(std::chrono::seconds(10)), std::future_status::ready);
    return future.get();
  }
  /// A session `name` the teacher forks from `from`, which must be made.
  Created fork(const std::string& name, const std::string& from = "main") {
    auto made = create(Caller::teacher(), new_session(name, FromSession{from}));
    if (const auto* refusal = std::get_if<Refusal>(&made)) {
      ADD_FAILURE() << name << ": " << refusal->field << ": " << refusal->message;
      return {};
    }
    return std::get<Created>(made);
  }
  /// The caller of a session's token, as the classroom knows it.
  Caller caller_of(const Created& made) const { return room.identify(made.token); }

  /// Classroom::submit, waiting for the reply; throws what submit() throws (Refused).
  live::Reply submit(const Caller& caller, std::string_view session, live::Command c) {
    auto answered = std::make_shared<std::promise<live::Reply>>();
    auto future = answered->get_future();
    room.submit(caller, session, std::move(c), [answered](const live::Reply& r) { answered->set_value(r); });
    EXPECT_EQ(future.wait_for(std::chrono::seconds(10)), std::future_status::ready);
    return future.get();
  }
  /// submit() of the command `op` with `body`, parsed for that session.
  live::Reply submit(const Caller& caller, std::string_view session, std::string_view op,
                     const nlohmann::json& body = nlohmann::json::object()) {
    return submit(caller, session, command(*room.get(session).session, op, body));
  }

  /// The lines the classroom logged so far.
  std::vector<std::string> lines() {
    const std::lock_guard lock(log_mutex);
    return log;
  }

  live::LiveSession main;
  AccessPolicy access;
  std::mutex log_mutex;
  std::vector<std::string> log;
  live::HistoryRecorder recorder{[](const std::string&) {}};
  live::HistoryRecorder::Registration main_history = recorder.add(std::string(kMainSessionId), main);
  Classroom room;
};

}  // namespace psplab::classroom::testing
