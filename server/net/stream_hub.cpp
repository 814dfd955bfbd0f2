#include "server/net/stream_hub.hpp"

#include <algorithm>
#include <charconv>

#include "server/classroom/access.hpp"
#include "server/io/json_input.hpp"
#include "server/io/params_json.hpp"
#include "server/live/live_json.hpp"
#include "server/net/api_error.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr auto kIdleTick = std::chrono::milliseconds(50);  // timer period with no subscriber
constexpr auto kMinTick = std::chrono::milliseconds(1);

FrameFormat read_format(const std::string& text, const std::string& field) {
  if (text == "binary") return FrameFormat::binary;
  if (text == "json") return FrameFormat::json_text;
  throw InputError(field, "must be binary or json, got \"" + text + "\"");
}

std::shared_ptr<const std::string> shared_text(std::string text) {
  return std::make_shared<const std::string>(std::move(text));
}

/// A message's "token" member ("" when absent); InputError naming it when it is no string.
std::string token_of(const json& message) {
  const auto it = message.find("token");
  if (it == message.end()) return "";
  if (!it->is_string()) throw InputError("token", "must be a string (the server's token), got " + it->dump());
  return it->get<std::string>();
}

OutboundMessage text_message(std::string text, OutboundMessage::Kind kind) {
  return {shared_text(std::move(text)), kind, false};
}

}  // namespace

Subscription parse_subscription(const std::map<std::string, std::string>& query, Subscription s) {
  if (const auto it = query.find("rate"); it != query.end())
    s.rate = static_cast<int>(parse_integer_argument(it->second, "query.rate", 1, kMaxRate));
  if (const auto it = query.find("decimation"); it != query.end())
    s.decimation = static_cast<int>(parse_integer_argument(it->second, "query.decimation", 1, kMaxDecimation));
  if (const auto it = query.find("format"); it != query.end()) s.format = read_format(it->second, "query.format");
  return s;
}

Subscription parse_subscription(const json& message, Subscription s) {
  for (const auto& [key, value] : message.items()) {
    if (key == "type" || key == "id") continue;
    if (key == "rate")
      s.rate = static_cast<int>(read_integer(value, "rate", 1, kMaxRate));
    else if (key == "decimation")
      s.decimation = static_cast<int>(read_integer(value, "decimation", 1, kMaxDecimation));
    else if (key == "format")
      s.format = read_format(value.is_string() ? value.get<std::string>() : value.dump(), "format");
    else
      throw InputError(key, "unknown member (subscribe takes rate, decimation, format)");
  }
  return s;
}

json to_json(const Subscription& s) {
  return {
      {"rate", s.rate}, {"decimation", s.decimation}, {"format", s.format == FrameFormat::binary ? "binary" : "json"}};
}

StreamHub::StreamHub(live::LiveSession& session, HubAccess access, const OriginPolicy& origins, HttpHandler& commands,
                     NetMetrics& metrics, std::function<void(const std::string&)> log)
    : session_(session),
      access_(std::move(access)),
      origins_(origins),
      commands_(commands),
      metrics_(metrics),
      log_(std::move(log)) {
  json fields = json::array();
  for (std::string_view f : kSampleFieldNames) fields.push_back(f);
  static_hello_ =
      json{{"schema", params_schema_json()},
           {"robot", live::robot_description_json(session.robot())},
           {"sample_fields", fields},
           {"limits",
            {{"max_rate", kMaxRate}, {"max_decimation", kMaxDecimation}, {"max_rows_per_frame", kMaxRowsPerFrame}}}};
}

std::optional<HttpResponse> StreamHub::check_upgrade(const HttpRequest& request) {
  if (auto refusal = origins_.check(request, true)) return refusal;
  try {
    parse_subscription(request.query);
    if (const auto since = request.query.find("since"); since != request.query.end())
      parse_integer_argument(since->second, "query.since", 0, INT32_MAX);
    if (const auto token = request.query.find("token");
        token != request.query.end() && access_.check(token->second) == "invalid")
      throw ApiError(403, "forbidden", "the token is not valid for this server", "query.token");
  } catch (const ApiError& e) {
    return error_response(e);
  } catch (const InputError& e) {
    return error_response(400, "invalid_field", e.message(), e.field());
  }
  return std::nullopt;
}

