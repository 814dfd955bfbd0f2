#pragma once
// The Foxglove WebSocket protocol's messages (github.com/foxglove/ws-protocol, docs/spec.md) as
// /foxglove speaks them (docs/protocol.md, "Foxglove"): the server's JSON messages, the binary
// messageData and time, the client's requests read with errors naming the field, and the session's
// controller and trajectory as parameters. Beast-free.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "server/live/live_session.hpp"

namespace psplab::net::foxglove {

/// The subprotocols /foxglove accepts (the same protocol, the newer name second).
inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::string_view kSdkSubprotocol = "foxglove.sdk.v1";
/// The one to answer a Sec-WebSocket-Protocol list ("a, b") with: the first offered that psplab
/// speaks, "" when none is.
std::string choose_subprotocol(std::string_view offered);

/// Binary server opcodes.
inline constexpr std::uint8_t kMessageDataOp = 0x01;
inline constexpr std::uint8_t kTimeOp = 0x02;
/// messageData: opcode, u32 subscription id, u64 log time [ns], the payload (all little-endian).
std::string message_data(std::uint32_t subscription, std::uint64_t log_time_ns, std::string_view payload);
/// time: opcode, u64 time [ns].
std::string time_message(std::uint64_t time_ns);

/// One channel psplab advertises (JSON messages with a jsonschema schema).
struct Channel {
  std::uint32_t id = 0;
  std::string topic;        ///< "/tf", "/ghost/1/joints", …
  std::string schema_name;  ///< "foxglove.FrameTransforms", …
  std::string schema;       ///< the JSON schema's text
};

/// serverInfo: capabilities parameters, parametersSubscribe, time; `session` as sessionId.
nlohmann::json server_info(std::string_view session);
nlohmann::json advertise(std::span<const Channel> channels);
nlohmann::json unadvertise(std::span<const std::uint32_t> channel_ids);
/// status: `level` 0 info, 1 warning, 2 error.
nlohmann::json status(int level, std::string_view message);
/// parameterValues of `parameters` ([{name, value, type?}]), with the request's `id` when it had one.
nlohmann::json parameter_values(nlohmann::json parameters, const nlohmann::json& id);

/// A client's subscribe entry.
struct SubscribeEntry {
  std::uint32_t id = 0;       ///< the client's subscription id
  std::uint32_t channel = 0;  ///< an advertised channel
};
/// The client message's "op" (InputError naming "op" when it has none).
std::string op_of(const nlohmann::json& message);
/// subscribe's "subscriptions"; InputError naming "subscriptions[i].id" etc.
std::vector<SubscribeEntry> read_subscriptions(const nlohmann::json& message);
/// An array of u32 ids under `key` ("subscriptionIds").
std::vector<std::uint32_t> read_ids(const nlohmann::json& message, const std::string& key);
/// "parameterNames" (absent or empty: all).
std::vector<std::string> read_names(const nlohmann::json& message);
/// One setParameters entry.
struct ParameterSet {
  std::string name;
  nlohmann::json value;
};
std::vector<ParameterSet> read_parameter_sets(const nlohmann::json& message);

/// The parameters of a session: controller.kind, controller.NAME (joint 1's value; setting it sets
/// the three joints), controller.jointJ.NAME (J 1…3, motor J), and trajectory.KEY for each
/// scalar member of the trajectory object. Each {name, value, type?} (type "float64" for numbers).
nlohmann::json session_parameters(const live::ControllerView& controller, const nlohmann::json& trajectory);

/// The REST change that sets parameter `name` to `value`, for the site to check and apply.
struct ParameterWrite {
  std::string method;  ///< "PATCH", "PUT"
  std::string path;    ///< "/api/v1/controller", "/api/v1/trajectory"
  nlohmann::json body;
};
/// InputError naming `name` for an unknown parameter or a value of the wrong type.
ParameterWrite parameter_write(const std::string& name, const nlohmann::json& value, const nlohmann::json& trajectory);

}  // namespace psplab::net::foxglove
