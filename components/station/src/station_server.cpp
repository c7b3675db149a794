#include "mavi/station/station_server.hpp"

#include <pthread.h>

#include <atomic>
#include <utility>  // before Asio: 1.74's awaitable.hpp uses std::exchange unincluded

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "mavi/station/token.hpp"
#include "mavi/station/web_root.hpp"

namespace mavi::station {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;

namespace {

constexpr std::size_t kReadChunk = 16 * 1024;  // one read_some of a WebSocket frame at most

using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

Response plain(const Request& req, http::status status, std::string text) {
  Response res{status, req.version()};
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.keep_alive(req.keep_alive());
  res.body() = std::move(text);
  res.prepare_payload();
  return res;
}

}  // namespace

class WsSession;

struct StationServer::Impl {
  Impl(ServerOptions o, ServerHandlers h)
      : options(std::move(o)), handlers(std::move(h)), web_root(options.web_root) {}

  void warn(const std::string& what) const {
    if (handlers.warn) handlers.warn(what);
  }
  void do_accept();
  Response serve_file(const Request& req) const;
  // Empty: the upgrade may go on; else why it is refused (403).
  std::string check_upgrade(const Request& req) const;

  ClientId add(const std::shared_ptr<WsSession>& session) {
    const ClientId id = next_id++;
    sessions[id] = session;
    return id;
  }

  const ServerOptions options;
  const ServerHandlers handlers;
  const WebRoot web_root;
  asio::io_context ioc{1};
  std::optional<tcp::acceptor> acceptor;
  std::thread thread;
  std::atomic<std::uint16_t> port{0};
  bool running = false;
  // Io thread only.
  ClientId next_id = 1;
  std::map<ClientId, std::weak_ptr<WsSession>> sessions;
  // Counters, read from any thread.
  std::atomic<std::uint64_t> http_requests{0}, upgrades_refused{0}, frames_sent{0},
      frames_replaced{0}, bytes_sent{0};
};

// One page's WebSocket: reads its frames in pieces, writes its queue one message at a time.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, StationServer::Impl& server)
      : ws_(std::move(socket)), server_(server) {}

  void accept(Request req) {
    // Pings a silent page every 5 s and drops it after 10 s without an answer: a page whose link
    // is cut must not keep its place (or its drive) until TCP gives up.
    websocket::stream_base::timeout t;
    t.handshake_timeout = 10s;
    t.idle_timeout = 10s;
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.read_message_max(0);  // no limit here: oversize text is drained and refused below
    ws_.auto_fragment(false);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->id_ = self->server_.add(self);
      if (self->server_.handlers.opened) self->server_.handlers.opened(self->id_);
      self->read();
    });
  }

  void queue_text(std::string text) {
    if (closed_) return;
    queued_text_bytes_ += text.size();
    if (queued_text_bytes_ > server_.options.max_queued_text_bytes) {
      server_.warn("client " + std::to_string(id_) + " reads nothing (" +
                   std::to_string(queued_text_bytes_) + " bytes queued): closed");
      close();
      return;
    }
    texts_.push_back(std::move(text));
    write_next();
  }

  void queue_frame(const std::string& slot, std::shared_ptr<const std::vector<std::uint8_t>> f) {
    if (closed_) return;
    auto [it, inserted] = slots_.try_emplace(slot);
    if (inserted)
      slot_order_.push_back(slot);
    else
      ++server_.frames_replaced;  // a newer picture replaces the one that still waited
    it->second = std::move(f);
    write_next();
  }

  // At the server's stop: the socket closed, no handler called.
  void abort() {
    closed_ = true;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

  void close() {
    if (closed_) return;
    ws_.async_close(websocket::close_code::going_away,
                    [self = shared_from_this()](beast::error_code) {});
    gone();
  }

 private:
  void read() {
    ws_.async_read_some(
        buffer_, kReadChunk,
        [self = shared_from_this()](beast::error_code ec, std::size_t n) { self->on_read(ec, n); });
  }

  void on_read(beast::error_code ec, std::size_t n) {
    if (ec) {
      gone();
      return;
    }
    message_bytes_ += n;
    if (message_bytes_ > server_.options.max_text_bytes) buffer_.clear();  // drained, dropped
    if (ws_.is_message_done()) {
      const auto& h = server_.handlers;
      if (ws_.got_binary()) {
        if (h.refused) h.refused(id_, "binary frames from the page are not accepted");
      } else if (message_bytes_ > server_.options.max_text_bytes) {
        if (h.refused)
          h.refused(id_, "the message is " + std::to_string(message_bytes_) + " bytes, over the " +
                             std::to_string(server_.options.max_text_bytes / 1024) + " KiB limit");
      } else if (h.text) {
        h.text(id_, beast::buffers_to_string(buffer_.data()));
      }
      buffer_.clear();
      message_bytes_ = 0;
    }
    read();
  }

  void write_next() {
    if (writing_ || closed_) return;
    if (!texts_.empty()) {
      current_text_ = std::move(texts_.front());
      texts_.pop_front();
      queued_text_bytes_ -= current_text_.size();
      ws_.text(true);
      write(asio::buffer(current_text_));
    } else if (!slot_order_.empty()) {
      const std::string slot = std::move(slot_order_.front());
      slot_order_.pop_front();
      const auto it = slots_.find(slot);
      current_frame_ = std::move(it->second);
      slots_.erase(it);
      ws_.binary(true);
      write(asio::buffer(*current_frame_));
    }
  }

  void write(asio::const_buffer b) {
    writing_ = true;
    ws_.async_write(b, [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      self->writing_ = false;
      self->current_frame_.reset();
      if (ec) {
        self->gone();
        return;
      }
      ++self->server_.frames_sent;
      self->server_.bytes_sent += n;
      self->write_next();
    });
  }

  // Once, whichever way the page went.
  void gone() {
    if (closed_) return;
    closed_ = true;
    texts_.clear();
    slots_.clear();
    slot_order_.clear();
    if (id_ == 0) return;  // never opened
    server_.sessions.erase(id_);
    if (server_.handlers.closed) server_.handlers.closed(id_);
  }

  websocket::stream<beast::tcp_stream> ws_;
  StationServer::Impl& server_;
  ClientId id_ = 0;
  beast::flat_buffer buffer_;
  std::size_t message_bytes_ = 0;
  bool closed_ = false, writing_ = false;
  std::deque<std::string> texts_;
  std::size_t queued_text_bytes_ = 0;
  std::map<std::string, std::shared_ptr<const std::vector<std::uint8_t>>> slots_;
  std::deque<std::string> slot_order_;  // the slots that wait, oldest first
  std::string current_text_;
  std::shared_ptr<const std::vector<std::uint8_t>> current_frame_;
};

