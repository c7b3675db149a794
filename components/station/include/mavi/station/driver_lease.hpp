#pragma once
// One driver at a time (PROTOCOL.md, `control`): the pages connected, and which of them may move
// the robot. The first to take it drives; the others watch until the driver releases it, hands it
// over to a page that is connected, or goes away. Pure: client ids in, decisions out.
#include <cstdint>
#include <optional>
#include <set>
#include <string>

namespace mavi::station {

using ClientId = std::int64_t;

class DriverLease {
 public:
  struct Outcome {
    bool ok = false;
    bool changed = false;  // the driver is another now (everyone is told)
    std::string reason;    // when not ok
  };

  void connect(ClientId id);
  // The page went away: if it drove, nobody drives now (changed).
  Outcome disconnect(ClientId id);

  Outcome take(ClientId id);                      // only while nobody drives
  Outcome release(ClientId id);                   // only the driver
  Outcome hand_over(ClientId from, ClientId to);  // only the driver, to a connected page

  std::optional<ClientId> driver() const { return driver_; }
  bool drives(ClientId id) const { return driver_ == id; }
  const std::set<ClientId>& clients() const { return clients_; }
  // Why `id` may not move the robot ("client 3 drives", "nobody drives: take control first").
  std::string who_drives(ClientId id) const;

 private:
  std::set<ClientId> clients_;
  std::optional<ClientId> driver_;
};

}  // namespace mavi::station
