// The class code against guessing, on a clock the test sets: the code's alphabet, how a typed code
// is read, and the per-address backoff after the free wrong codes.
#include "server/classroom/code_guard.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

namespace psplab::classroom {
namespace {

using namespace std::chrono_literals;
using Clock = CodeGuard::Clock;

constexpr std::string_view kCode = "7K3MQ9XW2D";

TEST(ClassCode, IsTenCharactersOfCrockfordsBase32) {
  const std::string a = generate_class_code(), b = generate_class_code();
  EXPECT_EQ(a.size(), kClassCodeLength);
  EXPECT_EQ(a.find_first_not_of(kClassCodeAlphabet), std::string::npos) << a;
  EXPECT_NE(a, b);
  for (const char c : std::string_view("ILOU")) EXPECT_EQ(kClassCodeAlphabet.find(c), std::string_view::npos) << c;
}

TEST(ClassCode, IsReadForgivingly) {
  EXPECT_EQ(normalise_class_code("7k3m-q9xw 2d"), kCode);
  EXPECT_EQ(normalise_class_code("iIlLoO"), "111100");
  EXPECT_EQ(normalise_class_code(" - "), "");
}

class CodeGuardTest : public ::testing::Test {
 protected:
  CodeGuard::Verdict check(std::string_view typed, std::string_view address = "10.0.0.1") {
    return guard_.check(address, typed, kCode, now_);
  }
  /// The free wrong codes of `address`, all refused without a wait.
  void use_the_free_tries(std::string_view address = "10.0.0.1") {
    for (int k = 0; k < kFreeWrongCodes; ++k) {
      const CodeGuard::Verdict v = check("WRONGCODE0", address);
      EXPECT_FALSE(v.right);
      EXPECT_EQ(v.retry_after, Clock::duration{}) << "free try " << k + 1;
    }
  }

  CodeGuard guard_;
  Clock::time_point now_ = Clock::now();
};

TEST_F(CodeGuardTest, TheRightCodeInAnySpellingIsRight) {
  EXPECT_TRUE(check(kCode).right);
  EXPECT_TRUE(check("7k3m-q9xw-2d").right);
  EXPECT_TRUE(guard_.check("10.0.0.1", "C0DE42", "c0de42", now_).right) << "a stored code in its own spelling";
  EXPECT_FALSE(check("7K3MQ9XW2").right);
  EXPECT_EQ(guard_.figures().wrong, 1u);
}

TEST_F(CodeGuardTest, AfterTheFreeWrongCodesEachOneLocksTheAddressOutTwiceAsLong) {
  use_the_free_tries();
  CodeGuard::Verdict v = check("WRONGCODE0");
  EXPECT_FALSE(v.right);
  EXPECT_EQ(v.retry_after, Clock::duration(1s));
  now_ += 500ms;
  v = check(kCode);
  EXPECT_FALSE(v.right) << "even the right code, while locked out";
  EXPECT_EQ(v.retry_after, Clock::duration(500ms));
  EXPECT_TRUE(check(kCode, "10.0.0.2").right) << "another address is not";
  now_ += 600ms;
  EXPECT_EQ(check("WRONGCODE0").retry_after, Clock::duration(2s));
  now_ += 2s;
  EXPECT_EQ(check("WRONGCODE0").retry_after, Clock::duration(4s));
  const CodeFigures figures = guard_.figures();
  EXPECT_EQ(figures.wrong, 8u);
  EXPECT_EQ(figures.backed_off, 1u);
}

TEST_F(CodeGuardTest, TheBackoffStopsAtItsMostAndTheRightCodeForgivesTheAddress) {
  use_the_free_tries();
  Clock::duration last{};
  for (int k = 0; k < 12; ++k) {
    last = check("WRONGCODE0").retry_after;
    now_ += last;
  }
  EXPECT_EQ(last, Clock::duration(kMaxCodeBackoff));
  EXPECT_TRUE(check(kCode).right);
  use_the_free_tries();  // free again
}

TEST_F(CodeGuardTest, AnAddressQuietForLongIsForgotten) {
  use_the_free_tries();
  now_ += kForgetAfter + 1s;
  use_the_free_tries();
}

}  // namespace
}  // namespace psplab::classroom