// One HTTP connection: requests in turn, until one upgrades it to a WebSocket or it ends.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, StationServer::Impl& server)
      : stream_(std::move(socket)), server_(server) {}

  void read() {
    parser_.emplace();
    parser_->header_limit(16 * 1024);
    parser_->body_limit(64 * 1024);
    stream_.expires_after(30s);
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream) {
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      return;
    }
    if (ec) return;
    ++server_.http_requests;
    Request req = parser_->release();
    if (websocket::is_upgrade(req)) {
      const std::string why = server_.check_upgrade(req);
      if (why.empty()) {
        stream_.expires_never();
        std::make_shared<WsSession>(stream_.release_socket(), server_)->accept(std::move(req));
        return;
      }
      ++server_.upgrades_refused;
      const bool elsewhere = why == "not found";
      Response res =
          plain(req, elsewhere ? http::status::not_found : http::status::forbidden, why + "\n");
      res.keep_alive(false);
      respond(std::move(res));
      return;
    }
    respond(server_.serve_file(req));
  }

  void respond(Response res) {
    auto shared = std::make_shared<Response>(std::move(res));
    http::async_write(stream_, *shared,
                      [self = shared_from_this(), shared](beast::error_code ec, std::size_t) {
                        if (ec) return;
                        if (!shared->keep_alive()) {
                          self->stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
                          return;
                        }
                        self->read();
                      });
  }

  beast::tcp_stream stream_;
  StationServer::Impl& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void StationServer::Impl::do_accept() {
  acceptor->async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;  // stopping
    if (!ec) {
      socket.set_option(tcp::no_delay(true), ec);  // a drive command must not wait for Nagle
      std::make_shared<HttpSession>(std::move(socket), *this)->read();
    }
    do_accept();
  });
}

std::string StationServer::Impl::check_upgrade(const Request& req) const {
  const std::string_view target(req.target().data(), req.target().size());
  const std::size_t q = target.find('?');
  if (target.substr(0, q) != "/ws") return "not found";
  const auto token =
      q == std::string_view::npos ? std::nullopt : query_value(target.substr(q + 1), "token");
  if (!token || !tokens_equal(*token, options.token)) return "forbidden: a missing or wrong token";
  // Another site's page in the user's browser would send its own Origin: refused. Tools that send
  // none (no browser) are let through on the token alone.
  const auto origin = req.find(http::field::origin);
  if (origin != req.end()) {
    const auto host = req.find(http::field::host);
    const std::string expected =
        host == req.end() ? std::string() : "http://" + std::string(host->value());
    if (host == req.end() || std::string(origin->value()) != expected)
      return "forbidden: Origin '" + std::string(origin->value()) + "' is not " +
             (expected.empty() ? std::string("this station") : expected);
  }
  return {};
}

