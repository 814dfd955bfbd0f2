#include "server/net/foxglove_hub.hpp"

#include <algorithm>
#include <atomic>

#include "server/classroom/access.hpp"
#include "server/io/foxglove_json.hpp"
#include "server/io/json_input.hpp"
#include "server/io/recording_mcap.hpp"
#include "server/live/history_row.hpp"
#include "server/net/api_error.hpp"
#include "server/net/recording_route.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kEventsChannel = 1;
constexpr std::uint32_t kTimeLane = UINT32_MAX;  // the time messages' queue lane (channels use their id)
constexpr auto kPeriod =
    std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / kFoxgloveRate));
constexpr auto kIdleTick = std::chrono::milliseconds(50);
constexpr auto kScenePeriod = std::chrono::seconds(1);

std::shared_ptr<const std::string> shared(std::string text) {
  return std::make_shared<const std::string>(std::move(text));
}

std::string text_of(const json& message) { return message.dump(-1, ' ', false, json::error_handler_t::replace); }

}  // namespace

FoxgloveHub::FoxgloveHub(std::string id, live::LiveSession& session, HubAccess access, const OriginPolicy& origins,
                         HttpHandler& commands, std::function<void(const std::string&)> log)
    : id_(std::move(id)),
      session_(session),
      access_(std::move(access)),
      origins_(origins),
      commands_(commands),
      log_(std::move(log)),
      fields_(live::kHistoryFields.begin(), live::kHistoryFields.end()) {}

std::uint32_t FoxgloveHub::channel_id(live::RobotId robot, Topic topic) {
  return 2 + static_cast<std::uint32_t>(robot) * kTopics + static_cast<std::uint32_t>(topic);
}

std::vector<foxglove::Channel> FoxgloveHub::channels_of(live::RobotId robot) const {
  const std::string prefix = robot == live::kMainRobot ? "" : "/ghost/" + std::to_string(robot);
  return {{channel_id(robot, Topic::tf), prefix + "/tf", "foxglove.FrameTransforms", frame_transforms_schema().dump()},
          {channel_id(robot, Topic::joints), prefix + "/joints", "psplab.JointStates", joint_states_schema().dump()},
          {channel_id(robot, Topic::scene), prefix + "/scene", "foxglove.SceneUpdate", scene_update_schema().dump()},
          {channel_id(robot, Topic::sample), (robot == live::kMainRobot ? "/psplab" : prefix) + "/sample",
           "psplab.Sample", sample_schema(fields_).dump()}};
}

std::optional<HttpResponse> FoxgloveHub::check_upgrade(const HttpRequest& request) {
  if (auto refusal = origins_.check(request, true)) return refusal;
  if (const auto token = request.query.find("token");
      token != request.query.end() && access_.check(token->second) == "invalid")
    return error_response(403, "forbidden", "the token is not valid for this server", "query.token");
  if (foxglove::choose_subprotocol(request.websocket_protocol).empty())
    return error_response(400, "invalid_field",
                          "must offer " + std::string(foxglove::kSubprotocol) + " or " +
                              std::string(foxglove::kSdkSubprotocol) + ", got \"" + request.websocket_protocol + "\"",
                          "header.Sec-WebSocket-Protocol");
  return std::nullopt;
}

std::uint64_t FoxgloveHub::join(std::shared_ptr<StreamSink> sink, const HttpRequest& upgrade) {
  Client c;
  c.sink = sink;
  c.address = upgrade.client;
  if (const auto token = upgrade.query.find("token"); token != upgrade.query.end())
    c.token = token->second;
  else if (const auto bearer = classroom::bearer_token(upgrade.authorization))
    c.token = std::string(*bearer);
  std::vector<foxglove::Channel> channels = {{kEventsChannel, "/psplab/events", "foxglove.Log", log_schema().dump()}};
  std::uint64_t id = 0;
  {
    const std::lock_guard lock(mutex_);
    id = next_id_++;
    sync_robots(session_.state());
    for (const auto& [robot, track] : tracks_)
      for (foxglove::Channel& ch : channels_of(robot)) channels.push_back(std::move(ch));
    clients_.emplace(id, std::move(c));
    if (due_ < Clock::now()) due_ = Clock::now();
  }
  sink->send({shared(text_of(foxglove::server_info(id_))), OutboundMessage::Kind::event, false});
  sink->send({shared(text_of(foxglove::advertise(channels))), OutboundMessage::Kind::event, false});
  log_("foxglove client " + std::to_string(id) + " joined from " + upgrade.client);
  return id;
}

