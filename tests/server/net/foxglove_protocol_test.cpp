#include "server/net/foxglove_protocol.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab::net::foxglove {
namespace {

using nlohmann::json;

std::uint64_t read_le(const std::string& bytes, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  return v;
}

TEST(FoxgloveProtocol, ChoosesTheFirstOfferedSubprotocolItSpeaks) {
  EXPECT_EQ(choose_subprotocol("foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(choose_subprotocol("other, foxglove.sdk.v1 , foxglove.websocket.v1"), "foxglove.sdk.v1");
  EXPECT_EQ(choose_subprotocol("other.v1"), "");
  EXPECT_EQ(choose_subprotocol(""), "");
}

TEST(FoxgloveProtocol, MessageDataIsOpcodeSubscriptionLogTimeThenPayloadLittleEndian) {
  const std::string m = message_data(0x01020304u, 0x1122334455667788u, "{\"a\":1}");
  ASSERT_EQ(m.size(), 1u + 4u + 8u + 7u);
  EXPECT_EQ(static_cast<unsigned char>(m[0]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(m[1]), 0x04);  // little-endian: the low byte first
  EXPECT_EQ(read_le(m, 1, 4), 0x01020304u);
  EXPECT_EQ(read_le(m, 5, 8), 0x1122334455667788u);
  EXPECT_EQ(m.substr(13), "{\"a\":1}");
}

TEST(FoxgloveProtocol, TimeIsOpcodeThenNanoseconds) {
  const std::string m = time_message(1'500'000'000u);
  ASSERT_EQ(m.size(), 9u);
  EXPECT_EQ(static_cast<unsigned char>(m[0]), 0x02);
  EXPECT_EQ(read_le(m, 1, 8), 1'500'000'000u);
}

TEST(FoxgloveProtocol, ServerMessages) {
  const json info = server_info("main");
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], json({"parameters", "parametersSubscribe", "time"}));
  EXPECT_EQ(info["sessionId"], "main");
  const std::vector<Channel> channels = {{3, "/tf", "foxglove.FrameTransforms", "{}"}};
  const json ad = advertise(channels);
  EXPECT_EQ(ad["channels"][0], json({{"id", 3},
                                     {"topic", "/tf"},
                                     {"encoding", "json"},
                                     {"schemaName", "foxglove.FrameTransforms"},
                                     {"schema", "{}"},
                                     {"schemaEncoding", "jsonschema"}}));
  const std::vector<std::uint32_t> ids = {3, 4};
  EXPECT_EQ(unadvertise(ids), json({{"op", "unadvertise"}, {"channelIds", {3, 4}}}));
  EXPECT_EQ(status(2, "no"), json({{"op", "status"}, {"level", 2}, {"message", "no"}}));
  EXPECT_EQ(parameter_values(json::array(), "r1")["id"], "r1");
  EXPECT_FALSE(parameter_values(json::array(), nullptr).contains("id"));
}

TEST(FoxgloveProtocol, ReadsClientMessagesNamingTheBadField) {
  const json sub = json::parse(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  EXPECT_EQ(op_of(sub), "subscribe");
  const auto entries = read_subscriptions(sub);
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[1].id, 1u);
  EXPECT_EQ(entries[1].channel, 5u);
  try {
    read_subscriptions(json::parse(R"({"subscriptions":[{"id":0,"channelId":-1}]})"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "subscriptions[0].channelId");
  }
  EXPECT_THROW(op_of(json::object()), InputError);
  EXPECT_EQ(read_ids(json::parse(R"({"subscriptionIds":[4,2]})"), "subscriptionIds"),
            (std::vector<std::uint32_t>{4, 2}));
  EXPECT_TRUE(read_names(json::object()).empty());
  const auto sets = read_parameter_sets(json::parse(R"({"parameters":[{"name":"controller.k1","value":5}]})"));
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].value, 5);
}

TEST(FoxgloveProtocol, ParametersOfTheControllerAndTheTrajectory) {
  live::ControllerView c;
  c.kind = "dgfnc";
  c.params = {{{{"k1", 40}, {"k2", 400}}, {{"k1", 41}, {"k2", 400}}, {{"k1", 42}, {"k2", 400}}}};
  const json trajectory = {{"kind", "circle"}, {"radius", 0.03}, {"centre", {0, 0, 0.4}}};
  std::map<std::string, json> by_name;
  for (const json& p : session_parameters(c, trajectory)) by_name[p["name"]] = p;
  EXPECT_EQ(by_name.at("controller.kind")["value"], "dgfnc");
  EXPECT_EQ(by_name.at("controller.k1")["value"], 40);  // joint 1's
  EXPECT_EQ(by_name.at("controller.k1")["type"], "float64");
  EXPECT_EQ(by_name.at("controller.joint3.k1")["value"], 42);
  EXPECT_EQ(by_name.at("trajectory.radius")["value"], 0.03);
  EXPECT_FALSE(by_name.contains("trajectory.centre"));  // not a scalar
  EXPECT_EQ(by_name.size(), 1u + 2u + 6u + 2u);
}

TEST(FoxgloveProtocol, AParameterWriteIsTheRestChange) {
  const json trajectory = {{"kind", "circle"}, {"radius", 0.03}};
  const ParameterWrite all = parameter_write("controller.k1", 55, trajectory);
  EXPECT_EQ(all.method, "PATCH");
  EXPECT_EQ(all.path, "/api/v1/controller");
  EXPECT_EQ(all.body, json({{"params", {{"k1", 55}}}}));
  EXPECT_EQ(parameter_write("controller.joint2.k1", 66, trajectory).body,
            json({{"joint", 1}, {"params", {{"k1", 66}}}}));
  EXPECT_EQ(parameter_write("controller.kind", "pid", trajectory).body, json({{"kind", "pid"}}));
  const ParameterWrite radius = parameter_write("trajectory.radius", 0.04, trajectory);
  EXPECT_EQ(radius.method, "PUT");
  EXPECT_EQ(radius.body, json({{"kind", "circle"}, {"radius", 0.04}}));
  for (const auto& [name, value] : std::vector<std::pair<std::string, json>>{{"controller.k1", "x"},
                                                                             {"controller.joint4.k1", 1},
                                                                             {"controller.a.b", 1},
                                                                             {"trajectory.radius", "wide"},
                                                                             {"trajectory.none", 1},
                                                                             {"other", 1}}) {
    try {
      parameter_write(name, value, trajectory);
      ADD_FAILURE() << name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), name);
    }
  }
}

}  // namespace
}  // namespace psplab::net::foxglove
