#include "server/live/command.hpp"

#include <gtest/gtest.h>

namespace psplab::live {
namespace {

TEST(Command, ARefusalCarriesItsCodeFieldAndMessage) {
  const Reply r = refusal(ErrorCode::not_found, "robot", "no robot with id 5");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error.code, ErrorCode::not_found);
  EXPECT_EQ(r.error.field, "robot");
  EXPECT_EQ(r.error.message, "no robot with id 5");
  EXPECT_TRUE(Reply{}.ok);
}

}  // namespace
}  // namespace psplab::live
