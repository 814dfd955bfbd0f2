#include "server/net/connection_registry.hpp"

#include <vector>

namespace psplab::net {

ConnectionRegistry::ConnectionRegistry(std::size_t max_clients, std::size_t max_clients_per_address)
    : max_clients_(max_clients), max_per_address_(max_clients_per_address) {}

ConnectionRegistry::Admission ConnectionRegistry::admit(const std::shared_ptr<Connection>& c,
                                                        const std::string& address, Clock::time_point now,
                                                        bool capped) {
  using Outcome = Admission::Outcome;
  const std::lock_guard lock(mutex_);
  Admission a;
  if (stopping_) {
    a.outcome = Outcome::stopping;
    return a;
  }
  const Connection* victim = nullptr;
  const auto at = addresses_.find(address);
  if (capped && at != addresses_.end() && at->second.open >= max_per_address_) {
    if (at->second.idle.empty()) {
      a.outcome = Outcome::over_address;
      return a;
    }
    victim = at->second.idle.front();  // also makes room under the global limit
  } else if (open_.size() >= max_clients_) {
    if (idle_.empty()) {
      a.outcome = Outcome::over_global;
      return a;
    }
    victim = idle_.front();
  }
  if (victim) {
    Entry e = erase(victim);
    a.evicted = e.connection.lock();  // null when it is being destroyed anyway
    a.evicted_address = std::move(e.address);
    a.evicted_idle = now - e.idle_since;
  }
  insert(c, address, true, now);
  return a;
}

bool ConnectionRegistry::add(const std::shared_ptr<Connection>& c, const std::string& address) {
  const std::lock_guard lock(mutex_);
  if (stopping_) return false;
  insert(c, address, false, Clock::time_point{});
  return true;
}

void ConnectionRegistry::set_idle(const Connection* c, bool idle, Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  const auto it = open_.find(c);
  if (it == open_.end() || it->second.idle == idle) return;
  if (idle)
    mark_idle(it->second, c, now);
  else
    mark_busy(it->second);
}

void ConnectionRegistry::remove(const Connection* c) {
  const std::lock_guard lock(mutex_);
  erase(c);
}

std::size_t ConnectionRegistry::size() const {
  const std::lock_guard lock(mutex_);
  return open_.size();
}

std::size_t ConnectionRegistry::size(const std::string& address) const {
  const std::lock_guard lock(mutex_);
  const auto it = addresses_.find(address);
  return it == addresses_.end() ? 0 : it->second.open;
}

std::size_t ConnectionRegistry::idle_count() const {
  const std::lock_guard lock(mutex_);
  return idle_.size();
}

void ConnectionRegistry::shutdown_all() {
  std::vector<std::shared_ptr<Connection>> open;
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    for (const auto& [key, entry] : open_)
      if (auto c = entry.connection.lock()) open.push_back(std::move(c));
  }
  for (const auto& c : open) c->shutdown();
}

void ConnectionRegistry::insert(const std::shared_ptr<Connection>& c, const std::string& address, bool idle,
                                Clock::time_point now) {
  const auto [it, inserted] = open_.try_emplace(c.get());
  if (!inserted) return;  // registered already
  Entry& e = it->second;
  e.connection = c;
  e.address = address;
  ++addresses_[address].open;
  if (idle) mark_idle(e, c.get(), now);
}

void ConnectionRegistry::mark_idle(Entry& e, const Connection* c, Clock::time_point now) {
  Address& a = addresses_.find(e.address)->second;
  e.idle = true;
  e.idle_since = now;
  e.global_idle = idle_.insert(idle_.end(), c);
  e.address_idle = a.idle.insert(a.idle.end(), c);
}

void ConnectionRegistry::mark_busy(Entry& e) {
  Address& a = addresses_.find(e.address)->second;
  e.idle = false;
  idle_.erase(e.global_idle);
  a.idle.erase(e.address_idle);
}

ConnectionRegistry::Entry ConnectionRegistry::erase(const Connection* c) {
  const auto it = open_.find(c);
  if (it == open_.end()) return {};
  if (it->second.idle) mark_busy(it->second);
  const auto at = addresses_.find(it->second.address);
  if (--at->second.open == 0) addresses_.erase(at);
  Entry e = std::move(it->second);
  open_.erase(it);
  return e;
}

}  // namespace psplab::net
