// The router without sockets: /ws goes to the main hub, ?session= to a student's, an unknown one is
// refused at the upgrade, and a class socket gets the class's state on the timer.
#include "server/net/stream_router.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <mutex>
#include <vector>

#include "tests/server/net/class_testing.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

struct RecordingSink final : StreamSink {
  std::mutex mutex;
  std::vector<std::string> texts;
  std::optional<std::uint16_t> closed;
  void send(OutboundMessage m) override {
    const std::lock_guard lock(mutex);
    if (!m.binary) texts.push_back(*m.payload);
  }
  void close(std::uint16_t code, std::string) override {
    const std::lock_guard lock(mutex);
    closed = code;
  }
  std::vector<json> messages(const std::string& type) {
    const std::lock_guard lock(mutex);
    std::vector<json> out;
    for (const std::string& t : texts)
      if (json j = json::parse(t); j.value("type", "") == type) out.push_back(j);
    return out;
  }
};

class StreamRouterTest : public ::testing::Test {
 protected:
  static HttpRequest upgrade(const std::string& target) {
    HttpRequest r;
    r.method = "GET";
    EXPECT_TRUE(parse_target(target, r.path, r.query));
    r.host = "127.0.0.1:8080";
    r.client = "127.0.0.1:9";
    return r;
  }
  std::string create(const std::string& name) {
    HttpRequest r = upgrade("/api/v1/sessions");
    r.method = "POST";
    r.body = json{{"name", name}}.dump();
    r.content_type = "application/json";
    std::promise<HttpResponse> answered;
    site_.handle(r, [&](HttpResponse x) { answered.set_value(std::move(x)); });
    return json::parse(answered.get_future().get().body)["id"];
  }

  ClassRig rig_{std::nullopt, 4};
  live::LiveSession& main_ = rig_.main;
  Site& site_ = rig_.site;
  StreamHub& hub_ = rig_.hub;
  StreamRouter router_{rig_.room};
};

TEST_F(StreamRouterTest, EachSocketJoinsItsSessionsHub) {
  const std::string id = create("Ada");
  EXPECT_FALSE(router_.check_upgrade(upgrade("/ws")));
  EXPECT_FALSE(router_.check_upgrade(upgrade("/ws?session=" + id)));
  const auto refused = router_.check_upgrade(upgrade("/ws?session=feedbeef"));
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 404);
  auto main_sink = std::make_shared<RecordingSink>(), ada_sink = std::make_shared<RecordingSink>();
  const std::uint64_t a = router_.join(main_sink, upgrade("/ws"));
  const std::uint64_t b = router_.join(ada_sink, upgrade("/ws?session=" + id));
  EXPECT_NE(a, b);
  const json main_hello = main_sink->messages("hello").at(0), ada_hello = ada_sink->messages("hello").at(0);
  EXPECT_EQ(main_hello["session"], main_.id());
  EXPECT_NE(ada_hello["session"], main_.id()) << "the student's own session";
  EXPECT_EQ(hub_.client_count(), 1u);
  EXPECT_EQ(rig_.room.get(id).attachment->clients(), 1u) << "the student's endpoint";
  router_.leave(b);
  router_.leave(a);
  EXPECT_EQ(hub_.client_count(), 0u);
  EXPECT_EQ(rig_.room.get(id).attachment->clients(), 0u);
}

TEST_F(StreamRouterTest, AFoxgloveSocketJoinsItsSessionsFoxgloveHub) {
  const std::string id = create("Ada");
  HttpRequest r = upgrade("/foxglove?session=" + id + "&class=1");  // ?class= is /ws's only
  EXPECT_EQ(router_.check_upgrade(r)->status, 400) << "no subprotocol offered";
  r.websocket_protocol = "foxglove.websocket.v1";
  EXPECT_FALSE(router_.check_upgrade(r));
  auto sink = std::make_shared<RecordingSink>();
  const std::uint64_t socket = router_.join(sink, r);
  ASSERT_FALSE(sink->texts.empty());
  const json info = json::parse(sink->texts.front());
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["sessionId"], id);
  EXPECT_EQ(rig_.room.get(id).attachment->clients(), 1u);
  EXPECT_EQ(hub_.client_count(), 0u) << "not the main session's /ws hub";
  router_.leave(socket);
  EXPECT_EQ(rig_.room.get(id).attachment->clients(), 0u);
}

TEST_F(StreamRouterTest, ARemovedSessionsSocketsAreClosedAndItsIdRefused) {
  const std::string id = create("Ada");
  auto sink = std::make_shared<RecordingSink>();
  const std::uint64_t socket = router_.join(sink, upgrade("/ws?session=" + id));
  rig_.room.remove(classroom::Caller::teacher(), id);
  EXPECT_EQ(sink->closed, std::optional<std::uint16_t>(1001));
  const auto refused = router_.check_upgrade(upgrade("/ws?session=" + id));
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 404);
  router_.receive(socket, R"({"type": "ping", "id": 1})");  // a socket of a removed session: nothing breaks
  router_.leave(socket);
  EXPECT_LE(router_.tick(), kClassPeriod);
}

TEST_F(StreamRouterTest, AClassSocketGetsEverySessionOnTheTimer) {
  create("Ada");
  create("Bob");
  auto sink = std::make_shared<RecordingSink>();
  EXPECT_FALSE(router_.check_upgrade(upgrade("/ws?class=1")));
  EXPECT_TRUE(router_.check_upgrade(upgrade("/ws?class=2")));
  const std::uint64_t id = router_.join(sink, upgrade("/ws?class=1"));
  EXPECT_LE(router_.tick(), kClassPeriod);
  auto classes = sink->messages("class");
  ASSERT_EQ(classes.size(), 1u) << "at once";
  const json& sessions = classes[0]["sessions"];
  ASSERT_EQ(sessions.size(), 3u);
  EXPECT_EQ(sessions[0]["id"], "main");
  EXPECT_EQ(sessions[0]["clients"], 0) << "a class socket is no session's";
  EXPECT_TRUE(sessions[1]["path"].is_array());
  EXPECT_EQ(classes[0]["gains_locked"], false);
  router_.tick();
  EXPECT_EQ(sink->messages("class").size(), 1u) << "not before the period";
  router_.leave(id);
}

}  // namespace
}  // namespace psplab::net