std::uint64_t StreamHub::join(std::shared_ptr<StreamSink> sink, const HttpRequest& upgrade) {
  Client c;
  c.sink = sink;
  c.subscription = parse_subscription(upgrade.query);
  c.address = upgrade.client;
  if (const auto token = upgrade.query.find("token"); token != upgrade.query.end())
    c.token = token->second;
  else if (const auto bearer = classroom::bearer_token(upgrade.authorization))
    c.token = std::string(*bearer);
  std::uint64_t since = 0;
  bool resume = false;
  if (const auto s = upgrade.query.find("since"); s != upgrade.query.end()) {
    since = static_cast<std::uint64_t>(std::stoull(s->second));
    resume = true;
  }

  std::uint64_t id = 0;
  {
    const std::lock_guard lock(mutex_);
    id = next_id_++;
    // Events are owed from here: replayed ones now, later ones by publish() (which skips seqs below next_event_seq).
    live::EventBatch replay;
    if (resume) replay = session_.events_since(since + 1);
    c.next_event_seq = resume ? replay.next_seq : session_.last_event_seq() + 1;
    sink->send(text_message(hello(c, id, since, replay), OutboundMessage::Kind::event));
    for (const live::Event& e : replay.events)
      sink->send(
          text_message(json{{"type", "event"}, {"event", live::to_json(e)}}.dump(), OutboundMessage::Kind::event));
    add_to_group(id, c.subscription);
    clients_.emplace(id, std::move(c));
  }
  log_("ws client " + std::to_string(id) + " joined from " + upgrade.client +
       (resume ? " (resuming after event " + std::to_string(since) + ")" : ""));
  return id;
}

std::string StreamHub::hello(const Client& c, std::uint64_t id, std::uint64_t since,
                             const live::EventBatch& replay) const {
  json h = static_hello_;
  h["type"] = "hello";
  h["version"] = kProtocolVersion;
  h["session"] = session_.id();
  h["client"] = id;
  h["config"] = live::config_json(session_);
  h["subscription"] = to_json(c.subscription);
  h["last_event_seq"] = session_.last_event_seq();
  h["writes"] = {{"token_required", access_.token_required}, {"authorized", access_.check(c.token).empty()}};
  h["resume"] = {
      {"since", since}, {"replayed", replay.events.size()}, {"missed", replay.missed}, {"reset", replay.reset}};
  return h.dump();
}

void StreamHub::leave(std::uint64_t id) {
  {
    const std::lock_guard lock(mutex_);
    const auto it = clients_.find(id);
    if (it == clients_.end()) return;
    remove_from_group(id, it->second.subscription);
    clients_.erase(it);
  }
  log_("ws client " + std::to_string(id) + " left");
}

void StreamHub::add_to_group(std::uint64_t id, const Subscription& s) {
  auto [it, created] = groups_.try_emplace(s.key());
  if (created) {
    it->second.subscription = s;
    it->second.due = Clock::now();
  }
  it->second.members.push_back(id);
}

void StreamHub::remove_from_group(std::uint64_t id, const Subscription& s) {
  const auto it = groups_.find(s.key());
  if (it == groups_.end()) return;
  std::erase(it->second.members, id);
  if (it->second.members.empty()) groups_.erase(it);
}

Clock::duration StreamHub::tick() {
  const std::lock_guard lock(mutex_);
  if (groups_.empty()) return kIdleTick;
  const auto now = Clock::now();
  std::optional<live::SessionState> state;
  Clock::time_point next = now + kIdleTick;
  for (auto& [key, group] : groups_) {
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / group.subscription.rate));
    if (group.due <= now) {
      if (!state) state = session_.state();
      send_frame(group, *state);
      group.due += period;
      if (group.due <= now) group.due = now + period;  // fell behind: skip, never burst
    }
    next = std::min(next, group.due);
  }
  return std::max<Clock::duration>(kMinTick, next - now);
}

