#include "server/net/static_files.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace psplab::net {
namespace {

namespace fs = std::filesystem;

class StaticFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            (std::string("psplab-static-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "web" / "js");
    std::ofstream(root_ / "web" / "index.html") << "<h1>hi</h1>";
    std::ofstream(root_ / "web" / "js" / "app.mjs") << "export {}";
    std::ofstream(root_ / "secret.txt") << "secret";
    fs::create_symlink(root_ / "secret.txt", root_ / "web" / "link.txt");
  }
  void TearDown() override { fs::remove_all(root_); }
  HttpRequest get(const std::string& path) {
    HttpRequest r;
    r.method = "GET";
    r.path = path;
    return r;
  }
  fs::path root_;
};

TEST_F(StaticFilesTest, ServesWithMimeTypeAndValidators) {
  const StaticFiles files(root_ / "web");
  const auto r = files.serve(get("/js/app.mjs"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(r->body, "export {}");
  std::string etag;
  for (const auto& [name, value] : r->headers)
    if (name == "ETag") etag = value;
  ASSERT_FALSE(etag.empty());
  HttpRequest again = get("/js/app.mjs");
  again.if_none_match = etag;
  const auto cached = files.serve(again);
  ASSERT_TRUE(cached);
  EXPECT_EQ(cached->status, 304);
  EXPECT_TRUE(cached->body.empty());
}

TEST_F(StaticFilesTest, DirectoryServesItsIndex) {
  const auto r = StaticFiles(root_ / "web").serve(get("/"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->content_type, "text/html; charset=utf-8");
}

TEST_F(StaticFilesTest, NoWayOutOfTheFolder) {
  const StaticFiles files(root_ / "web");
  const auto dotdot = files.serve(get("/../secret.txt"));
  ASSERT_TRUE(dotdot);
  EXPECT_EQ(dotdot->status, 400);
  EXPECT_EQ(files.serve(get("/js/../../secret.txt"))->status, 400);
  EXPECT_EQ(files.serve(get("/js\\..\\..\\secret.txt"))->status, 400);
  EXPECT_FALSE(files.serve(get("/link.txt")));                   // a symlink leading outside is not served
  const std::string absolute = (root_ / "secret.txt").string();  // "/tmp/…": served as a path below the folder
  EXPECT_FALSE(files.serve(get(std::string("/").append(absolute))));
  EXPECT_FALSE(files.serve(get("/missing.js")));
}

TEST_F(StaticFilesTest, MissingFolderServesNothing) {
  EXPECT_FALSE(StaticFiles(root_ / "none").serve(get("/index.html")));
}

TEST(MimeType, KnownExtensions) {
  EXPECT_EQ(mime_type("a.html"), "text/html; charset=utf-8");
  EXPECT_EQ(mime_type("a.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(mime_type("a.css"), "text/css; charset=utf-8");
  EXPECT_EQ(mime_type("a.json"), "application/json");
  EXPECT_EQ(mime_type("a.png"), "image/png");
  EXPECT_EQ(mime_type("a.svg"), "image/svg+xml");
  EXPECT_EQ(mime_type("a.wasm"), "application/wasm");
  EXPECT_EQ(mime_type("a.js.map"), "application/json");
  EXPECT_EQ(mime_type("Makefile"), "application/octet-stream");
}

}  // namespace
}  // namespace psplab::net
