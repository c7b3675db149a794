#pragma once
// A real client for the station's tests (Boost.Beast, in its .cpp): HTTP requests and a WebSocket,
// on 127.0.0.1, every read with a time limit so that a test fails instead of hanging.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mavi::station::testing {

struct HttpReply {
  int status = 0;
  std::map<std::string, std::string> headers;  // names lowercased
  std::string body;
};

// One request on a connection of its own; `target` is sent as given (raw bytes, no encoding).
HttpReply http_request(std::uint16_t port, const std::string& method, const std::string& target,
                       const std::map<std::string, std::string>& headers = {});

struct WsMessage {
  bool binary = false;
  std::string data;
};

class WsClient {
 public:
  WsClient();
  ~WsClient();
  // The upgrade: 101 on success (the client is then open), else the refusal's HTTP status.
  int connect(std::uint16_t port, const std::string& target,
              const std::optional<std::string>& origin = std::nullopt);
  void send_text(const std::string& text);
  void send_binary(const std::string& data);
  // The next message, or nullopt when none came within `timeout` or the connection ended.
  std::optional<WsMessage> read(std::chrono::milliseconds timeout = std::chrono::seconds(3));
  // The next text message of JSON type `type`, skipping others (binary frames too).
  std::optional<std::string> read_type(const std::string& type,
                                       std::chrono::milliseconds timeout = std::chrono::seconds(3));
  void close();
  void drop();  // the TCP connection cut, no closing handshake (a tab killed)
  bool is_open() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mavi::station::testing
