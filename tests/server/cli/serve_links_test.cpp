#include "server/cli/serve_links.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

TEST(ServeLinks, PublicUrlIsAnOrigin) {
  const PublicUrl u = parse_public_url("https://psplab.school.edu/");
  EXPECT_EQ(u.origin, "https://psplab.school.edu");
  EXPECT_EQ(u.host, "psplab.school.edu");
  EXPECT_EQ(parse_public_url("http://lab:8443").origin, "http://lab:8443");
  EXPECT_EQ(parse_public_url("http://lab:8443").host, "lab");
  EXPECT_EQ(parse_public_url("https://[2001:db8::1]:443/").host, "[2001:db8::1]");
  EXPECT_THROW(parse_public_url("psplab.school.edu"), InputError);
  EXPECT_THROW(parse_public_url("ftp://psplab.school.edu/"), InputError);
  EXPECT_THROW(parse_public_url("https://psplab.school.edu/class-a/"), InputError) << "no path prefix";
  EXPECT_THROW(parse_public_url("https:///"), InputError);
  EXPECT_THROW(parse_public_url("https://user@host/"), InputError);
}

TEST(ServeLinks, TheTokenLinkFirstThenTheClassLinkAndTheTeachersView) {
  const auto lines = start_links("https://psplab.school.edu", std::string("t0ken123"), "ABC123");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "https://psplab.school.edu/?token=t0ken123");
  EXPECT_EQ(lines[1], "class link: https://psplab.school.edu/join?class=ABC123");
  EXPECT_EQ(lines[2], "teacher's view: https://psplab.school.edu/teacher?token=t0ken123");
  const auto open = start_links(listen_origin("::1", 8080), std::nullopt, "ABC123");
  ASSERT_EQ(open.size(), 2u);
  EXPECT_EQ(open[0], "http://[::1]:8080/");
}

}  // namespace
}  // namespace psplab
