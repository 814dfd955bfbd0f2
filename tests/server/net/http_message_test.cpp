#include "server/net/http_message.hpp"

#include <gtest/gtest.h>

namespace psplab::net {
namespace {

TEST(HttpMessage, PercentDecodesPathAndQuery) {
  std::string path;
  std::map<std::string, std::string> query;
  ASSERT_TRUE(parse_target("/api/v1/history?since=5&fields=a%2Cb&x=1+2&flag", path, query));
  EXPECT_EQ(path, "/api/v1/history");
  EXPECT_EQ(query.at("since"), "5");
  EXPECT_EQ(query.at("fields"), "a,b");
  EXPECT_EQ(query.at("x"), "1 2");
  EXPECT_EQ(query.at("flag"), "");
  ASSERT_TRUE(parse_target("/a%2e%2e/b+c", path, query));
  EXPECT_EQ(path, "/a../b+c");  // '+' is a space only in queries
}

TEST(HttpMessage, RefusesMalformedTargets) {
  std::string path;
  std::map<std::string, std::string> query;
  EXPECT_FALSE(parse_target("", path, query));
  EXPECT_FALSE(parse_target("http://host/x", path, query));
  EXPECT_FALSE(parse_target("/bad%2", path, query));
  EXPECT_FALSE(parse_target("/bad%zz", path, query));
  EXPECT_FALSE(parse_target("/nul%00", path, query));
  EXPECT_FALSE(parse_target("/x?a=%4", path, query));
}

}  // namespace
}  // namespace psplab::net