void StreamHub::send_frame(Group& group, const live::SessionState& state) {
  const auto decimation = static_cast<std::int64_t>(group.subscription.decimation);
  scratch_.resize(state.robots.size());
  std::vector<RobotRows> rows;
  std::map<live::RobotId, std::int64_t> next_step;
  for (std::size_t i = 0; i < state.robots.size(); ++i) {
    const live::RobotStatus& robot = state.robots[i];
    std::vector<live::StampedSample>& samples = scratch_[i];
    samples.clear();
    const auto known = group.next_step.find(robot.robot);
    if (!robot.latest) {  // reset, no step yet: keep the cursor, the next frame starts the new run
      if (known != group.next_step.end()) next_step.insert(*known);
      continue;
    }
    const std::int64_t latest = robot.latest->sample.step;
    std::int64_t from =
        known == group.next_step.end() ? latest : known->second;  // a new robot starts at its newest sample
    if (from > latest + 1) from = 0;                              // the run restarted (reset): take it from its start
    from = std::max(from, latest - static_cast<std::int64_t>(kMaxRowsPerFrame) * decimation + 1);
    const live::RingRead read = session_.copy_since(robot.robot, from, samples, SIZE_MAX);
    next_step[robot.robot] = read.copied ? read.next_step : from;
    std::erase_if(samples, [&](const live::StampedSample& s) { return s.sample.step % decimation != 0; });
    if (!samples.empty()) rows.push_back({static_cast<std::uint32_t>(robot.robot), samples});
  }
  group.next_step = std::move(next_step);  // robots that are gone drop out
  if (rows.empty()) return;                // paused: nothing new, no frame
  const FrameFormat format = group.subscription.format;
  OutboundMessage m{shared_text(encode_state_frame(format, ++frame_seq_, rows)), OutboundMessage::Kind::state,
                    format == FrameFormat::binary};
  metrics_.frames_serialised.fetch_add(1, std::memory_order_relaxed);
  for (const std::uint64_t id : group.members)
    if (const auto it = clients_.find(id); it != clients_.end())
      if (auto sink = it->second.sink.lock()) sink->send(m);
}

void StreamHub::publish(const live::Event& event) {
  const auto m =
      text_message(json{{"type", "event"}, {"event", live::to_json(event)}}.dump(), OutboundMessage::Kind::event);
  const std::lock_guard lock(mutex_);
  for (auto& [id, client] : clients_) {
    if (event.seq < client.next_event_seq) continue;  // already replayed at join
    client.next_event_seq = event.seq + 1;
    if (auto sink = client.sink.lock()) sink->send(m);
  }
}

void StreamHub::reply(std::uint64_t id, const json& message) {
  std::shared_ptr<StreamSink> sink;
  {
    const std::lock_guard lock(mutex_);
    if (const auto it = clients_.find(id); it != clients_.end()) sink = it->second.sink.lock();
  }
  if (sink)
    sink->send(
        text_message(message.dump(-1, ' ', false, json::error_handler_t::replace), OutboundMessage::Kind::reply));
}

void StreamHub::refuse(std::uint64_t id, const json& request_id, int status, const std::string& code,
                       const std::string& message, const std::string& field) {
  json m = error_json(code, message, field);
  m["type"] = "error";
  m["id"] = request_id;
  m["status"] = status;
  reply(id, m);
}

