#include "server/store/token_hash.hpp"

#include <gtest/gtest.h>

#include <string>

namespace psplab::store {
namespace {

// FIPS 180-4 examples and the NIST CAVS short and long messages.
TEST(TokenHash, MatchesTheStandardsTestVectors) {
  EXPECT_EQ(token_hash(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(token_hash("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(token_hash("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(token_hash(std::string(1'000'000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(TokenHash, PaddingBoundariesGiveDistinctDigests) {  // 55, 56 and 64 bytes cross a block edge
  const std::string h55 = token_hash(std::string(55, 'x')), h56 = token_hash(std::string(56, 'x'));
  const std::string h64 = token_hash(std::string(64, 'x'));
  EXPECT_NE(h55, h56);
  EXPECT_NE(h56, h64);
  EXPECT_EQ(h64.size(), 64u);
  EXPECT_EQ(token_hash(std::string(56, 'x')), h56);
}

}  // namespace
}  // namespace psplab::store
