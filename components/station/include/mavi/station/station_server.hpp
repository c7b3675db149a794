#pragma once
// The station's HTTP and WebSocket server (PROTOCOL.md "HTTP" and "WebSocket"): static files from
// the web root, the upgrade at /ws with the token and Origin checks, and per page a send queue.
// Boost.Beast and Asio stay in the .cpp (a pimpl): whoever includes this sees no Boost.
//
// One io thread, owned here, does all the networking; the handlers are called on it, and the send
// functions may be called from any thread (they post to it). Each page's queue keeps its text
// messages in order, and binary frames in slots: at most one frame waits per slot (a video stream,
// the map), a newer one replaces it, so a slow page gets fewer pictures, never older ones.
//
// A text frame is read in pieces (read_some): past max_text_bytes the rest of it is read and
// dropped as it comes, so an oversize frame costs no memory and, once it ends, is refused through
// `refused` while the connection stays up (Beast's read_message_max would close it instead).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mavi/station/control_message.hpp"  // kMaxControlBytes
#include "mavi/station/driver_lease.hpp"     // ClientId

namespace mavi::station {

struct ServerOptions {
  std::string address = "127.0.0.1";  // where to listen
  std::uint16_t port = 8080;          // 0: any free port (port() says which)
  std::string token;                  // required on /ws?token=
  std::filesystem::path web_root;
  std::size_t max_text_bytes = kMaxControlBytes;
  std::size_t max_queued_text_bytes = 4 << 20;  // a page that reads nothing is closed past this
  std::string thread_name = "station_net";      // the io thread's, as top and /proc show it
};

// Called on the io thread. A handler left empty is not called.
struct ServerHandlers {
  std::function<void(ClientId)> opened;                // a page is connected (after the upgrade)
  std::function<void(ClientId, std::string)> text;     // a whole text frame, within the limit
  std::function<void(ClientId, std::string)> refused;  // a frame refused unread: why
  std::function<void(ClientId)> closed;                // the page is gone
  std::function<void(const std::string&)> warn;        // something the log should say
};

struct ServerStats {
  std::uint64_t http_requests = 0, upgrades_refused = 0, frames_sent = 0, frames_replaced = 0,
                bytes_sent = 0;
};

class StationServer {
 public:
  StationServer(ServerOptions options, ServerHandlers handlers);
  ~StationServer();  // stop()
  StationServer(const StationServer&) = delete;
  StationServer& operator=(const StationServer&) = delete;

  // Binds and listens (std::runtime_error naming the address when it cannot), then starts the io
  // thread.
  void start();
  // Closes every connection, stops and joins the io thread; idempotent. No handler runs after it.
  void stop();
  std::uint16_t port() const;  // the bound port, after start()
  bool web_root_valid() const;

  // From any thread. To a page that is gone: nothing.
  void send_text(ClientId client, std::string text);
  // Into the page's slot `slot`, replacing a frame that still waits there.
  void send_frame(ClientId client, const std::string& slot,
                  std::shared_ptr<const std::vector<std::uint8_t>> frame);

  ServerStats stats() const;

  struct Impl;  // opaque: Beast's and Asio's types, in the .cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace mavi::station
