#include "server/net/stream_hub.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "server/classroom/access.hpp"
#include "server/io/json_input.hpp"
#include "server/net/api_error.hpp"
#include "tests/server/net/session_testing.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;

/// Records what the hub sends.
struct FakeSink final : StreamSink {
  std::mutex mutex;
  std::vector<OutboundMessage> sent;
  void send(OutboundMessage m) override {
    const std::lock_guard lock(mutex);
    sent.push_back(std::move(m));
  }
  void close(std::uint16_t, std::string) override {}
  std::vector<OutboundMessage> of(OutboundMessage::Kind kind) {
    const std::lock_guard lock(mutex);
    std::vector<OutboundMessage> out;
    for (const auto& m : sent)
      if (m.kind == kind) out.push_back(m);
    return out;
  }
};

/// Answers every socket command with 200 and the path.
struct EchoHandler final : HttpHandler {
  void handle(HttpRequest r, std::function<void(HttpResponse)> done) override {
    HttpResponse response;
    response.body = json{{"path", r.path}, {"authorization", r.authorization}}.dump();
    done(std::move(response));
  }
};

class StreamHubTest : public ::testing::Test {
 protected:
  void SetUp() override {
    session_.set_event_handler([this](const live::Event& e) { hub_.publish(e); });
    session_.start();
  }
  void TearDown() override { session_.stop(); }

  HttpRequest upgrade(const std::string& target) {
    HttpRequest r;
    r.method = "GET";
    EXPECT_TRUE(parse_target(target, r.path, r.query));
    r.client = "127.0.0.1:2";
    return r;
  }
  /// Lets every group's frame fall due, then ticks.
  void tick_all() {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    hub_.tick();
  }

  live::LiveSession session_{test_session_config(true)};
  classroom::AccessPolicy access_{std::string("secret-token"), false};
  EchoHandler echo_;
  NetMetrics metrics_;
  OriginPolicy origins_{{"127.0.0.1", "localhost"}, {}};
  StreamHub hub_{session_, {true, [this](std::string_view token) { return access_.check_token(token); }},
                 origins_, echo_,
                 metrics_, [](const std::string&) {}};
};

TEST(Subscription, ParsesAndRefuses) {
  const Subscription s = parse_subscription(std::map<std::string, std::string>{{"rate", "120"}, {"format", "json"}});
  EXPECT_EQ(s.rate, 120);
  EXPECT_EQ(s.decimation, 1);
  EXPECT_EQ(s.format, FrameFormat::json_text);
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"rate", "0"}, {"rate", "251"}, {"rate", "6x"}, {"decimation", "0"}, {"format", "xml"}}) {
    try {
      parse_subscription(std::map<std::string, std::string>{{key, value}});
      ADD_FAILURE() << key << "=" << value;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "query." + key);
    }
  }
  EXPECT_THROW(parse_subscription(json{{"speed", 1}}, {}), InputError);
  EXPECT_EQ(parse_subscription(json{{"type", "subscribe"}, {"decimation", 5}}, s).decimation, 5);
}

TEST_F(StreamHubTest, HelloFirst) {
  auto sink = std::make_shared<FakeSink>();
  hub_.join(sink, upgrade("/ws?rate=30"));
  ASSERT_EQ(sink->sent.size(), 1u);
  const json hello = json::parse(*sink->sent[0].payload);
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["version"], kProtocolVersion);
  EXPECT_EQ(hello["subscription"]["rate"], 30);
  EXPECT_EQ(hello["sample_fields"], json(kSampleFieldNames)) << "the table's names, in its order";
  EXPECT_EQ(hello["writes"], json::parse(R"({"token_required": true, "authorized": false})"));
  const auto refused = hub_.check_upgrade(upgrade("/ws?token=bad"));
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  EXPECT_FALSE(hub_.check_upgrade(upgrade("/ws?token=secret-token&rate=250")));
}

