// The web root on a temporary directory: what resolves, and every way out refused (`..`, encoded
// or not, an encoded slash or NUL, a symlink out of the root, a sibling whose name starts like
// the root's).
#include "mavi/station/web_root.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace mavi::station {
namespace {

namespace fs = std::filesystem;

class WebRootTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mavi_web_root_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "web/js");
    fs::create_directories(dir_ / "web/docs");
    fs::create_directories(dir_ / "web2");
    std::ofstream(dir_ / "web/index.html") << "index";
    std::ofstream(dir_ / "web/js/app.js") << "js";
    std::ofstream(dir_ / "web/docs/index.html") << "docs";
    std::ofstream(dir_ / "web/a b.css") << "css";
    std::ofstream(dir_ / "web2/x.html") << "sibling";
    std::ofstream(dir_ / "secret") << "secret";
    fs::create_symlink(dir_ / "secret", dir_ / "web/out");
    fs::create_symlink(dir_ / "web2", dir_ / "web/sib");
    fs::create_symlink(dir_ / "web/js/app.js", dir_ / "web/inside.js");
    fs::create_directory_symlink(dir_, dir_ / "web/up");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(WebRootTest, ResolvesFilesAndIndexes) {
  const WebRoot root(dir_ / "web");
  ASSERT_TRUE(root.valid());
  const fs::path web = fs::canonical(dir_ / "web");
  EXPECT_EQ(root.resolve("/"), web / "index.html");
  EXPECT_EQ(root.resolve("/index.html"), web / "index.html");
  EXPECT_EQ(root.resolve("/js/app.js"), web / "js/app.js");
  EXPECT_EQ(root.resolve("/js/app.js?v=3#top"), web / "js/app.js");
  EXPECT_EQ(root.resolve("//js/./app.js"), web / "js/app.js");
  EXPECT_EQ(root.resolve("/docs/"), web / "docs/index.html");
  EXPECT_EQ(root.resolve("/docs"), web / "docs/index.html");
  EXPECT_EQ(root.resolve("/a%20b.css"), web / "a b.css");
  EXPECT_EQ(root.resolve("/inside.js"), web / "js/app.js") << "a symlink within the root is fine";
}

TEST_F(WebRootTest, RefusesEveryWayOut) {
  const WebRoot root(dir_ / "web");
  for (const std::string target : {"",
                                   "index.html",
                                   "/..",
                                   "/../secret",
                                   "/js/../../secret",
                                   "/%2e%2e/secret",
                                   "/%2E%2E/secret",
                                   "/.%2e/secret",
                                   "/js%2f..%2f..%2fsecret",
                                   "/out",
                                   "/sib/x.html",
                                   "/up/secret",
                                   "/up/web2/x.html",
                                   "/index.html%00",
                                   "/%00",
                                   "/js\\..\\..\\secret",
                                   "/%",
                                   "/%4",
                                   "/%zz",
                                   "/missing",
                                   "/js/missing.js",
                                   "/js"})
    EXPECT_FALSE(root.resolve(target))
        << "'" << target << "' -> " << root.resolve(target)->string();
}

TEST_F(WebRootTest, AMissingRootServesNothing) {
  const WebRoot root(dir_ / "nothing");
  EXPECT_FALSE(root.valid());
  EXPECT_FALSE(root.resolve("/"));
}

TEST_F(WebRootTest, ARootReachedThroughASymlinkWorks) {
  fs::create_directory_symlink(dir_ / "web", dir_ / "link");
  const WebRoot root(dir_ / "link");
  ASSERT_TRUE(root.valid());
  EXPECT_EQ(root.resolve("/js/app.js"), fs::canonical(dir_ / "web/js/app.js"));
  EXPECT_FALSE(root.resolve("/out"));
}

TEST(PercentDecode, DecodesEscapesAndRefusesBadOnes) {
  EXPECT_EQ(percent_decode("a%20b%2Fc%2f"), "a b/c/");
  EXPECT_EQ(percent_decode("plus+stays"), "plus+stays");
  EXPECT_EQ(percent_decode(""), "");
  EXPECT_FALSE(percent_decode("%"));
  EXPECT_FALSE(percent_decode("ab%4"));
  EXPECT_FALSE(percent_decode("%g0"));
  EXPECT_EQ(percent_decode("%00")->size(), 1u);
}

TEST(QueryValue, FindsTheKeyDecoded) {
  EXPECT_EQ(query_value("token=abc", "token"), "abc");
  EXPECT_EQ(query_value("x=1&token=a%2Db&y", "token"), "a-b");
  EXPECT_EQ(query_value("tokens=1&token", "token"), "");
  EXPECT_FALSE(query_value("x=1&tok=2", "token"));
  EXPECT_FALSE(query_value("", "token"));
  EXPECT_FALSE(query_value("token=%zz", "token"));
}

TEST(ContentType, ByExtension) {
  EXPECT_EQ(content_type("a/index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(content_type("m.mjs"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type("m.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type("s.css"), "text/css; charset=utf-8");
  EXPECT_EQ(content_type("i.png"), "image/png");
  EXPECT_EQ(content_type("i.svg"), "image/svg+xml");
  EXPECT_EQ(content_type("d.json"), "application/json");
  EXPECT_EQ(content_type("favicon.ico"), "image/x-icon");
  EXPECT_EQ(content_type("archive.tar"), "application/octet-stream");
  EXPECT_EQ(content_type("README"), "application/octet-stream");
}

}  // namespace
}  // namespace mavi::station