Response StationServer::Impl::serve_file(const Request& req) const {
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    Response res = plain(req, http::status::method_not_allowed, "only GET and HEAD\n");
    res.set(http::field::allow, "GET, HEAD");
    return res;
  }
  const std::string_view target(req.target().data(), req.target().size());
  const auto file = web_root.resolve(target);
  if (!file) return plain(req, http::status::not_found, "not found\n");
  std::ifstream in(*file, std::ios::binary);
  if (!in.is_open()) return plain(req, http::status::not_found, "not found\n");
  std::ostringstream content;
  content << in.rdbuf();
  std::string body = std::move(content).str();
  Response res{http::status::ok, req.version()};
  res.set(http::field::content_type, std::string(content_type(*file)));
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("Content-Security-Policy", "default-src 'self'; img-src 'self' blob: data:");
  res.keep_alive(req.keep_alive());
  const std::size_t size = body.size();
  if (req.method() == http::verb::get) res.body() = std::move(body);
  res.prepare_payload();
  if (req.method() == http::verb::head) res.content_length(size);
  return res;
}

StationServer::StationServer(ServerOptions options, ServerHandlers handlers)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(handlers))) {
  if (impl_->options.token.empty())
    throw std::invalid_argument("the station's server needs a token");
  beast::error_code ec;
  asio::ip::make_address(impl_->options.address, ec);
  if (ec)
    throw std::invalid_argument("address '" + impl_->options.address +
                                "' is no IP address (127.0.0.1, 0.0.0.0, ::1, ...)");
}

StationServer::~StationServer() { stop(); }

void StationServer::start() {
  if (impl_->running) return;
  beast::error_code ec;
  const auto address = asio::ip::make_address(impl_->options.address);  // checked when built
  const tcp::endpoint endpoint(address, impl_->options.port);
  tcp::acceptor acceptor(impl_->ioc);
  acceptor.open(endpoint.protocol(), ec);
  if (!ec) acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + impl_->options.address + ":" +
                             std::to_string(impl_->options.port) + ": " + ec.message());
  impl_->port = acceptor.local_endpoint().port();
  impl_->acceptor.emplace(std::move(acceptor));
  impl_->do_accept();
  impl_->running = true;
  impl_->thread = std::thread([this] { impl_->ioc.run(); });
  pthread_setname_np(impl_->thread.native_handle(),
                     impl_->options.thread_name.substr(0, 15).c_str());
}

void StationServer::stop() {
  if (!impl_->running) return;
  impl_->running = false;
  asio::post(impl_->ioc, [impl = impl_.get()] {
    beast::error_code ec;
    impl->acceptor->close(ec);
    // Every page's socket closed at once, with no handler run after: the pages see the station go.
    for (auto& [id, weak] : impl->sessions)
      if (const auto s = weak.lock()) s->abort();
    impl->sessions.clear();
    impl->ioc.stop();
  });
  impl_->thread.join();
}

std::uint16_t StationServer::port() const { return impl_->port; }

bool StationServer::web_root_valid() const { return impl_->web_root.valid(); }

void StationServer::send_text(ClientId client, std::string text) {
  asio::post(impl_->ioc, [impl = impl_.get(), client, text = std::move(text)]() mutable {
    const auto it = impl->sessions.find(client);
    if (it == impl->sessions.end()) return;
    if (const auto s = it->second.lock()) s->queue_text(std::move(text));
  });
}

void StationServer::send_frame(ClientId client, const std::string& slot,
                               std::shared_ptr<const std::vector<std::uint8_t>> frame) {
  asio::post(impl_->ioc, [impl = impl_.get(), client, slot, frame = std::move(frame)]() mutable {
    const auto it = impl->sessions.find(client);
    if (it == impl->sessions.end()) return;
    if (const auto s = it->second.lock()) s->queue_frame(slot, std::move(frame));
  });
}

ServerStats StationServer::stats() const {
  ServerStats s;
  s.http_requests = impl_->http_requests;
  s.upgrades_refused = impl_->upgrades_refused;
  s.frames_sent = impl_->frames_sent;
  s.frames_replaced = impl_->frames_replaced;
  s.bytes_sent = impl_->bytes_sent;
  return s;
}

}  // namespace mavi::station