TEST_F(StreamHubTest, OneBufferPerGroup) {
  auto a = std::make_shared<FakeSink>(), b = std::make_shared<FakeSink>(), c = std::make_shared<FakeSink>();
  hub_.join(a, upgrade("/ws?rate=100"));
  hub_.join(b, upgrade("/ws?rate=100"));
  hub_.join(c, upgrade("/ws?rate=100&decimation=5&format=json"));
  ASSERT_TRUE(session_.call(live::StepN{20}).ok);
  tick_all();
  ASSERT_TRUE(session_.call(live::StepN{20}).ok);
  tick_all();
  const auto fa = a->of(OutboundMessage::Kind::state), fb = b->of(OutboundMessage::Kind::state),
             fc = c->of(OutboundMessage::Kind::state);
  ASSERT_FALSE(fa.empty());
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i)
    EXPECT_EQ(fa[i].payload.get(), fb[i].payload.get()) << "the same immutable buffer";
  ASSERT_FALSE(fc.empty());
  EXPECT_FALSE(fc[0].binary);
  for (const auto& m : fc) {
    const json frame = json::parse(*m.payload);  // held: a range over a temporary's member dangles
    for (const auto& row : frame["robots"][0]["rows"]) EXPECT_EQ(row[0].get<std::int64_t>() % 5, 0);
  }
  EXPECT_EQ(metrics_.frames_serialised.load(), fa.size() + fc.size());
}

