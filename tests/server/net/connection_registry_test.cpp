#include "server/net/connection_registry.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace psplab::net {
namespace {

using namespace std::chrono_literals;
using Outcome = ConnectionRegistry::Admission::Outcome;

struct FakeConnection final : Connection {
  void shutdown() override { ++shutdowns; }
  int shutdowns = 0;
};

const auto t0 = std::chrono::steady_clock::time_point{} + 1h;

std::vector<std::shared_ptr<FakeConnection>> make(int n) {
  std::vector<std::shared_ptr<FakeConnection>> v;
  for (int i = 0; i < n; ++i) v.push_back(std::make_shared<FakeConnection>());
  return v;
}

TEST(ConnectionRegistry, AdmitsUnderTheLimitsWithoutEvicting) {
  ConnectionRegistry r(3, 2);
  const auto c = make(3);
  EXPECT_EQ(r.admit(c[0], "a", t0).outcome, Outcome::admitted);
  EXPECT_EQ(r.admit(c[1], "a", t0).outcome, Outcome::admitted);
  const auto third = r.admit(c[2], "b", t0);
  EXPECT_EQ(third.outcome, Outcome::admitted);
  EXPECT_EQ(third.evicted, nullptr);
  EXPECT_EQ(r.size(), 3u);
  EXPECT_EQ(r.size("a"), 2u);
  EXPECT_EQ(r.size("b"), 1u);
  EXPECT_EQ(r.idle_count(), 3u);  // new connections wait for their first request header
}

TEST(ConnectionRegistry, AtTheGlobalLimitTheOldestIdleMakesRoom) {
  ConnectionRegistry r(3, 10);
  const auto c = make(4);
  r.admit(c[0], "a", t0);
  r.admit(c[1], "b", t0 + 1s);
  r.admit(c[2], "c", t0 + 2s);
  r.set_idle(c[0].get(), false, t0 + 3s);  // c[0] reads a request: busy
  const auto a = r.admit(c[3], "d", t0 + 5s);
  EXPECT_EQ(a.outcome, Outcome::admitted);
  EXPECT_EQ(a.evicted, c[1]);  // the oldest idle one, not the oldest one
  EXPECT_EQ(a.evicted_address, "b");
  EXPECT_EQ(a.evicted_idle, 4s);
  EXPECT_EQ(r.size(), 3u);
  EXPECT_EQ(r.size("b"), 0u);
}

TEST(ConnectionRegistry, AKeptAliveConnectionIsIdleFromItsLastResponse) {
  ConnectionRegistry r(2, 10);
  const auto c = make(3);
  r.admit(c[0], "a", t0);
  r.admit(c[1], "a", t0 + 1s);
  r.set_idle(c[0].get(), false, t0 + 2s);
  r.set_idle(c[0].get(), true, t0 + 3s);  // answered, kept alive: now the youngest idle one
  EXPECT_EQ(r.admit(c[2], "b", t0 + 4s).evicted, c[1]);
}

TEST(ConnectionRegistry, AllBusyIsRefusedNamingTheGlobalLimit) {
  ConnectionRegistry r(2, 10);
  const auto c = make(3);
  r.admit(c[0], "a", t0);
  r.add(c[1], "b");  // a WebSocket: never idle
  r.set_idle(c[0].get(), false, t0);
  const auto a = r.admit(c[2], "c", t0);
  EXPECT_EQ(a.outcome, Outcome::over_global);
  EXPECT_EQ(a.evicted, nullptr);
  EXPECT_EQ(r.size(), 2u);
  EXPECT_EQ(r.size("c"), 0u);
}

TEST(ConnectionRegistry, AtTheAddressLimitOnlyThatAddressIsEvicted) {
  ConnectionRegistry r(10, 2);
  const auto c = make(5);
  r.admit(c[0], "other", t0);  // older idle, but another address
  r.admit(c[1], "a", t0 + 1s);
  r.admit(c[2], "a", t0 + 2s);
  const auto a = r.admit(c[3], "a", t0 + 3s);
  EXPECT_EQ(a.outcome, Outcome::admitted);
  EXPECT_EQ(a.evicted, c[1]);
  EXPECT_EQ(r.size("a"), 2u);
  EXPECT_EQ(r.size("other"), 1u);
  // Both of a's connections busy: refused, although another address has an idle one.
  r.set_idle(c[2].get(), false, t0 + 4s);
  r.set_idle(c[3].get(), false, t0 + 4s);
  EXPECT_EQ(r.admit(c[4], "a", t0 + 5s).outcome, Outcome::over_address);
  EXPECT_EQ(r.size(), 3u);
}

TEST(ConnectionRegistry, TheAddressLimitEvictionAlsoMakesGlobalRoom) {
  ConnectionRegistry r(2, 1);
  const auto c = make(3);
  r.admit(c[0], "b", t0);
  r.admit(c[1], "a", t0 + 1s);
  EXPECT_EQ(r.admit(c[2], "a", t0 + 2s).evicted, c[1]);  // not the globally oldest c[0]
  EXPECT_EQ(r.size(), 2u);
}

TEST(ConnectionRegistry, EvictedAndRemovedConnectionsAreForgotten) {
  ConnectionRegistry r(1, 10);
  const auto c = make(3);
  r.admit(c[0], "a", t0);
  EXPECT_EQ(r.admit(c[1], "a", t0).evicted, c[0]);
  r.set_idle(c[0].get(), true, t0);  // the evicted one finishes a read on its strand: no effect
  r.remove(c[0].get());              // its destructor: no effect either
  EXPECT_EQ(r.size(), 1u);
  EXPECT_EQ(r.idle_count(), 1u);
  r.remove(c[1].get());
  EXPECT_EQ(r.size(), 0u);
  EXPECT_EQ(r.idle_count(), 0u);
  EXPECT_EQ(r.admit(c[2], "a", t0).evicted, nullptr);
}

TEST(ConnectionRegistry, AnExpiredIdleConnectionMakesRoomWithoutAVictim) {
  ConnectionRegistry r(1, 10);
  auto gone = std::make_shared<FakeConnection>();
  r.admit(gone, "a", t0);
  gone.reset();  // being destroyed on another thread, its remove() not yet run
  const auto c = make(1);
  const auto a = r.admit(c[0], "a", t0);
  EXPECT_EQ(a.outcome, Outcome::admitted);
  EXPECT_EQ(a.evicted, nullptr);
  EXPECT_EQ(r.size(), 1u);
}

TEST(ConnectionRegistry, StoppingRefusesAndShutsEveryConnectionDown) {
  ConnectionRegistry r(10, 10);
  const auto c = make(3);
  r.admit(c[0], "a", t0);
  r.add(c[1], "b");
  r.shutdown_all();
  EXPECT_EQ(c[0]->shutdowns, 1);
  EXPECT_EQ(c[1]->shutdowns, 1);
  EXPECT_EQ(r.admit(c[2], "a", t0).outcome, Outcome::stopping);
  EXPECT_FALSE(r.add(c[2], "a"));
}

}  // namespace
}  // namespace psplab::net
