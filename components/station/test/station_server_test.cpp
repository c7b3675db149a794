// The station's server against a real client on 127.0.0.1 (a free port): static files and what
// may not be reached, the upgrade's token and Origin checks, an oversize frame then a valid one on
// the same connection, and the newest-first video slots.
#include <gtest/gtest.h>
#include <unistd.h>

#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "mavi/station/station_server.hpp"
#include "ws_test_client.hpp"

namespace mavi::station {
namespace {

namespace fs = std::filesystem;
using testing::http_request;
using testing::WsClient;
using namespace std::chrono_literals;

const std::string kToken = "0123456789abcdef0123456789abcdef";

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// What the handlers saw, for the test thread to wait on.
struct Seen {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::string> texts, refusals;
  std::vector<ClientId> opened, closed;

  template <class Predicate>
  bool wait(Predicate p) {
    std::unique_lock<std::mutex> lock(mutex);
    return cv.wait_for(lock, 3s, p);
  }
};

class StationServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mavi_station_server_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    write_file(dir_ / "web/index.html", "<!doctype html><title>station</title>");
    write_file(dir_ / "web/js/app.js", "export const x = 1;");
    write_file(dir_ / "web/style.css", "body{}");
    write_file(dir_ / "secret.txt", "outside");
    fs::create_symlink(dir_ / "secret.txt", dir_ / "web/escape.txt");
    ServerOptions o;
    o.port = 0;
    o.token = kToken;
    o.web_root = dir_ / "web";
    o.max_text_bytes = 64 * 1024;
    ServerHandlers h;
    h.opened = [this](ClientId c) { record([&] { seen_.opened.push_back(c); }); };
    h.closed = [this](ClientId c) { record([&] { seen_.closed.push_back(c); }); };
    h.text = [this](ClientId c, std::string t) {
      record([&] { seen_.texts.push_back(t); });
      server_->send_text(c, "echo:" + t);  // from the io thread itself, as the station answers time
    };
    h.refused = [this](ClientId c, std::string why) {
      record([&] { seen_.refusals.push_back(why); });
      server_->send_text(c, "refused:" + why);
    };
    server_ = std::make_unique<StationServer>(o, h);
    server_->start();
    port_ = server_->port();
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(dir_);
  }
  template <class F>
  void record(F f) {
    {
      std::lock_guard<std::mutex> lock(seen_.mutex);
      f();
    }
    seen_.cv.notify_all();
  }
  std::string ws_target() const { return "/ws?token=" + kToken; }

  fs::path dir_;
  Seen seen_;
  std::unique_ptr<StationServer> server_;
  std::uint16_t port_ = 0;
};

TEST_F(StationServerTest, ServesTheWebRootsFilesWithTheirTypesAndHeaders) {
  ASSERT_NE(port_, 0);
  const auto index = http_request(port_, "GET", "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.body, "<!doctype html><title>station</title>");
  EXPECT_EQ(index.headers.at("content-type"), "text/html; charset=utf-8");
  EXPECT_EQ(index.headers.at("cache-control"), "no-store");
  EXPECT_EQ(index.headers.at("x-content-type-options"), "nosniff");
  EXPECT_EQ(index.headers.at("content-security-policy"),
            "default-src 'self'; img-src 'self' blob: data:");
  const auto js = http_request(port_, "GET", "/js/app.js?v=2");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.body, "export const x = 1;");
  EXPECT_EQ(js.headers.at("content-type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(http_request(port_, "GET", "/style.css").headers.at("content-type"),
            "text/css; charset=utf-8");
  const auto head = http_request(port_, "HEAD", "/js/app.js");
  EXPECT_EQ(head.status, 200);
  EXPECT_EQ(head.headers.at("content-length"), "19");
  EXPECT_TRUE(head.body.empty());
}

TEST_F(StationServerTest, PathsOutOfTheRootAndMissingFilesAre404) {
  for (const std::string target :
       {"/../secret.txt", "/%2e%2e/secret.txt", "/js/%2E%2E/%2e%2e/secret.txt", "/escape.txt",
        "/js/..%2f..%2fsecret.txt", "/index.html%00.js", "/missing.html", "/%zz", "/js\\..\\..\\x"})
    EXPECT_EQ(http_request(port_, "GET", target).status, 404) << target;
}

TEST_F(StationServerTest, OtherMethodsThanGetAndHeadAre405) {
  const auto post = http_request(port_, "POST", "/index.html");
  EXPECT_EQ(post.status, 405);
  EXPECT_EQ(post.headers.at("allow"), "GET, HEAD");
  EXPECT_EQ(http_request(port_, "DELETE", "/").status, 405);
}

TEST_F(StationServerTest, TheUpgradeNeedsTheTokenAndTheStationsOwnOrigin) {
  WsClient c;
  EXPECT_EQ(c.connect(port_, "/ws"), 403);
  EXPECT_EQ(c.connect(port_, "/ws?token="), 403);
  EXPECT_EQ(c.connect(port_, "/ws?token=" + kToken.substr(0, 31) + "0"), 403);
  EXPECT_EQ(c.connect(port_, "/ws?token=" + kToken + "0"), 403);
  EXPECT_EQ(c.connect(port_, ws_target(), "http://evil.example"), 403);
  EXPECT_EQ(c.connect(port_, ws_target(), "http://127.0.0.1:1"), 403);
  EXPECT_EQ(c.connect(port_, "/other?token=" + kToken), 404);
  EXPECT_EQ(c.connect(port_, ws_target(), "http://127.0.0.1:" + std::to_string(port_)), 101);
  ASSERT_TRUE(seen_.wait([&] { return seen_.opened.size() == 1; }));
  WsClient tool;  // no Origin at all (not a browser): the token suffices
  EXPECT_EQ(tool.connect(port_, ws_target()), 101);
  ASSERT_TRUE(seen_.wait([&] { return seen_.opened.size() == 2; }));
  EXPECT_NE(seen_.opened[0], seen_.opened[1]);
  EXPECT_GE(server_->stats().upgrades_refused, 6u);
}

TEST_F(StationServerTest, AnOversizeFrameIsRefusedAndTheConnectionStaysUp) {
  WsClient c;
  ASSERT_EQ(c.connect(port_, ws_target()), 101);
  c.send_text(std::string(64 * 1024 + 1, 'x'));
  const auto refusal = c.read();
  ASSERT_TRUE(refusal);
  EXPECT_EQ(refusal->data, "refused:the message is 65537 bytes, over the 64 KiB limit");
  c.send_text(std::string(3 << 20, '{'));  // 3 MiB: drained in pieces, never held
  const auto again = c.read();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->data.rfind("refused:the message is 3145728 bytes", 0), 0u) << again->data;
  c.send_text(R"({"type":"time","t0":1})");
  const auto echo = c.read();
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->data, R"(echo:{"type":"time","t0":1})");
  const std::string exactly(64 * 1024, 'y');
  c.send_text(exactly);  // at the limit: passed on
  const auto at_limit = c.read();
  ASSERT_TRUE(at_limit);
  EXPECT_EQ(at_limit->data.size(), 5 + exactly.size());
  c.send_binary("\x01\x02");
  const auto binary = c.read();
  ASSERT_TRUE(binary);
  EXPECT_EQ(binary->data, "refused:binary frames from the page are not accepted");
  EXPECT_TRUE(c.is_open());
}

