#include "server/net/library_routes.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab::net {
namespace {

std::string refusal(const nlohmann::json& value) {
  try {
    library_entry_name(value, "name");
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "name");
    return e.reason();
  }
  return "";
}

TEST(LibraryRoutes, OwnsTheLibraryPathsOnly) {
  EXPECT_TRUE(LibraryRoutes::owns("/api/v1/library"));
  EXPECT_TRUE(LibraryRoutes::owns("/api/v1/library/runs/3/file"));
  EXPECT_FALSE(LibraryRoutes::owns("/api/v1/libraryx"));
  EXPECT_FALSE(LibraryRoutes::owns("/api/v1/sessions"));
}

TEST(LibraryRoutes, EachPathAnswersItsMethods) {
  EXPECT_EQ(LibraryRoutes::allowed_methods("/api/v1/library"), "GET, HEAD");
  for (const std::string kind : {"runs", "rules", "sessions"}) {
    const std::string base = "/api/v1/library/" + kind;
    EXPECT_EQ(LibraryRoutes::allowed_methods(base), "GET, HEAD, POST");
    EXPECT_EQ(LibraryRoutes::allowed_methods(base + "/7"), "GET, HEAD, PATCH, DELETE");
    EXPECT_EQ(LibraryRoutes::allowed_methods(base + "/7/file"), "GET, HEAD");
    EXPECT_EQ(LibraryRoutes::allowed_methods(base + "/7/load"), "POST");
    EXPECT_EQ(LibraryRoutes::allowed_methods(base + "/7/other"), "");
    EXPECT_EQ(LibraryRoutes::allowed_methods(base + "/7/file/more"), "");
  }
  EXPECT_EQ(LibraryRoutes::allowed_methods("/api/v1/library/challenges"), "");
}

TEST(LibraryRoutes, ANameIsOneToEightyCharactersWithoutControlCharacters) {
  EXPECT_EQ(library_entry_name("lesson 1", "name"), "lesson 1");
  const std::string eighty_umlauts = [] {
    std::string s;
    for (int k = 0; k < 80; ++k) s += "\xC3\xBC";  // ü: two bytes, one character
    return s;
  }();
  EXPECT_EQ(library_entry_name(eighty_umlauts, "name"), eighty_umlauts);
  EXPECT_NE(refusal(eighty_umlauts + "u"), "");
  EXPECT_EQ(refusal(std::string(81, 'x')), "must be a string of 1 to 80 characters");
  EXPECT_EQ(refusal(""), "must be a string of 1 to 80 characters");
  EXPECT_EQ(refusal(3), "must be a string of 1 to 80 characters");
  EXPECT_EQ(refusal(nullptr), "must be a string of 1 to 80 characters");
  EXPECT_EQ(refusal("tab\there"), "must not hold control characters");
  EXPECT_EQ(refusal("del\x7f"), "must not hold control characters");
}

}  // namespace
}  // namespace psplab::net
