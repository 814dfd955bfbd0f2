#pragma once
// The open connections of the server (Beast-free, so it is tested without sockets): counted for
// the global and the per-address client limits, each with its remote address and whether it is
// idle. At a limit the oldest idle connection makes room for a new one (docs/protocol.md, "Limits").
#include <chrono>
#include <cstddef>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace psplab::net {

/// An open connection the server can end when it stops or when it needs the room.
class Connection {
 public:
  virtual ~Connection() = default;
  /// Ends the connection from any thread (a WebSocket gets a close frame first).
  virtual void shutdown() = 0;
};

/// The open connections. Thread-safe: every call takes one mutex and costs O(log n) at most.
///
/// A connection is idle while it waits for a request whose header has not completely arrived
/// (a new HTTP connection, or a kept-alive one between requests); a WebSocket is never idle.
/// The idle connections are kept in the order they became idle, globally and per address.
class ConnectionRegistry {
 public:
  using Clock = std::chrono::steady_clock;

  ConnectionRegistry(std::size_t max_clients, std::size_t max_clients_per_address);

  /// What admit() decided.
  struct Admission {
    enum class Outcome {
      admitted,      ///< registered (idle); `evicted` may have made room for it
      over_global,   ///< every connection is busy and max_clients are open: not registered
      over_address,  ///< every connection of this address is busy and it has its maximum open: not registered
      stopping,      ///< the server is stopping: not registered
    };
    Outcome outcome = Outcome::admitted;
    /// The oldest idle connection (of the address at the per-address limit), dropped from the
    /// registry to make room; the caller shuts it down. Null when there was room.
    std::shared_ptr<Connection> evicted;
    std::string evicted_address;
    Clock::duration evicted_idle{};  ///< how long it had been idle
  };

  /// Registers a new connection from `address` as idle since `now`, if the limits leave room or
  /// an idle connection can be evicted for it (see Admission). `capped`: the per-address limit
  /// applies (not to a trusted proxy's connections; the global one always does).
  Admission admit(const std::shared_ptr<Connection>& c, const std::string& address, Clock::time_point now,
                  bool capped = true);
  /// Registers `c` as busy without checking the limits (a WebSocket taking over the HTTP
  /// connection that was admitted for it). False when the server is stopping.
  bool add(const std::shared_ptr<Connection>& c, const std::string& address);
  /// `c` waits for a request header (idle, from `now`) or has one in flight (busy). No effect
  /// on a connection that is not registered (evicted or removed).
  void set_idle(const Connection* c, bool idle, Clock::time_point now);
  void remove(const Connection* c);

  std::size_t size() const;
  std::size_t size(const std::string& address) const;
  std::size_t idle_count() const;
  /// Refuses new connections and shuts every open one down.
  void shutdown_all();

 private:
  using IdleList = std::list<const Connection*>;  // oldest first
  struct Entry {
    std::weak_ptr<Connection> connection;
    std::string address;
    bool idle = false;
    Clock::time_point idle_since{};
    IdleList::iterator global_idle;   // valid while idle
    IdleList::iterator address_idle;  // valid while idle
  };
  struct Address {
    std::size_t open = 0;
    IdleList idle;
  };

  void insert(const std::shared_ptr<Connection>& c, const std::string& address, bool idle, Clock::time_point now);
  void mark_idle(Entry& e, const Connection* c, Clock::time_point now);
  void mark_busy(Entry& e);
  /// Drops `c` from every index; returns what it held.
  Entry erase(const Connection* c);

  const std::size_t max_clients_;
  const std::size_t max_per_address_;
  mutable std::mutex mutex_;
  bool stopping_ = false;
  std::unordered_map<const Connection*, Entry> open_;
  std::map<std::string, Address, std::less<>> addresses_;
  IdleList idle_;
};

}  // namespace psplab::net