TEST_F(StationServerTest, ClosingIsReportedOnce) {
  WsClient a, b;
  ASSERT_EQ(a.connect(port_, ws_target()), 101);
  ASSERT_EQ(b.connect(port_, ws_target()), 101);
  ASSERT_TRUE(seen_.wait([&] { return seen_.opened.size() == 2; }));
  a.close();
  b.drop();  // no closing handshake
  ASSERT_TRUE(seen_.wait([&] { return seen_.closed.size() == 2; }));
  std::this_thread::sleep_for(50ms);
  std::lock_guard<std::mutex> lock(seen_.mutex);
  EXPECT_EQ(seen_.closed.size(), 2u);
}

TEST_F(StationServerTest, TextKeepsItsOrderAndAWaitingFrameIsReplacedByANewerOne) {
  WsClient c;
  ASSERT_EQ(c.connect(port_, ws_target()), 101);
  ASSERT_TRUE(seen_.wait([&] { return seen_.opened.size() == 1; }));
  const ClientId id = seen_.opened[0];
  // Big frames into one slot faster than loopback drains them: the client sees a strictly
  // increasing subset, ending with the last.
  const int kFrames = 30;
  for (int i = 0; i < kFrames; ++i) {
    auto f = std::make_shared<std::vector<std::uint8_t>>(2 << 20, static_cast<std::uint8_t>(i));
    server_->send_frame(id, "video", f);
  }
  for (int i = 0; i < 5; ++i) server_->send_text(id, "t" + std::to_string(i));
  std::this_thread::sleep_for(200ms);  // not read yet: the socket's buffers fill, frames wait
  std::vector<int> frames;
  std::vector<std::string> texts;
  while (frames.empty() || frames.back() != kFrames - 1 || texts.size() < 5) {
    const auto m = c.read(5s);
    ASSERT_TRUE(m) << "stalled after " << frames.size() << " frames";
    if (m->binary)
      frames.push_back(static_cast<unsigned char>(m->data.at(0)));
    else
      texts.push_back(m->data);
  }
  EXPECT_EQ(texts, (std::vector<std::string>{"t0", "t1", "t2", "t3", "t4"}));
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_GT(frames[i], frames[i - 1]);
  EXPECT_LT(frames.size(), static_cast<std::size_t>(kFrames)) << "no frame was replaced";
  EXPECT_GT(server_->stats().frames_replaced, 0u);
}

TEST_F(StationServerTest, StopClosesThePagesAndCallsNoHandlerAfter) {
  WsClient c;
  ASSERT_EQ(c.connect(port_, ws_target()), 101);
  ASSERT_TRUE(seen_.wait([&] { return seen_.opened.size() == 1; }));
  server_->stop();
  EXPECT_FALSE(c.read(2s));  // the connection ends
  std::lock_guard<std::mutex> lock(seen_.mutex);
  EXPECT_TRUE(seen_.closed.empty());
}

TEST(StationServer, AnAddressInUseIsAClearError) {
  ServerOptions o;
  o.port = 0;
  o.token = kToken;
  StationServer first(o, {});
  first.start();
  o.port = first.port();
  StationServer second(o, {});
  try {
    second.start();
    FAIL() << "bound twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:"), std::string::npos)
        << e.what();
  }
  o.address = "not-an-address";
  EXPECT_THROW(StationServer(o, {}), std::invalid_argument) << "refused when built";
}

}  // namespace
}  // namespace mavi::station