void FoxgloveHub::leave(std::uint64_t id) {
  {
    const std::lock_guard lock(mutex_);
    if (clients_.erase(id) == 0) return;
  }
  log_("foxglove client " + std::to_string(id) + " left");
}

void FoxgloveHub::sync_robots(const live::SessionState& state) {
  std::vector<foxglove::Channel> added;
  std::vector<std::uint32_t> removed;
  std::set<live::RobotId> present;
  for (const live::RobotStatus& r : state.robots) {
    present.insert(r.robot);
    if (tracks_.try_emplace(r.robot).second)
      for (foxglove::Channel& ch : channels_of(r.robot)) added.push_back(std::move(ch));
  }
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (present.contains(it->first)) {
      ++it;
      continue;
    }
    for (std::uint32_t t = 0; t < kTopics; ++t) removed.push_back(channel_id(it->first, static_cast<Topic>(t)));
    it = tracks_.erase(it);
  }
  if (added.empty() && removed.empty()) return;
  const auto advert = shared(text_of(foxglove::advertise(added)));
  const auto unadvert = shared(text_of(foxglove::unadvertise(removed)));
  for (auto& [id, c] : clients_) {
    for (const std::uint32_t ch : removed) c.channel_subscription.erase(ch);
    if (auto sink = c.sink.lock()) {
      if (!removed.empty()) sink->send({unadvert, OutboundMessage::Kind::event, false});
      if (!added.empty()) sink->send({advert, OutboundMessage::Kind::event, false});
    }
  }
}

Clock::duration FoxgloveHub::tick() {
  const std::lock_guard lock(mutex_);
  if (clients_.empty()) return kIdleTick;
  const auto now = Clock::now();
  if (now < due_) return due_ - now;
  due_ += kPeriod;
  if (due_ <= now) due_ = now + kPeriod;  // fell behind: skip, never burst
  const live::SessionState state = session_.state();
  sync_robots(state);
  const auto time = shared(foxglove::time_message(log_time_ns(state.time)));
  for (auto& [id, c] : clients_)
    if (auto sink = c.sink.lock()) sink->send({time, OutboundMessage::Kind::state, true, kTimeLane});
  const auto view = session_.view();
  const bool changed = view->version != view_version_;
  for (const live::RobotStatus& r : state.robots) {
    Track& track = tracks_[r.robot];
    if (changed) track.scene_due = true;
    if (now >= track.next_scene) track.scene_due = true;
    if (!r.latest || (r.latest->sample.step == track.sent_step && !track.scene_due)) continue;
    send_robot(r.robot, track, *r.latest, track.scene_due);
    if (track.scene_due) track.next_scene = now + kScenePeriod;
    track.scene_due = false;
  }
  if (changed) send_parameter_updates();
  return std::max<Clock::duration>(std::chrono::milliseconds(1), due_ - now);
}

void FoxgloveHub::send_robot(live::RobotId robot, Track& track, const StampedSample& stamped, bool scene) {
  const Sample& s = stamped.sample;
  const std::string frames = robot == live::kMainRobot ? "" : "ghost_" + std::to_string(robot) + "/";
  const std::uint64_t time = log_time_ns(s.time);
  if (s.step < track.sent_step) {  // a reset: the run starts over
    track.path.clear();
    track.last_point = -1;
    track.sent_step = -1;
  }
  if (track.last_point < 0 || s.time - track.last_point >= kScenePathSeconds / kScenePathPoints) {
    track.path.push_back(s.tool_desired);
    track.last_point = s.time;
    if (track.path.size() > kScenePathPoints) track.path.pop_front();
  }
  if (s.step != track.sent_step) {
    const double dt = s.time - track.previous.time;
    const Vec3 rate =
        track.sent_step >= 0 && dt > 0 ? Vec3((s.angle_actual - track.previous.angle_actual) / dt) : Vec3(Vec3::Zero());
    send_channel(
        channel_id(robot, Topic::tf), time, [&] { return tf_message(session_.robot(), s, frames).dump(); },
        OutboundMessage::Kind::state);
    send_channel(
        channel_id(robot, Topic::joints), time, [&] { return joints_message(s, rate).dump(); },
        OutboundMessage::Kind::state);
    send_channel(
        channel_id(robot, Topic::sample), time, [&] { return sample_message(stamped, fields_).dump(); },
        OutboundMessage::Kind::state);
    track.sent_step = s.step;
    track.previous = s;
  }
  if (scene) {
    const std::vector<Vec3> path(track.path.begin(), track.path.end());
    send_channel(
        channel_id(robot, Topic::scene), time,
        [&] { return scene_message(session_.robot(), s.time, frames, path).dump(); }, OutboundMessage::Kind::state);
  }
}

