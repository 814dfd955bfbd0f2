// Each session's endpoint without sockets: a student's socket commands become that session's own
// REST routes, its hub's token rule, its watchers counted and let go, and the classroom's Attach
// publishing each student session's events to its own hub.
#include "server/net/session_endpoint.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tests/server/net/class_testing.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;

/// Records what a hub sends and whether it was closed.
struct Sink final : StreamSink {
  void send(OutboundMessage m) override {
    const std::lock_guard lock(mutex);
    if (!m.binary) texts.push_back(json::parse(*m.payload));
  }
  void close(std::uint16_t code, std::string reason) override {
    const std::lock_guard lock(mutex);
    closed.emplace_back(code, std::move(reason));
  }
  /// The messages of `type` sent so far, waiting up to a second for at least `count` of them.
  std::vector<json> of(const std::string& type, std::size_t count = 0) {
    std::vector<json> out;
    for (int k = 0; k < 100; ++k) {
      out.clear();
      {
        const std::lock_guard lock(mutex);
        for (const json& t : texts)
          if (t.value("type", "") == type) out.push_back(t);
      }
      if (out.size() >= count) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return out;
  }
  std::mutex mutex;
  std::vector<json> texts;
  std::vector<std::pair<std::uint16_t, std::string>> closed;
};

/// Answers every request with its path and authorization.
struct PathEcho final : HttpHandler {
  void handle(HttpRequest r, std::function<void(HttpResponse)> done) override {
    done(json_response(200, {{"path", r.path}, {"authorization", r.authorization}}));
  }
};

HttpRequest upgrade(const std::string& target) { return request("GET", target, "", ""); }

/// A socket command through the hub of `endpoint` from a socket with `token`; its reply.
json command(SessionEndpoint& endpoint, const std::string& method, const std::string& path,
             const std::string& token = {}, const json& body = nullptr) {
  auto sink = std::make_shared<Sink>();
  const std::uint64_t id = endpoint.hub().join(sink, upgrade(token.empty() ? "/ws" : "/ws?token=" + token));
  json message = {{"id", 7}, {"method", method}, {"path", path}};
  if (!body.is_null()) message["body"] = body;
  endpoint.hub().receive(id, message.dump());
  const std::vector<json> replies = sink->of("reply", 1);
  endpoint.hub().leave(id);
  return replies.empty() ? json() : replies.front();
}

/// Endpoints whose socket commands go to a handler that echoes their path.
class SessionEndpointTest : public ::testing::Test {
 protected:
  classroom::testing::ClassBench bench_;
  PathEcho echo_;
  OriginPolicy origins_{{"127.0.0.1"}, {}};
  NetMetrics metrics_;
  EndpointContext context_{bench_.room, bench_.access, origins_, echo_, metrics_, [](const std::string&) {}};
};

TEST_F(SessionEndpointTest, AStudentsSocketCommandsAreItsSessionsOwnRoutes) {
  SessionEndpoint student(context_, "ab12cd34", bench_.main);
  const auto path = [&](const std::string& p) { return command(student, "POST", p)["body"]["path"]; };
  EXPECT_EQ(path("/api/v1/sim/pause"), "/api/v1/sessions/ab12cd34/sim/pause");
  EXPECT_EQ(path("/api/v1//sim/./pause/"), "/api/v1/sessions/ab12cd34/sim/pause") << "normalised first";
  EXPECT_EQ(path("/api/v1"), "/api/v1/sessions/ab12cd34");
  EXPECT_EQ(path("/api/v1/x/../sessions/ef56ab78/sim/pause"), "/api/v1/sessions/ab12cd34/sessions/ef56ab78/sim/pause")
      << "no other session's route";
  EXPECT_EQ(path("/api/v1/%2e%2e/v1/state"), "/api/v1/sessions/ab12cd34/state");
  EXPECT_EQ(path("/api/v2/state"), "/api/v2/state") << "not the API's: left for the site to refuse";
}

TEST_F(SessionEndpointTest, TheMainSessionsSocketCommandsKeepTheirPath) {
  SessionEndpoint main(context_, "main", bench_.main);
  EXPECT_EQ(command(main, "POST", "/api/v1/sim/pause")["body"]["path"], "/api/v1/sim/pause");
  EXPECT_EQ(command(main, "GET", "/api/v1//state/")["body"]["path"], "/api/v1/state");
  const json carried = command(main, "POST", "/api/v1/sim/pause", "teacher-token");
  EXPECT_EQ(carried["body"]["authorization"], "Bearer teacher-token") << "the socket's token";
}

TEST_F(SessionEndpointTest, ItsHubCountsItsWatchersAndCloseLetsThemGo) {
  SessionEndpoint endpoint(context_, "ab12cd34", bench_.main);
  EXPECT_EQ(endpoint.clients(), 0u);
  auto a = std::make_shared<Sink>(), b = std::make_shared<Sink>();
  const std::uint64_t ia = endpoint.hub().join(a, upgrade("/ws"));
  endpoint.hub().join(b, upgrade("/ws"));
  EXPECT_EQ(endpoint.clients(), 2u);
  endpoint.hub().leave(ia);
  EXPECT_EQ(endpoint.clients(), 1u);
  endpoint.close("the session was removed");
  EXPECT_TRUE(a->closed.empty()) << "gone before";
  ASSERT_EQ(b->closed.size(), 1u);
  EXPECT_EQ(b->closed[0].first, 1001);
  EXPECT_EQ(b->closed[0].second, "the session was removed");
}

TEST_F(SessionEndpointTest, TheTeachersTokenAndTheSessionsOwnStudentsWriteIt) {
  const classroom::Created ada = bench_.fork("Ada"), bob = bench_.fork("Bob");
  const HubAccess rule = hub_access(context_, ada.id);
  EXPECT_TRUE(rule.token_required);
  EXPECT_EQ(rule.check("teacher-token"), "");
  EXPECT_EQ(rule.check(ada.token), "");
  EXPECT_EQ(rule.check(bob.token), "invalid") << "another student's";
  EXPECT_EQ(rule.check("not-a-token"), "invalid");
  EXPECT_EQ(rule.check(""), "missing");
  EXPECT_EQ(hub_access(context_, "main").check(ada.token), "invalid") << "a student's is not the main session's";
  EXPECT_EQ(hub_access(context_, "main").check("teacher-token"), "");
  SessionEndpoint endpoint(context_, ada.id, *bench_.room.get(ada.id).session);
  auto sink = std::make_shared<Sink>();
  endpoint.hub().join(sink, upgrade("/ws?token=" + ada.token));
  EXPECT_EQ(sink->of("hello", 1).at(0)["writes"], json::parse(R"({"token_required": true, "authorized": true})"));
  EXPECT_EQ(endpoint.hub().check_upgrade(upgrade("/ws?token=" + bob.token))->status, 403);
}

TEST(SessionEndpointOpen, AnyTokenWritesWhileWritesAreOpen) {
  classroom::testing::ClassBench bench(std::nullopt);
  PathEcho echo;
  OriginPolicy origins({"127.0.0.1"}, {});
  NetMetrics metrics;
  const EndpointContext context{bench.room, bench.access, origins, echo, metrics, [](const std::string&) {}};
  const HubAccess rule = hub_access(context, "ab12cd34");
  EXPECT_FALSE(rule.token_required);
  for (const char* token : {"", "anything", "teacher-token"}) EXPECT_EQ(rule.check(token), "") << token;
}

TEST(SessionEndpointAttach, EachStudentSessionsEventsAndCommandsAreItsOwn) {
  ClassRig rig(std::string(kTeacherToken), 3);
  const HttpResponse made = rig.call("POST", "/api/v1/sessions", {{"name", "Ada"}});
  ASSERT_EQ(made.status, 201) << made.body;
  const std::string id = json::parse(made.body)["id"], token = json::parse(made.body)["token"];
  auto* endpoint = dynamic_cast<SessionEndpoint*>(rig.room.get(id).attachment);
  ASSERT_NE(endpoint, nullptr);
  auto sink = std::make_shared<Sink>();
  const std::uint64_t socket = endpoint->hub().join(sink, upgrade("/ws?token=" + token));
  EXPECT_EQ(sink->of("hello", 1).at(0)["session"], rig.room.get(id).session->id());

  endpoint->hub().receive(socket, R"({"id": 1, "method": "POST", "path": "/api/v1/sim/pause"})");
  const std::vector<json> replies = sink->of("reply", 1);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0]["status"], 200) << replies[0];
  EXPECT_TRUE(rig.room.get(id).session->state().paused) << "the student's session";
  EXPECT_FALSE(rig.main.state().paused) << "not the teacher's";
  EXPECT_FALSE(sink->of("event", 1).empty()) << "its session's events on its hub";

  endpoint->hub().receive(socket, R"({"id": 2, "method": "PATCH", "path": "/api/v1/sessions", "body":
                                      {"gains_locked": true}})");
  const std::vector<json> refused = sink->of("reply", 2);
  ASSERT_EQ(refused.size(), 2u);
  EXPECT_EQ(refused[1]["status"], 404) << "the class's routes are not a session's: " << refused[1];
  EXPECT_FALSE(rig.room.locked());
  endpoint->hub().leave(socket);
}

}  // namespace
}  // namespace psplab::net
