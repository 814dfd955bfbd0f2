// The classroom's refusals: each reason's stable name, and a live command's refusal as one.
#include "server/classroom/refusal.hpp"

#include <gtest/gtest.h>

namespace psplab::classroom {
namespace {

TEST(Refusal, EachReasonHasItsStableName) {
  EXPECT_EQ(code_name(Reason::invalid), "invalid_field");
  EXPECT_EQ(code_name(Reason::unauthorized), "unauthorized");
  EXPECT_EQ(code_name(Reason::forbidden), "forbidden");
  EXPECT_EQ(code_name(Reason::gains_locked), "gains_locked");
  EXPECT_EQ(code_name(Reason::not_found), "not_found");
  EXPECT_EQ(code_name(Reason::conflict), "conflict");
  EXPECT_EQ(code_name(Reason::busy), "busy");
  EXPECT_EQ(code_name(Reason::queue_full), "busy") << "the API's one name for 'retry shortly'";
  EXPECT_EQ(code_name(Reason::stopped), "stopped");
  EXPECT_EQ(code_name(Reason::too_large), "too_large");
  EXPECT_EQ(code_name(Reason::internal), "internal_error");
}

TEST(Refusal, ALiveCommandsRefusalKeepsItsFieldAndMessage) {
  const Refusal r = from_command({live::ErrorCode::not_found, "at_step", "the past holds steps 1 to 9"});
  EXPECT_EQ(r.reason, Reason::not_found);
  EXPECT_EQ(r.field, "at_step");
  EXPECT_EQ(r.message, "the past holds steps 1 to 9");
  EXPECT_EQ(from_command({live::ErrorCode::invalid, "", ""}).reason, Reason::invalid);
  EXPECT_EQ(from_command({live::ErrorCode::conflict, "", ""}).reason, Reason::conflict);
  EXPECT_EQ(from_command({live::ErrorCode::busy, "", ""}).reason, Reason::queue_full) << "a full queue";
  EXPECT_EQ(from_command({live::ErrorCode::stopped, "", ""}).reason, Reason::stopped);
  EXPECT_EQ(from_command({live::ErrorCode::internal, "", ""}).reason, Reason::internal);
}

TEST(Refusal, RefusedCarriesItsRefusal) {
  const Refused e(Reason::conflict, "name", "taken");
  EXPECT_STREQ(e.what(), "taken");
  EXPECT_EQ(e.refusal().reason, Reason::conflict);
  EXPECT_EQ(e.refusal().field, "name");
  const Refused again(e.refusal());
  EXPECT_EQ(again.refusal().message, "taken");
}

}  // namespace
}  // namespace psplab::classroom