void FoxgloveHub::send_channel(std::uint32_t channel, std::uint64_t time, const std::function<std::string()>& build,
                               OutboundMessage::Kind kind) {
  std::optional<std::string> payload;  // built once, for the first subscriber
  for (auto& [id, c] : clients_) {
    const auto sub = c.channel_subscription.find(channel);
    if (sub == c.channel_subscription.end()) continue;
    if (!payload) payload = build();
    if (auto sink = c.sink.lock())
      sink->send({shared(foxglove::message_data(sub->second, time, *payload)), kind, true, channel});
  }
}

void FoxgloveHub::publish(const live::Event& event) {
  const std::lock_guard lock(mutex_);
  send_channel(
      kEventsChannel, log_time_ns(event.time),
      [&] {
        return log_message(event.time, log_level(event.kind), live::to_string(event.kind), event.description).dump();
      },
      OutboundMessage::Kind::event);
}

json FoxgloveHub::parameters() const {
  const auto view = session_.view();
  const auto main = std::find_if(view->robots.begin(), view->robots.end(),
                                 [](const live::RobotView& r) { return r.robot == live::kMainRobot; });
  return foxglove::session_parameters(main == view->robots.end() ? live::ControllerView{} : main->controller,
                                      *view->trajectory);
}

void FoxgloveHub::send_parameter_updates() {
  view_version_ = session_.view()->version;
  json now = json::object();
  for (const json& p : parameters()) now[p["name"].get<std::string>()] = p;
  std::vector<std::string> changed;
  for (const auto& [name, p] : now.items())
    if (!parameter_values_.contains(name) || parameter_values_[name] != p) changed.push_back(name);
  parameter_values_ = std::move(now);
  if (changed.empty()) return;
  for (auto& [id, c] : clients_) {
    json list = json::array();
    for (const std::string& name : changed)
      if (c.parameter_updates.contains(name)) list.push_back(parameter_values_[name]);
    if (list.empty()) continue;
    if (auto sink = c.sink.lock())
      sink->send({shared(text_of(foxglove::parameter_values(list, nullptr))), OutboundMessage::Kind::event, false});
  }
}

void FoxgloveHub::send_text(std::uint64_t id, const json& message) {
  std::shared_ptr<StreamSink> sink;
  {
    const std::lock_guard lock(mutex_);
    if (const auto it = clients_.find(id); it != clients_.end()) sink = it->second.sink.lock();
  }
  if (sink) sink->send({shared(text_of(message)), OutboundMessage::Kind::reply, false});
}

void FoxgloveHub::subscribe(std::uint64_t id, const json& message) {
  const std::vector<foxglove::SubscribeEntry> entries = foxglove::read_subscriptions(message);
  std::vector<std::string> refused;
  {
    const std::lock_guard lock(mutex_);
    const auto it = clients_.find(id);
    if (it == clients_.end()) return;
    Client& c = it->second;
    for (const foxglove::SubscribeEntry& e : entries) {
      const bool robot_channel =
          e.channel >= 2 && tracks_.contains(static_cast<live::RobotId>((e.channel - 2) / kTopics));
      const bool taken = std::any_of(c.channel_subscription.begin(), c.channel_subscription.end(),
                                     [&](const auto& s) { return s.second == e.id; });
      if (e.channel != kEventsChannel && !robot_channel)
        refused.push_back("no channel " + std::to_string(e.channel));
      else if (taken)
        refused.push_back("subscription id " + std::to_string(e.id) + " is in use");
      else
        c.channel_subscription[e.channel] = e.id;
      if (robot_channel && (e.channel - 2) % kTopics == static_cast<std::uint32_t>(Topic::scene))
        tracks_[static_cast<live::RobotId>((e.channel - 2) / kTopics)].scene_due = true;
    }
  }
  for (const std::string& r : refused) send_text(id, foxglove::status(2, "subscribe: " + r));
}

