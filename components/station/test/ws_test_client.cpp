#include "ws_test_client.hpp"

#include <utility>  // before Asio: 1.74's awaitable.hpp uses std::exchange unincluded

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <stdexcept>

namespace mavi::station::testing {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

HttpReply http_request(std::uint16_t port, const std::string& method, const std::string& target,
                       const std::map<std::string, std::string>& headers) {
  asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req{http::string_to_verb(method), target, 11};
  req.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  for (const auto& [k, v] : headers) req.set(k, v);
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.skip(method == "HEAD");  // a HEAD reply has a length but no body
  http::read(stream, buffer, parser);
  const auto& res = parser.get();
  HttpReply r;
  r.status = static_cast<int>(res.result_int());
  for (const auto& f : res) {
    std::string name(f.name_string());
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    r.headers[name] = std::string(f.value());
  }
  r.body = res.body();
  beast::error_code ec;
  stream.socket().shutdown(tcp::socket::shutdown_both, ec);
  return r;
}

struct WsClient::Impl {
  asio::io_context ioc;
  std::optional<websocket::stream<beast::tcp_stream>> ws;
  beast::flat_buffer buffer;
  bool reading = false, done = false;
  beast::error_code result;
};

WsClient::WsClient() : impl_(std::make_unique<Impl>()) {}
WsClient::~WsClient() { drop(); }

int WsClient::connect(std::uint16_t port, const std::string& target,
                      const std::optional<std::string>& origin) {
  impl_->ws.emplace(impl_->ioc);
  beast::get_lowest_layer(*impl_->ws)
      .connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  impl_->ws->set_option(websocket::stream_base::decorator([origin](websocket::request_type& req) {
    if (origin) req.set(http::field::origin, *origin);
  }));
  websocket::response_type res;
  beast::error_code ec;
  impl_->ws->handshake(res, "127.0.0.1:" + std::to_string(port), target, ec);
  if (ec) {
    impl_->ws.reset();
    // Beast's handshake keeps a refusal's response to itself: the same upgrade once more by hand,
    // to read the status the station refuses it with.
    std::map<std::string, std::string> upgrade = {
        {"Connection", "Upgrade"},
        {"Upgrade", "websocket"},
        {"Sec-WebSocket-Version", "13"},
        {"Sec-WebSocket-Key", "dGhlIHNhbXBsZSBub25jZQ=="}};
    if (origin) upgrade["Origin"] = *origin;
    return http_request(port, "GET", target, upgrade).status;
  }
  return 101;
}

void WsClient::send_text(const std::string& text) {
  if (!impl_->ws) return;
  impl_->ws->text(true);
  impl_->ws->write(asio::buffer(text));
}

void WsClient::send_binary(const std::string& data) {
  if (!impl_->ws) return;
  impl_->ws->binary(true);
  impl_->ws->write(asio::buffer(data));
}

std::optional<WsMessage> WsClient::read(std::chrono::milliseconds timeout) {
  if (!impl_->ws) return std::nullopt;
  // One read stays outstanding across calls: a read that timed out is waited for again by the
  // next call (cancelling a websocket read would leave the stream unusable).
  if (!impl_->reading) {
    impl_->reading = true;
    impl_->done = false;
    impl_->buffer.clear();
    impl_->ws->async_read(impl_->buffer, [impl = impl_.get()](beast::error_code ec, std::size_t) {
      impl->done = true;
      impl->result = ec;
    });
  }
  impl_->ioc.restart();
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!impl_->done && std::chrono::steady_clock::now() < until) impl_->ioc.run_one_until(until);
  if (!impl_->done) return std::nullopt;
  impl_->reading = false;
  if (impl_->result) {
    impl_->ws.reset();
    return std::nullopt;
  }
  return WsMessage{impl_->ws->got_binary(), beast::buffers_to_string(impl_->buffer.data())};
}

std::optional<std::string> WsClient::read_type(const std::string& type,
                                               std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  const std::string key = "\"type\":\"" + type + "\"";
  while (std::chrono::steady_clock::now() < until) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    const auto m = read(std::max(left, std::chrono::milliseconds(1)));
    if (!m) return std::nullopt;
    if (!m->binary && m->data.find(key) != std::string::npos) return m->data;
  }
  return std::nullopt;
}

void WsClient::close() {
  if (!impl_->ws) return;
  // The closing handshake, asynchronously: a read may be outstanding, and it ends with it.
  impl_->ws->async_close(websocket::close_code::normal, [](beast::error_code) {});
  impl_->ioc.restart();
  impl_->ioc.run_for(std::chrono::seconds(2));
  impl_->reading = false;
  impl_->ws.reset();
}

void WsClient::drop() {
  if (!impl_->ws) return;
  beast::error_code ec;
  beast::get_lowest_layer(*impl_->ws).socket().close(ec);
  impl_->ioc.restart();
  impl_->ioc.poll();  // the outstanding read, if any, ends (aborted)
  impl_->reading = false;
  impl_->ws.reset();
}

bool WsClient::is_open() const { return impl_->ws.has_value(); }

}  // namespace mavi::station::testing
