#include "mavi/station/driver_lease.hpp"

namespace mavi::station {

void DriverLease::connect(ClientId id) { clients_.insert(id); }

DriverLease::Outcome DriverLease::disconnect(ClientId id) {
  clients_.erase(id);
  if (driver_ != id) return {.ok = true};
  driver_.reset();
  return {.ok = true, .changed = true};
}

DriverLease::Outcome DriverLease::take(ClientId id) {
  if (!clients_.count(id)) return {.reason = "not connected"};
  if (driver_ == id) return {.ok = true};
  if (driver_) return {.reason = who_drives(id) + ": ask for a hand-over"};
  driver_ = id;
  return {.ok = true, .changed = true};
}

DriverLease::Outcome DriverLease::release(ClientId id) {
  if (driver_ != id) return {.reason = "only the driver may release control; " + who_drives(id)};
  driver_.reset();
  return {.ok = true, .changed = true};
}

DriverLease::Outcome DriverLease::hand_over(ClientId from, ClientId to) {
  if (driver_ != from)
    return {.reason = "only the driver may hand control over; " + who_drives(from)};
  if (!clients_.count(to)) return {.reason = "no client " + std::to_string(to) + " is connected"};
  if (to == from) return {.ok = true};
  driver_ = to;
  return {.ok = true, .changed = true};
}

std::string DriverLease::who_drives(ClientId id) const {
  if (!driver_) return "nobody drives: take control first";
  if (*driver_ == id) return "you drive";
  return "client " + std::to_string(*driver_) + " drives";
}

}  // namespace mavi::station
