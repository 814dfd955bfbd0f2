#include "server/classroom/access.hpp"

#include <gtest/gtest.h>

namespace psplab::classroom {
namespace {

TEST(Access, WithoutTokenGeneratesOne) {
  const AccessPolicy p(std::nullopt, false);
  EXPECT_FALSE(p.writes_open());
  ASSERT_TRUE(p.token());
  EXPECT_EQ(p.token()->size(), 32u);
  EXPECT_EQ(p.check_header(""), "missing");
  EXPECT_EQ(p.check_header("Bearer " + *p.token()), "");
  EXPECT_EQ(p.check_header("bearer " + *p.token()), "");
  EXPECT_EQ(p.check_header("Bearer wrong"), "invalid");
  EXPECT_EQ(p.check_header("Basic abc"), "missing");
  EXPECT_NE(*AccessPolicy(std::nullopt, false).token(), *p.token());
}

TEST(Access, GivenTokenIsRequired) {
  const AccessPolicy p(std::string("secret-token"), false);
  EXPECT_EQ(p.check_token("secret-token"), "");
  EXPECT_EQ(p.check_token("secret-tokeN"), "invalid");
  EXPECT_EQ(p.check_token(""), "missing");
}

TEST(Access, OpenWritesOpensWrites) {
  EXPECT_TRUE(AccessPolicy(std::nullopt, true).writes_open());
  EXPECT_THROW(AccessPolicy(std::string("t"), true), std::invalid_argument);
}

TEST(Access, BearerTokenTakesOnlyTheBearerScheme) {
  EXPECT_EQ(bearer_token("Bearer abc"), "abc");
  EXPECT_EQ(bearer_token("bEARER abc"), "abc");
  EXPECT_FALSE(bearer_token("Basic abc"));
  EXPECT_FALSE(bearer_token("abcdefghijk"));
  EXPECT_FALSE(bearer_token(""));
}

TEST(Access, LoopbackHosts) {
  EXPECT_TRUE(is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("127.0.0.2"));
  EXPECT_TRUE(is_loopback_host("::1"));
  EXPECT_TRUE(is_loopback_host("::ffff:127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("localhost"));
  EXPECT_FALSE(is_loopback_host("0.0.0.0"));
  EXPECT_FALSE(is_loopback_host("::"));
  EXPECT_FALSE(is_loopback_host("10.0.0.1"));
}

TEST(Access, TokensAreCompared) {
  EXPECT_TRUE(constant_time_equal("secret-token", "secret-token"));
  EXPECT_FALSE(constant_time_equal("secret-token", "secret-tokeN"));
  EXPECT_FALSE(constant_time_equal("secret-token", "secret-toke"));
  EXPECT_FALSE(constant_time_equal("", "x"));
  EXPECT_TRUE(constant_time_equal("", ""));
}

TEST(Access, AGeneratedTokenIs32HexDigitsAndNeverTheSame) {
  const std::string a = generate_token(), b = generate_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos) << a;
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace psplab::classroom
