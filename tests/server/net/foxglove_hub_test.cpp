#include "server/net/foxglove_hub.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "server/classroom/access.hpp"
#include "server/net/api_error.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;

/// Keeps every message the hub sends to one client, text ones parsed.
struct Inbox final : StreamSink {
  std::mutex mutex;
  std::vector<json> texts;
  std::vector<OutboundMessage> binaries;
  void send(OutboundMessage m) override {
    const std::lock_guard lock(mutex);
    if (m.binary)
      binaries.push_back(std::move(m));
    else
      texts.push_back(json::parse(*m.payload));
  }
  void close(std::uint16_t, std::string) override {}
  /// The text messages with op `op`.
  std::vector<json> ops(const std::string& op) {
    const std::lock_guard lock(mutex);
    std::vector<json> out;
    for (const json& t : texts)
      if (t["op"] == op) out.push_back(t);
    return out;
  }
  std::size_t binary_count(std::uint8_t opcode) {
    const std::lock_guard lock(mutex);
    return static_cast<std::size_t>(std::count_if(binaries.begin(), binaries.end(), [&](const OutboundMessage& m) {
      return static_cast<std::uint8_t>((*m.payload)[0]) == opcode;
    }));
  }
};

/// Refuses every change with 403 gains_locked, keeping the request.
struct LockedSite final : HttpHandler {
  std::vector<HttpRequest> seen;
  void handle(HttpRequest r, std::function<void(HttpResponse)> done) override {
    seen.push_back(r);
    done(error_response(403, "gains_locked", "the teacher has locked the gains", "params"));
  }
};

class FoxgloveHubTest : public ::testing::Test {
 protected:
  void SetUp() override { session_.start(); }
  void TearDown() override { session_.stop(); }

  HttpRequest upgrade(const std::string& target, const std::string& protocols = "foxglove.websocket.v1") {
    HttpRequest r = request("GET", target, "", "");
    r.websocket_protocol = protocols;
    return r;
  }
  /// Ticks for `ms` milliseconds of wall time.
  void run_for(int ms) {
    for (const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
         std::chrono::steady_clock::now() < end;)
      std::this_thread::sleep_for(hub_.tick());
  }

  live::LiveSession session_{test_session_config(false)};
  classroom::AccessPolicy access_{std::string("secret-token"), false};
  LockedSite site_;
  OriginPolicy origins_{{"127.0.0.1", "localhost"}, {}};
  FoxgloveHub hub_{"main",   session_, {true, [this](std::string_view token) { return access_.check_token(token); }},
                   origins_, site_,    [](const std::string&) {}};
};

TEST_F(FoxgloveHubTest, RefusesUpgradesWithoutTheSubprotocolOrWithABadToken) {
  EXPECT_FALSE(hub_.check_upgrade(upgrade("/foxglove")));
  EXPECT_FALSE(hub_.check_upgrade(upgrade("/foxglove", "x, foxglove.sdk.v1")));
  EXPECT_EQ(hub_.check_upgrade(upgrade("/foxglove", "x"))->status, 400);
  EXPECT_EQ(hub_.check_upgrade(upgrade("/foxglove?token=bad"))->status, 403);
}

TEST_F(FoxgloveHubTest, AdvertisesAndSendsASubscriptionAtMostSixtyTimesASecond) {
  auto inbox = std::make_shared<Inbox>();
  const std::uint64_t id = hub_.join(inbox, upgrade("/foxglove"));
  ASSERT_EQ(inbox->ops("serverInfo").size(), 1u);
  run_for(100);  // a robot without a step yet is advertised at its first one
  std::map<std::string, std::uint32_t> channels;
  for (const json& a : inbox->ops("advertise"))
    for (const json& c : a["channels"]) channels[c["topic"]] = c["id"];
  for (const char* topic : {"/tf", "/joints", "/scene", "/psplab/sample", "/psplab/events"})
    EXPECT_TRUE(channels.contains(topic)) << topic;
  EXPECT_EQ(inbox->binary_count(foxglove::kMessageDataOp), 0u);  // nothing unasked
  hub_.receive(id, json{{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", channels["/tf"]}}}}}.dump());
  run_for(1000);
  const std::size_t tf = inbox->binary_count(foxglove::kMessageDataOp);
  EXPECT_GE(tf, 30u);
  EXPECT_LE(tf, 61u);
  EXPECT_GE(inbox->binary_count(foxglove::kTimeOp), 30u);
  const std::string& last = *inbox->binaries.back().payload;
  EXPECT_TRUE(last[0] == foxglove::kMessageDataOp || last[0] == foxglove::kTimeOp);
  hub_.receive(id, R"({"op":"subscribe","subscriptions":[{"id":8,"channelId":999}]})");
  EXPECT_EQ(inbox->ops("status").size(), 1u);
  hub_.leave(id);
}

TEST_F(FoxgloveHubTest, SetParametersGoesToTheSiteWithTheTokenAndAnswersARefusal) {
  auto inbox = std::make_shared<Inbox>();
  const std::uint64_t id = hub_.join(inbox, upgrade("/foxglove?token=secret-token"));
  hub_.receive(id, R"({"op":"setParameters","id":"s","parameters":[{"name":"controller.joint2.k1","value":9}]})");
  ASSERT_EQ(site_.seen.size(), 1u);
  EXPECT_EQ(site_.seen[0].method, "PATCH");
  EXPECT_EQ(site_.seen[0].path, "/api/v1/controller");
  EXPECT_EQ(json::parse(site_.seen[0].body), json({{"joint", 1}, {"params", {{"k1", 9}}}}));
  EXPECT_EQ(site_.seen[0].authorization, "Bearer secret-token");
  const auto status = inbox->ops("status");
  ASSERT_EQ(status.size(), 1u);
  EXPECT_NE(status[0]["message"].get<std::string>().find("403 gains_locked"), std::string::npos);
  const auto values = inbox->ops("parameterValues");
  ASSERT_EQ(values.size(), 1u);
  EXPECT_EQ(values[0]["id"], "s");
  EXPECT_EQ(values[0]["parameters"][0]["name"], "controller.joint2.k1");
  EXPECT_NE(values[0]["parameters"][0]["value"], 9);  // unchanged
  hub_.receive(id, "not json");
  EXPECT_EQ(inbox->ops("status").size(), 2u);
}

}  // namespace
}  // namespace psplab::net
