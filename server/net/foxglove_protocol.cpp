#include "server/net/foxglove_protocol.hpp"

#include "server/io/json_input.hpp"

namespace psplab::net::foxglove {
namespace {

using nlohmann::json;

constexpr std::string_view kController = "controller.";
constexpr std::string_view kTrajectory = "trajectory.";

void put_le(std::string& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return std::string(s);
}

json parameter(std::string name, const json& value) {
  json p = {{"name", std::move(name)}, {"value", value}};
  if (value.is_number()) p["type"] = "float64";
  return p;
}

std::uint32_t read_u32(const json& value, const std::string& path) {
  return static_cast<std::uint32_t>(read_integer(value, path, 0, UINT32_MAX));
}

const json& array_field(const json& message, const std::string& key) {
  const json& a = required_field(message, key, "");
  if (!a.is_array()) throw InputError(key, "must be an array, got " + a.dump());
  return a;
}

}  // namespace

std::string choose_subprotocol(std::string_view offered) {
  while (!offered.empty()) {
    const std::size_t comma = offered.find(',');
    const std::string one = trim(offered.substr(0, comma));
    if (one == kSubprotocol || one == kSdkSubprotocol) return one;
    offered = comma == std::string_view::npos ? std::string_view{} : offered.substr(comma + 1);
  }
  return "";
}

std::string message_data(std::uint32_t subscription, std::uint64_t log_time_ns, std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(static_cast<char>(kMessageDataOp));
  put_le(out, subscription, 4);
  put_le(out, log_time_ns, 8);
  out.append(payload);
  return out;
}

std::string time_message(std::uint64_t time_ns) {
  std::string out(1, static_cast<char>(kTimeOp));
  put_le(out, time_ns, 8);
  return out;
}

json server_info(std::string_view session) {
  return {{"op", "serverInfo"},
          {"name", "psplab"},
          {"capabilities", {"parameters", "parametersSubscribe", "time"}},
          {"metadata", {{"session", session}}},
          {"sessionId", session}};
}

json advertise(std::span<const Channel> channels) {
  json list = json::array();
  for (const Channel& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "jsonschema"}});
  return {{"op", "advertise"}, {"channels", list}};
}

json unadvertise(std::span<const std::uint32_t> channel_ids) {
  return {{"op", "unadvertise"},
          {"channelIds", json(std::vector<std::uint32_t>(channel_ids.begin(), channel_ids.end()))}};
}

json status(int level, std::string_view message) { return {{"op", "status"}, {"level", level}, {"message", message}}; }

json parameter_values(json parameters, const json& id) {
  json m = {{"op", "parameterValues"}, {"parameters", std::move(parameters)}};
  if (id.is_string()) m["id"] = id;
  return m;
}

std::string op_of(const json& message) { return read_string(required_field(message, "op", ""), "op"); }

std::vector<SubscribeEntry> read_subscriptions(const json& message) {
  std::vector<SubscribeEntry> out;
  const json& list = array_field(message, "subscriptions");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "subscriptions[" + std::to_string(i) + "]";
    require_keys(list[i], path, {"id", "channelId"});
    out.push_back({read_u32(required_field(list[i], "id", path), path + ".id"),
                   read_u32(required_field(list[i], "channelId", path), path + ".channelId")});
  }
  return out;
}

std::vector<std::uint32_t> read_ids(const json& message, const std::string& key) {
  std::vector<std::uint32_t> out;
  const json& list = array_field(message, key);
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(read_u32(list[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<std::string> read_names(const json& message) {
  std::vector<std::string> out;
  if (!message.contains("parameterNames")) return out;
  const json& list = array_field(message, "parameterNames");
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back(read_string(list[i], "parameterNames[" + std::to_string(i) + "]"));
  return out;
}

std::vector<ParameterSet> read_parameter_sets(const json& message) {
  std::vector<ParameterSet> out;
  const json& list = array_field(message, "parameters");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "parameters[" + std::to_string(i) + "]";
    require_keys(list[i], path, {"name", "value", "type"});
    out.push_back({read_string(required_field(list[i], "name", path), path + ".name"), list[i].value("value", json())});
  }
  return out;
}

json session_parameters(const live::ControllerView& controller, const json& trajectory) {
  json out = json::array();
  out.push_back(parameter("controller.kind", controller.kind));
  for (const auto& [name, value] : controller.params[0])
    out.push_back(parameter(std::string(kController) + name, value));
  for (std::size_t j = 0; j < controller.params.size(); ++j)
    for (const auto& [name, value] : controller.params[j])
      out.push_back(parameter(std::string(kController) + "joint" + std::to_string(j + 1) + "." + name, value));
  if (trajectory.is_object())
    for (const auto& [key, value] : trajectory.items())
      if (value.is_primitive() && !value.is_null()) out.push_back(parameter(std::string(kTrajectory) + key, value));
  return out;
}

ParameterWrite parameter_write(const std::string& name, const json& value, const json& trajectory) {
  const std::string_view n = name;
  if (n == "controller.kind") return {"PATCH", "/api/v1/controller", {{"kind", read_string(value, name)}}};
  if (n.starts_with(kController)) {
    std::string_view rest = n.substr(kController.size());
    json body = json::object();
    if (rest.starts_with("joint") && rest.size() > 7 && rest[6] == '.' && rest[5] >= '1' && rest[5] <= '3') {
      body["joint"] = rest[5] - '1';
      rest.remove_prefix(7);
    }
    if (rest.empty() || rest.find('.') != std::string_view::npos)
      throw InputError(name, "no such parameter (controller.NAME or controller.jointJ.NAME, J 1…3)");
    read_number(value, name);
    body["params"] = {{std::string(rest), value}};
    return {"PATCH", "/api/v1/controller", body};
  }
  if (n.starts_with(kTrajectory) && trajectory.is_object()) {
    const std::string key(n.substr(kTrajectory.size()));
    const auto it = trajectory.find(key);
    if (it == trajectory.end() || !it->is_primitive() || it->is_null())
      throw InputError(name, "no such parameter: the trajectory has no scalar member '" + key + "'");
    if (it->is_number() != value.is_number() || it->is_string() != value.is_string() ||
        it->is_boolean() != value.is_boolean())
      throw InputError(name, "must be a " + std::string(it->type_name()) + " as the trajectory's, got " + value.dump());
    json body = trajectory;
    body[key] = value;
    return {"PUT", "/api/v1/trajectory", body};
  }
  throw InputError(name, "no such parameter (controller.…, trajectory.…: getParameters lists them)");
}

}  // namespace psplab::net::foxglove