void StreamHub::receive(std::uint64_t id, std::string text) {
  if (nests_deeper_than(text, kMaxJsonDepth))
    return refuse(id, nullptr, 400, "invalid_message",
                  "a socket message may nest at most " + std::to_string(kMaxJsonDepth) + " levels deep", "");
  const json message = json::parse(text, nullptr, false);
  if (message.is_discarded() || !message.is_object())
    return refuse(id, nullptr, 400, "invalid_message", "a socket message must be a JSON object (text frame)", "");
  const json request_id = message.value("id", json());
  try {
    const std::string type =
        message.contains("type") && message["type"].is_string() ? message["type"].get<std::string>() : "";
    if (type == "subscribe") {
      Subscription s;
      {
        const std::lock_guard lock(mutex_);
        const auto it = clients_.find(id);
        if (it == clients_.end()) return;
        s = parse_subscription(message, it->second.subscription);
        remove_from_group(id, it->second.subscription);
        it->second.subscription = s;
        add_to_group(id, s);
      }
      return reply(id, {{"type", "subscribed"}, {"id", request_id}, {"subscription", to_json(s)}});
    }
    if (type == "auth") {
      const std::string token = token_of(message);
      if (access_.check(token) == "invalid")
        throw ApiError(403, "forbidden", "the token is not valid for this server", "token");
      {
        const std::lock_guard lock(mutex_);
        if (const auto it = clients_.find(id); it != clients_.end()) it->second.token = token;
      }
      return reply(id, {{"type", "auth"}, {"id", request_id}, {"authorized", access_.check(token).empty()}});
    }
    if (type == "ping") return reply(id, {{"type", "pong"}, {"id", request_id}});
    if (type.empty() && message.contains("method") && message.contains("path")) return command(id, message);
    throw ApiError(
        400, "invalid_message",
        "expected {\"type\": \"subscribe\"|\"auth\"|\"ping\", …} or {\"id\", \"method\", \"path\", \"body\"}", "type");
  } catch (const ApiError& e) {
    refuse(id, request_id, e.status(), e.code(), e.what(), e.field());
  } catch (const InputError& e) {
    refuse(id, request_id, 400, "invalid_field", e.message(), e.field());
  } catch (const json::exception& e) {
    refuse(id, request_id, 400, "invalid_message", e.what(), "");
  } catch (const std::exception& e) {  // a defect: answered and logged, the socket and the server go on
    log_("internal error on a socket message: " + std::string(e.what()));
    refuse(id, request_id, 500, "internal_error", std::string("internal error: ") + e.what(), "");
  }
}

void StreamHub::command(std::uint64_t id, const json& message) {
  for (const auto& [key, value] : message.items())
    if (key != "id" && key != "method" && key != "path" && key != "body" && key != "token")
      throw ApiError(400, "invalid_field", "unknown member (a command has id, method, path, body, token)", key);
  if (!message["method"].is_string() || !message["path"].is_string())
    throw ApiError(400, "invalid_field", "method and path must be strings", "method");
  HttpRequest request;
  request.method = message["method"].get<std::string>();
  if (!parse_target(message["path"].get<std::string>(), request.path, request.query))
    throw ApiError(400, "invalid_field", "must be a path '/api/v1/…' with valid %-escapes", "path");
  if (!request.path.starts_with("/api/"))
    throw ApiError(404, "not_found", "socket commands reach /api/v1/… only", "path");
  request.content_type = "application/json";  // a socket command is JSON by construction
  if (const auto body = message.find("body"); body != message.end() && !body->is_null()) request.body = body->dump();
  std::string token = token_of(message);
  {
    const std::lock_guard lock(mutex_);
    const auto it = clients_.find(id);
    if (it == clients_.end()) return;
    if (token.empty())
      token = it->second.token;
    else if (access_.check(token).empty())
      it->second.token = token;  // a valid token sticks to the socket
    request.client = it->second.address;
  }
  if (!token.empty()) request.authorization = "Bearer " + token;
  request.client_key = "ws#" + std::to_string(id);
  const json request_id = message.value("id", json());
  commands_.handle(std::move(request), [this, id, request_id](HttpResponse response) {
    json body = json::parse(response.body, nullptr, false);
    if (body.is_discarded()) body = response.body;  // text bodies (CSV, metrics) travel as a string
    reply(id, {{"type", "reply"}, {"id", request_id}, {"status", response.status}, {"body", body}});
  });
}

std::size_t StreamHub::client_count() {
  const std::lock_guard lock(mutex_);
  return clients_.size();
}

void StreamHub::close_all(std::uint16_t code, const std::string& reason) {
  close_clients(mutex_, clients_, code, reason);
}

}  // namespace psplab::net