TEST_F(StreamHubTest, EventsInOrderAndResumeWithoutRepeats) {
  auto first = std::make_shared<FakeSink>();
  hub_.join(first, upgrade("/ws"));
  ASSERT_TRUE(session_.call(live::SetSpeed{2}).ok);
  ASSERT_TRUE(session_.call(live::SetSpeed{3}).ok);
  const live::Reply last = session_.call(live::SetSpeed{1});
  ASSERT_TRUE(last.ok);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (first->of(OutboundMessage::Kind::event).size() < 4 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::vector<std::uint64_t> seqs;
  for (const auto& m : first->of(OutboundMessage::Kind::event)) {
    const json j = json::parse(*m.payload);
    if (j["type"] == "event") seqs.push_back(j["event"]["seq"]);
  }
  ASSERT_EQ(seqs.size(), 3u);
  EXPECT_EQ(seqs[1], seqs[0] + 1);
  EXPECT_EQ(seqs[2], last.event_seq);

  auto again = std::make_shared<FakeSink>();
  hub_.join(again, upgrade("/ws?since=" + std::to_string(seqs[0])));
  const auto replayed = again->of(OutboundMessage::Kind::event);
  ASSERT_EQ(replayed.size(), 3u);  // hello + the two events after seqs[0]
  EXPECT_EQ(json::parse(*replayed[0].payload)["resume"]["replayed"], 2);
  EXPECT_EQ(json::parse(*replayed[2].payload)["event"]["seq"], last.event_seq);
}

TEST_F(StreamHubTest, AResumePastTheLastEventResetsToLiveEvents) {
  ASSERT_TRUE(session_.call(live::SetSpeed{2}).ok);
  auto sink = std::make_shared<FakeSink>();
  hub_.join(sink, upgrade("/ws?since=2147483647"));  // a seq of another session, or of before a restart
  const json hello = json::parse(*sink->of(OutboundMessage::Kind::event).at(0).payload);
  EXPECT_EQ(hello["resume"]["reset"], true);
  EXPECT_EQ(hello["resume"]["replayed"], 0);
  const live::Reply next = session_.call(live::SetSpeed{1});
  ASSERT_TRUE(next.ok);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (sink->of(OutboundMessage::Kind::event).size() < 2 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto events = sink->of(OutboundMessage::Kind::event);
  ASSERT_EQ(events.size(), 2u) << "the next live event arrives";
  EXPECT_EQ(json::parse(*events[1].payload)["event"]["seq"], next.event_seq);
}

TEST_F(StreamHubTest, ATokenThatIsNoStringIsRefusedNamingIt) {
  auto sink = std::make_shared<FakeSink>();
  const auto id = hub_.join(sink, upgrade("/ws"));
  hub_.receive(id, R"({"type": "auth", "id": 1, "token": 5})");
  hub_.receive(id, R"({"id": 2, "method": "POST", "path": "/api/v1/sim/pause", "token": [1]})");
  const auto replies = sink->of(OutboundMessage::Kind::reply);
  ASSERT_EQ(replies.size(), 2u);
  for (const auto& r : replies) {
    const json error = json::parse(*r.payload);
    EXPECT_EQ(error["type"], "error");
    EXPECT_EQ(error["error"]["field"], "token") << error;
    EXPECT_EQ(error["error"]["message"].get<std::string>().find("json.exception"), std::string::npos) << error;
  }
}

TEST_F(StreamHubTest, ANulInAKeyIsNamedWholeInTheRefusal) {
  auto sink = std::make_shared<FakeSink>();
  const auto id = hub_.join(sink, upgrade("/ws"));
  hub_.receive(id, R"({"type": "subscribe", "id": 3, "ra\u0000te": 5})");
  const auto replies = sink->of(OutboundMessage::Kind::reply);
  ASSERT_EQ(replies.size(), 1u);
  const json error = json::parse(*replies[0].payload)["error"];
  EXPECT_EQ(error["field"], std::string("ra\0te", 5));
  EXPECT_NE(error["message"].get<std::string>().find("unknown member"), std::string::npos)
      << "the message goes on past the NUL: " << error;
}

TEST_F(StreamHubTest, OnlyABearerAuthorizationOnTheUpgradeCarriesAToken) {
  auto basic = std::make_shared<FakeSink>();
  HttpRequest with_basic = upgrade("/ws");
  with_basic.authorization = "Basic secret-token";
  hub_.join(basic, with_basic);
  EXPECT_EQ(json::parse(*basic->sent.at(0).payload)["writes"]["authorized"], false);
  auto bearer = std::make_shared<FakeSink>();
  HttpRequest with_bearer = upgrade("/ws");
  with_bearer.authorization = "bearer secret-token";
  hub_.join(bearer, with_bearer);
  EXPECT_EQ(json::parse(*bearer->sent.at(0).payload)["writes"]["authorized"], true);
}

TEST_F(StreamHubTest, SocketCommandsCarryTheSocketsToken) {
  auto sink = std::make_shared<FakeSink>();
  const auto id = hub_.join(sink, upgrade("/ws?token=secret-token"));
  hub_.receive(id, R"({"id": 5, "method": "POST", "path": "/api/v1/sim/pause"})");
  hub_.receive(id, R"({"id": 6, "method": "GET", "path": "/elsewhere"})");
  hub_.receive(id, "not json");
  const auto replies = sink->of(OutboundMessage::Kind::reply);
  ASSERT_EQ(replies.size(), 3u);
  const json ok = json::parse(*replies[0].payload);
  EXPECT_EQ(ok["type"], "reply");
  EXPECT_EQ(ok["id"], 5);
  EXPECT_EQ(ok["body"]["authorization"], "Bearer secret-token");
  EXPECT_EQ(json::parse(*replies[1].payload)["status"], 404);
  EXPECT_EQ(json::parse(*replies[2].payload)["error"]["code"], "invalid_message");
}

TEST(StreamHubAccess, TheHubAsksItsRuleWhichTokensWriteItsSession) {
  live::LiveSession session(test_session_config(true));
  EchoHandler echo;
  NetMetrics metrics;
  OriginPolicy origins({"127.0.0.1"}, {});
  std::vector<std::string> asked;
  StreamHub hub(session,
                {false,
                 [&](std::string_view token) -> std::string_view {
                   asked.emplace_back(token);
                   return token == "student-token" ? "" : token.empty() ? "missing" : "invalid";
                 }},
                origins, echo, metrics, [](const std::string&) {});
  HttpRequest r;
  r.method = "GET";
  r.path = "/ws";
  r.query = {{"token", "student-token"}};
  r.client = "127.0.0.1:2";
  EXPECT_FALSE(hub.check_upgrade(r));
  auto sink = std::make_shared<FakeSink>();
  const auto id = hub.join(sink, r);
  EXPECT_EQ(json::parse(*sink->sent.at(0).payload)["writes"],
            json::parse(R"({"token_required": false, "authorized": true})"));
  r.query = {{"token", "teacher-token"}};
  ASSERT_TRUE(hub.check_upgrade(r));
  EXPECT_EQ(hub.check_upgrade(r)->status, 403) << "another session's token";
  hub.receive(id, R"({"type": "auth", "id": 1, "token": "other"})");
  EXPECT_EQ(json::parse(*sink->of(OutboundMessage::Kind::reply).at(0).payload)["error"]["code"], "forbidden");
  EXPECT_NE(std::find(asked.begin(), asked.end(), "other"), asked.end());
}

}  // namespace
}  // namespace psplab::net