void FoxgloveHub::set_parameters(std::uint64_t id, const json& message) {
  const std::vector<foxglove::ParameterSet> sets = foxglove::read_parameter_sets(message);
  std::string token, address;
  {
    const std::lock_guard lock(mutex_);
    const auto it = clients_.find(id);
    if (it == clients_.end()) return;
    token = it->second.token;
    address = it->second.address;
  }
  std::vector<std::string> names;
  for (const auto& s : sets) names.push_back(s.name);
  // After the last answer (each on the thread that gives it): the parameters as they are now, a
  // refused one unchanged. One more than the entries, counted down once they are all sent.
  auto left = std::make_shared<std::atomic<std::size_t>>(sets.size() + 1);
  auto answered = [this, id, left, names, request_id = message.value("id", json())] {
    if (left->fetch_sub(1) != 1) return;
    json list = json::array();
    for (const json& p : parameters())
      if (std::find(names.begin(), names.end(), p["name"].get<std::string>()) != names.end()) list.push_back(p);
    send_text(id, foxglove::parameter_values(list, request_id));
  };
  const json trajectory = *session_.view()->trajectory;
  for (const foxglove::ParameterSet& s : sets) {
    foxglove::ParameterWrite write;
    try {
      write = foxglove::parameter_write(s.name, s.value, trajectory);
    } catch (const InputError& e) {
      send_text(id, foxglove::status(2, "setParameters " + e.field() + ": " + e.message()));
      answered();
      continue;
    }
    HttpRequest request;
    request.method = write.method;
    request.path = write.path;
    request.content_type = "application/json";
    request.body = write.body.dump();
    if (!token.empty()) request.authorization = "Bearer " + token;
    request.client = address;
    request.client_key = "foxglove#" + std::to_string(id);
    commands_.handle(std::move(request), [this, id, name = s.name, answered](HttpResponse response) {
      if (response.status >= 400) {
        const json body = json::parse(response.body, nullptr, false);
        const json error = body.is_object() ? body.value("error", json::object()) : json::object();
        const json field = error.value("field", json());
        send_text(id, foxglove::status(2, "setParameters " + name + " refused: " + std::to_string(response.status) +
                                              " " + error.value("code", "") +
                                              (field.is_string() ? " (" + field.get<std::string>() + ")" : "") + ": " +
                                              error.value("message", response.body)));
      }
      answered();
    });
  }
  answered();
}

void FoxgloveHub::receive(std::uint64_t id, std::string text) {
  const json message = nests_deeper_than(text, kMaxJsonDepth) ? json() : json::parse(text, nullptr, false);
  if (message.is_discarded() || !message.is_object())
    return send_text(id, foxglove::status(2, "a message must be a JSON object (text); psplab takes no binary ones"));
  try {
    const std::string op = foxglove::op_of(message);
    if (op == "subscribe") return subscribe(id, message);
    if (op == "unsubscribe") {
      const std::vector<std::uint32_t> ids = foxglove::read_ids(message, "subscriptionIds");
      const std::lock_guard lock(mutex_);
      if (const auto it = clients_.find(id); it != clients_.end())
        std::erase_if(it->second.channel_subscription,
                      [&](const auto& s) { return std::find(ids.begin(), ids.end(), s.second) != ids.end(); });
      return;
    }
    if (op == "getParameters") {
      const std::vector<std::string> names = foxglove::read_names(message);
      json list = json::array();
      for (const json& p : parameters())
        if (names.empty() || std::find(names.begin(), names.end(), p["name"].get<std::string>()) != names.end())
          list.push_back(p);
      return send_text(id, foxglove::parameter_values(list, message.value("id", json())));
    }
    if (op == "setParameters") return set_parameters(id, message);
    if (op == "subscribeParameterUpdates" || op == "unsubscribeParameterUpdates") {
      std::vector<std::string> names = foxglove::read_names(message);
      const std::lock_guard lock(mutex_);
      if (names.empty())
        for (const auto& [name, p] : parameter_values_.items()) names.push_back(name);
      const auto it = clients_.find(id);
      if (it == clients_.end()) return;
      for (const std::string& n : names)
        if (op == "subscribeParameterUpdates")
          it->second.parameter_updates.insert(n);
        else
          it->second.parameter_updates.erase(n);
      return;
    }
    send_text(id, foxglove::status(2, "op '" + op +
                                          "' is not supported (psplab takes subscribe, unsubscribe, getParameters, "
                                          "setParameters, subscribeParameterUpdates, unsubscribeParameterUpdates)"));
  } catch (const InputError& e) {
    send_text(id, foxglove::status(2, e.field() + ": " + e.message()));
  }
}

std::size_t FoxgloveHub::client_count() {
  const std::lock_guard lock(mutex_);
  return clients_.size();
}

void FoxgloveHub::close_all(std::uint16_t code, const std::string& reason) {
  close_clients(mutex_, clients_, code, reason);
}

}  // namespace psplab::net
