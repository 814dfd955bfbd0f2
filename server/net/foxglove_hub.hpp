#pragma once
// The Foxglove WebSocket application of one session (/foxglove, docs/protocol.md "Foxglove"):
// serverInfo and advertise on connect (the recording's channels, per robot), latest-value
// messageData at each client's subscriptions (/tf, /joints, /psplab/sample at most kFoxgloveRate
// a second, /scene once a second and when the session's view changes, /psplab/events as they
// come), time messages with the simulated time, and the controller and trajectory as parameters
// whose setParameters go to the site as PATCH /controller or PUT /trajectory with the socket's
// token (the same checks and rights). Beast-free; the transport calls it through StreamService.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "server/live/live_session.hpp"
#include "server/net/foxglove_protocol.hpp"
#include "server/net/origin_policy.hpp"
#include "server/net/services.hpp"
#include "server/net/stream_hub.hpp"

namespace psplab::net {

/// [Hz] the most messages a second of one channel (and time messages).
inline constexpr int kFoxgloveRate = 60;

class FoxgloveHub final : public StreamService {
 public:
  /// The hub of session `id` ("main" or a student's: serverInfo's sessionId).
  FoxgloveHub(std::string id, live::LiveSession& session, HubAccess access, const OriginPolicy& origins,
              HttpHandler& commands, std::function<void(const std::string&)> log);

  /// The /ws rules (Host and Origin, a ?token= that is no token: 403) and a subprotocol of the
  /// protocol's offered (else 400 naming the header).
  std::optional<HttpResponse> check_upgrade(const HttpRequest& request) override;
  /// Sends serverInfo and advertise (the robots that have stepped; the others at their first step).
  std::uint64_t join(std::shared_ptr<StreamSink> sink, const HttpRequest& upgrade) override;
  /// A client's JSON message; a malformed one or an op psplab does not take answers a status.
  void receive(std::uint64_t id, std::string text) override;
  void leave(std::uint64_t id) override;
  /// Every 1/kFoxgloveRate s while a client is connected: time, the subscribed channels' news.
  std::chrono::steady_clock::duration tick() override;

  /// An event of the session (its worker thread): /psplab/events to its subscribers.
  void publish(const live::Event& event);
  std::size_t client_count();
  /// Closes every client's socket (the session is going away).
  void close_all(std::uint16_t code, const std::string& reason);

 private:
  enum class Topic : std::uint32_t { tf, joints, scene, sample };
  static constexpr std::uint32_t kTopics = 4;
  /// What a robot's channels send, shared by every client.
  struct Track {
    std::int64_t sent_step = -1;                         ///< the step of the last sample sent (-1: none)
    Sample previous;                                     ///< that sample (Θ̇ by difference)
    std::deque<Vec3> path;                               ///< desired tool tips [m], {B}, the last kScenePathSeconds
    double last_point = -1;                              ///< [s] simulated time of the newest point
    bool scene_due = true;                               ///< a scene goes out at the next tick
    std::chrono::steady_clock::time_point next_scene{};  ///< wall time from which the next scene is due
  };
  struct Client {
    std::weak_ptr<StreamSink> sink;
    std::string token;    ///< ?token= or the Authorization's, "" if none
    std::string address;  ///< "host:port" it connected from (the commands' client)
    std::map<std::uint32_t, std::uint32_t> channel_subscription;  ///< channel id → subscription id
    std::set<std::string> parameter_updates;                      ///< parameters whose changes it is sent
  };

  static std::uint32_t channel_id(live::RobotId robot, Topic topic);
  std::vector<foxglove::Channel> channels_of(live::RobotId robot) const;
  void sync_robots(const live::SessionState& state);                                       // mutex_ held
  void send_robot(live::RobotId robot, Track& track, const StampedSample& s, bool scene);  // mutex_ held
  /// messageData of `build()`'s JSON to the channel's subscribers (built only if it has one).
  void send_channel(std::uint32_t channel, std::uint64_t time, const std::function<std::string()>& build,
                    OutboundMessage::Kind kind);  // mutex_ held
  void send_parameter_updates();                  // mutex_ held
  nlohmann::json parameters() const;
  void send_text(std::uint64_t id, const nlohmann::json& message);
  void set_parameters(std::uint64_t id, const nlohmann::json& message);
  void subscribe(std::uint64_t id, const nlohmann::json& message);

  std::string id_;
  live::LiveSession& session_;
  HubAccess access_;
  const OriginPolicy& origins_;
  HttpHandler& commands_;
  std::function<void(const std::string&)> log_;
  std::vector<std::string_view> fields_;  ///< /psplab/sample's (the history's, as the recording)

  std::mutex mutex_;
  std::unordered_map<std::uint64_t, Client> clients_;
  std::map<live::RobotId, Track> tracks_;
  std::chrono::steady_clock::time_point due_{};
  std::uint64_t view_version_ = 0;   ///< of the view the parameters were last read from
  nlohmann::json parameter_values_;  ///< {name: {name, value, type?}} then
  std::uint64_t next_id_ = 1;
};

}  // namespace psplab::net
