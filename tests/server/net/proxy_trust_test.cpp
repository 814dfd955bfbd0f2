#include "server/net/proxy_trust.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab::net {
namespace {

TEST(ProxyTrust, RangesOfBothFamilies) {
  const ProxyTrust t({"10.244.0.0/16", "127.0.0.1", "fd00::/8"});
  EXPECT_TRUE(t.trusted("10.244.3.7"));
  EXPECT_FALSE(t.trusted("10.245.0.1"));
  EXPECT_TRUE(t.trusted("127.0.0.1"));
  EXPECT_FALSE(t.trusted("127.0.0.2"));
  EXPECT_TRUE(t.trusted("::ffff:10.244.0.1")) << "an IPv4-mapped peer is the IPv4 one";
  EXPECT_TRUE(t.trusted("fd12::1"));
  EXPECT_FALSE(t.trusted("fe80::1"));
  EXPECT_FALSE(t.trusted("not-an-address"));
  EXPECT_FALSE(ProxyTrust().any());
  EXPECT_FALSE(ProxyTrust().trusted("127.0.0.1")) << "none by default";
}

TEST(ProxyTrust, RefusesWhatIsNoRange) {
  EXPECT_THROW(ProxyTrust({"10.0.0.0/33"}), InputError);
  EXPECT_THROW(ProxyTrust({"proxy.local"}), InputError);
  EXPECT_THROW(ProxyTrust({"::/129"}), InputError);
}

TEST(ProxyTrust, AnUntrustedPeerIsTheClientWhateverItSends) {
  const ProxyTrust t({"127.0.0.1"});
  const auto c = t.resolve("127.0.0.2", "for=10.1.1.1", "10.1.1.1", "https");
  EXPECT_EQ(c.address, "127.0.0.2");
  EXPECT_EQ(c.scheme, "http");
  EXPECT_FALSE(c.forwarded);
}

TEST(ProxyTrust, TheRightMostUntrustedAddressIsTheClient) {
  const ProxyTrust t({"10.0.0.0/8"});
  // the client forged 1.1.1.1; the edge proxy appended the address it saw, an inner one its peer
  auto c = t.resolve("10.0.0.5", "", "1.1.1.1, 203.0.113.9, 10.0.0.4", "https");
  EXPECT_EQ(c.address, "203.0.113.9");
  EXPECT_EQ(c.scheme, "https");
  EXPECT_TRUE(c.forwarded);
  c = t.resolve("10.0.0.5", "", "10.0.0.3, 10.0.0.4", "");
  EXPECT_EQ(c.address, "10.0.0.3") << "all trusted: the left-most";
  c = t.resolve("10.0.0.5", "", "unknown", "");
  EXPECT_EQ(c.address, "10.0.0.5") << "no address forwarded: the proxy";
  EXPECT_EQ(t.resolve("10.0.0.5", "", "", "ftp").scheme, "http");
}

TEST(ProxyTrust, ForwardedWinsOverXForwardedFor) {
  const ProxyTrust t({"127.0.0.1"});
  const auto c =
      t.resolve("127.0.0.1", R"(for=192.0.2.1;proto=http, for="[2001:db8::7]:4711";proto=https)", "198.51.100.1", "");
  EXPECT_EQ(c.address, "2001:db8::7");
  EXPECT_EQ(c.scheme, "https");
  EXPECT_EQ(t.resolve("127.0.0.1", "", "198.51.100.1:5000", "").address, "198.51.100.1") << "a port is dropped";
}

}  // namespace
}  // namespace psplab::net
