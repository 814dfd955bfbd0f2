#pragma once
// The WebSocket application (docs/protocol.md): hello on connect, state frames per subscription
// group, events in order with resume, socket commands. Clients with the same (rate, decimation,
// format) form a group: each group's frame is built once and the same immutable buffer goes to
// every member. Beast-free; the transport calls it through StreamService.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "server/live/live_session.hpp"
#include "server/net/frame_codec.hpp"
#include "server/net/origin_policy.hpp"
#include "server/net/services.hpp"

namespace psplab::net {

/// Version of the wire protocol in the hello (docs/protocol.md).
inline constexpr int kProtocolVersion = 2;

/// What a client asked to receive.
struct Subscription {
  int rate = 60;                             ///< [Hz] state frames per second, 1…250
  int decimation = 1;                        ///< every n-th step's sample (steps divisible by n), 1…1000
  FrameFormat format = FrameFormat::binary;  ///< state frame encoding
  auto key() const { return std::make_tuple(rate, decimation, static_cast<int>(format)); }
};
inline constexpr int kMaxRate = 250;
inline constexpr int kMaxDecimation = 1000;
/// Most samples of one robot in one frame; older ones are skipped (the client sees a step gap).
inline constexpr std::size_t kMaxRowsPerFrame = 4096;

/// Reads rate/decimation/format from a ?query or a subscribe message, on top of `base`.
/// Throws InputError naming the field ("query.rate", "rate", …).
Subscription parse_subscription(const std::map<std::string, std::string>& query, Subscription base = {});
Subscription parse_subscription(const nlohmann::json& message, Subscription base);
nlohmann::json to_json(const Subscription& s);

/// Which tokens write a hub's session (the hello's "writes", auth messages, a command's token).
struct HubAccess {
  bool token_required = false;  ///< writes need a token
  /// "" when `token` writes the session, "missing" (none given) or "invalid".
  std::function<std::string_view(std::string_view token)> check;
};

class StreamHub final : public StreamService {
 public:
  /// `commands` answers socket commands as HTTP requests (the site handler); `origins` decides
  /// which pages may open the socket.
  StreamHub(live::LiveSession& session, HubAccess access, const OriginPolicy& origins, HttpHandler& commands,
            NetMetrics& metrics, std::function<void(const std::string&)> log);

  std::optional<HttpResponse> check_upgrade(const HttpRequest& request) override;
  std::uint64_t join(std::shared_ptr<StreamSink> sink, const HttpRequest& upgrade) override;
  void receive(std::uint64_t id, std::string text) override;
  void leave(std::uint64_t id) override;
  std::chrono::steady_clock::duration tick() override;

  /// An event of the session (its worker thread): serialised once, sent to every client in order.
  void publish(const live::Event& event);
  /// Clients connected now.
  std::size_t client_count();
  /// Closes every client's socket with `code` and `reason` (the session is going away).
  void close_all(std::uint16_t code, const std::string& reason);

 private:
  struct Client {
    std::weak_ptr<StreamSink> sink;
    Subscription subscription;
    std::string token;                 ///< given with ?token=, an auth message or a command; "" if none
    std::uint64_t next_event_seq = 1;  ///< the next event this client is owed (no gaps, no repeats)
    std::string address;
  };
  struct Group {
    Subscription subscription;
    std::vector<std::uint64_t> members;
    std::chrono::steady_clock::time_point due;
    std::map<live::RobotId, std::int64_t> next_step;  ///< per robot: the first step the next frame holds
  };
  using GroupKey = decltype(Subscription{}.key());

  void add_to_group(std::uint64_t id, const Subscription& s);       // mutex_ held
  void remove_from_group(std::uint64_t id, const Subscription& s);  // mutex_ held
  void send_frame(Group& group, const live::SessionState& state);   // mutex_ held
  void reply(std::uint64_t id, const nlohmann::json& message);
  void refuse(std::uint64_t id, const nlohmann::json& request_id, int status, const std::string& code,
              const std::string& message, const std::string& field);
  void command(std::uint64_t id, const nlohmann::json& message);
  std::string hello(const Client& client, std::uint64_t id, std::uint64_t since, const live::EventBatch& replay) const;

  live::LiveSession& session_;
  HubAccess access_;
  const OriginPolicy& origins_;
  HttpHandler& commands_;
  NetMetrics& metrics_;
  std::function<void(const std::string&)> log_;
  nlohmann::json static_hello_;  ///< the hello members that never change (schema, robot, fields)

  std::mutex mutex_;
  std::unordered_map<std::uint64_t, Client> clients_;
  std::map<GroupKey, Group> groups_;
  std::uint64_t next_id_ = 1;
  std::uint64_t frame_seq_ = 0;
  std::vector<std::vector<live::StampedSample>> scratch_;  ///< per robot, reused by send_frame
};

}  // namespace psplab::net
