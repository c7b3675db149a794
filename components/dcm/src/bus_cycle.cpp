#include "mavi/dcm/bus_cycle.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::dcm {
namespace {

using SteadyClock = std::chrono::steady_clock;

std::string device_name(const DeviceStatus& d) {
  return "id " + std::to_string(d.spec->id) + " (" + d.spec->role + ")";
}

// Hardware Error Status bits of the MX-106(2.0).
std::string hardware_error_text(std::uint8_t bits) {
  static const char* const kNames[8] = {
      "input voltage",    "bit 1",    "overheating", "motor encoder",
      "electrical shock", "overload", "bit 6",       "bit 7"};
  std::string text;
  for (int b = 0; b < 8; ++b) {
    if (bits & (1u << b)) text += (text.empty() ? "" : ", ") + std::string(kNames[b]);
  }
  return text.empty() ? "unknown" : text;
}

std::vector<std::uint8_t> le_bytes(std::int64_t value, std::size_t size) {
  std::vector<std::uint8_t> out;
  put_le(out, static_cast<std::uint32_t>(value), size);
  return out;
}

bool is_wheel(const DeviceSpec& spec) {
  return spec.is_servo() && *spec.mode == OperatingMode::kVelocity;
}

}  // namespace

const char* to_string(DeviceStatus::State state) {
  switch (state) {
    case DeviceStatus::State::kOk:
      return "ok";
    case DeviceStatus::State::kMissing:
      return "missing";
    case DeviceStatus::State::kWrongModel:
      return "wrong model";
    case DeviceStatus::State::kFault:
      return "fault";
    case DeviceStatus::State::kMisconfigured:
      return "not configured";
  }
  return "?";
}

BusCycle::BusCycle(BusMaster& master, const BusLayout& layout, const JointLimitsByName& limits,
                   BusCycleOptions options)
    : master_(master), layout_(layout), options_(options), goals_(layout, limits) {
  std::vector<std::uint8_t> all;
  for (const DeviceSpec& spec : layout.devices) {
    devices_.push_back(DeviceStatus{.spec = &spec});
    all.push_back(spec.id);
  }
  full_budget_ = cycle_budget(make_cycle_plan(layout, all, options.plan), layout, layout.baud,
                              options.return_delay_units, options.period);
}

DeviceStatus* BusCycle::status_of(std::uint8_t id) {
  for (auto& d : devices_) {
    if (d.spec->id == id) return &d;
  }
  return nullptr;
}

const DeviceStatus* BusCycle::device(std::uint8_t id) const {
  for (const auto& d : devices_) {
    if (d.spec->id == id) return &d;
  }
  return nullptr;
}

std::optional<Status> BusCycle::transact_one(const Packet& packet, std::uint8_t id) {
  // Outside the cycle (configuration, probes, torque) an instruction is repeated when its reply
  // is lost: every one used here may be sent twice without harm (pings, reads, writes of a value).
  // A reply of another length answers an earlier instruction: one that came after its timeout
  // (Protocol 2.0 has no sequence numbers, so the length is all that tells). Taking a late read's
  // reply for a ping's would make a servo of the right model look like another model.
  std::size_t expected = 0;  // a write's status has no data
  if (packet.instruction == static_cast<std::uint8_t>(Instruction::kPing)) expected = 3;
  if (packet.instruction == static_cast<std::uint8_t>(Instruction::kRead) &&
      packet.params.size() == 4) {
    expected = get_le(packet.params, 2, 2);
  }
  const std::uint8_t ids[] = {id};
  for (int attempt = 0; attempt < options_.attempts; ++attempt) {
    auto reply = master_.transact(packet, ids, options_.reply_timeout).front();
    if (reply && (reply->data.size() == expected ||
                  (reply->error != ErrorNumber::kNone && reply->data.empty())))
      return reply;
  }
  return std::nullopt;
}

bool BusCycle::write_item(DeviceStatus& d, const char* item, std::int64_t value) {
  const ControlItem* entry = d.spec->model->find(item);
  if (!entry) {
    d.problem = std::string("model has no item ") + item;
    return false;
  }
  const auto data = le_bytes(value, entry->size);
  const auto reply = transact_one(write(d.spec->id, entry->address, data), d.spec->id);
  if (!reply) {
    d.problem = std::string("no reply to the write of ") + item;
    return false;
  }
  if (reply->error != ErrorNumber::kNone) {
    d.problem =
        std::string(item) + " = " + std::to_string(value) + " refused: " + to_string(reply->error);
    return false;
  }
  return true;
}

bool BusCycle::configure(DeviceStatus& d) {
  const DeviceSpec& s = *d.spec;
  d.torque_on = false;
  // Status return level 2 first, so that every write below is answered (a device left at 0 or 1
  // answers nothing to this one either, which is why its reply is not required).
  transact_one(write(s.id, mx106_address::kStatusReturnLevel, le_bytes(2, 1)), s.id);
  bool ok = write_item(d, "torque_enable", 0) &&
            write_item(d, "return_delay_time", options_.return_delay_units);
  if (ok && s.is_servo()) {
    ok = write_item(d, "operating_mode", static_cast<std::int64_t>(*s.mode)) &&
         write_item(d, "bus_watchdog", 0);
    const JointConversion& conversion = goals_.by_id(s.id)->conversion;
    const JointLimits& limits = conversion.limits();
    std::int64_t velocity_limit = kMaxVelocityUnits;
    if (ok && limits.velocity > 0) {
      velocity_limit = std::clamp<std::int64_t>(
          std::llabs(conversion.velocity_command(limits.velocity)->raw), 1, kMaxVelocityUnits);
      ok = write_item(d, "velocity_limit", velocity_limit);
    }
    if (ok && *s.mode == OperatingMode::kPosition && limits.lower && limits.upper) {
      const std::int64_t a = conversion.position_command(*limits.lower)->raw;
      const std::int64_t b = conversion.position_command(*limits.upper)->raw;
      ok = write_item(d, "min_position_limit", std::clamp<std::int64_t>(std::min(a, b), 0, 4095)) &&
           write_item(d, "max_position_limit", std::clamp<std::int64_t>(std::max(a, b), 0, 4095));
    }
    // A move never faster than the joint's limit, unless a command asks for slower.
    if (ok && *s.mode != OperatingMode::kVelocity)
      ok = write_item(d, "profile_velocity", velocity_limit);
    // The current cap: in current-based position mode the Goal Current limits the torque (0 after a
    // reset would leave the joint limp), so it starts at the joint's ceiling; commands lower it.
    std::int64_t current_limit = kMaxCurrentUnits;
    if (s.max_current > 0)
      current_limit = std::clamp<std::int64_t>(std::llround(s.max_current / kAmpsPerCurrentUnit), 1,
                                               kMaxCurrentUnits);
    if (ok) ok = write_item(d, "current_limit", current_limit);
    const bool current_based = *s.mode == OperatingMode::kCurrentBasedPosition;
    if (ok && current_based) ok = write_item(d, "goal_current", current_limit);
    if (ServoGoal* g = goals_.by_id(s.id)) {
      g->goal.reset();
      g->profile_velocity = velocity_limit;
      g->profile_dirty = false;
      if (current_based) g->goal_current = current_limit;
      g->current_dirty = false;
    }
  }
  if (!ok) {
    d.state = DeviceStatus::State::kMisconfigured;
    return false;
  }
  // A device that already reports a hardware error (it keeps it until rebooted) is in fault.
  const auto status = transact_one(read(s.id, mx106_address::kHardwareErrorStatus, 1), s.id);
  if (status && status->error == ErrorNumber::kNone && status->data.size() == 1 &&
      status->data[0] != 0) {
    d.hardware_error = status->data[0];
    d.state = DeviceStatus::State::kFault;
    d.problem = "hardware error: " + hardware_error_text(d.hardware_error);
    return true;
  }
  d.state = DeviceStatus::State::kOk;
  d.problem.clear();
  d.consecutive_timeouts = 0;
  return true;
}

CycleReport BusCycle::start(std::chrono::nanoseconds now) {
  CycleReport report;
  for (auto& d : devices_) {
    const auto pong = transact_one(ping(d.spec->id), d.spec->id);
    if (!pong || pong->data.size() < 2) {
      d.state = DeviceStatus::State::kMissing;
      d.problem = "does not answer a ping";
      d.next_probe = now + options_.probe_period;
      report.events.push_back(device_name(d) + ": missing (no answer to a ping)");
    } else if (get_le(pong->data, 0, 2) != d.spec->model->model_number) {
      d.state = DeviceStatus::State::kWrongModel;
      d.problem = "answers with another model number than " + d.spec->model->name;
      report.events.push_back(device_name(d) + ": " + d.problem + ", left alone");
    } else if (!configure(d)) {
      report.events.push_back(device_name(d) + ": configuration failed: " + d.problem);
    } else if (d.state == DeviceStatus::State::kFault) {
      report.events.push_back(device_name(d) + ": " + d.problem);
    }
  }
  rebuild_plan();
  return report;
}

std::int64_t BusCycle::bus_watchdog_units() const {
  return std::clamp<std::int64_t>(options_.bus_watchdog.count() / 20, 0, 127);
}

void BusCycle::rearm_bus_watchdogs(CycleReport& report, std::chrono::nanoseconds stalled) {
  std::vector<SyncWriteEntry> clear, arm;
  for (const auto& d : devices_) {
    if (d.spec->is_servo() && d.torque_on && d.state == DeviceStatus::State::kOk) {
      clear.push_back({d.spec->id, {0}});
      arm.push_back({d.spec->id, {static_cast<std::uint8_t>(bus_watchdog_units())}});
    }
  }
  if (clear.empty()) return;
  master_.send(sync_write(mx106_address::kBusWatchdog, 1, clear));
  master_.send(sync_write(mx106_address::kBusWatchdog, 1, arm));
  report.events.push_back(
      "the cycle stalled for " +
      std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(stalled).count()) +
      " ms: the servos' bus watchdogs stopped them; armed again, goals resume");
}

void BusCycle::rebuild_plan() {
  std::vector<std::uint8_t> present;
  for (const auto& d : devices_) {
    if (d.state == DeviceStatus::State::kOk || d.state == DeviceStatus::State::kFault ||
        d.state == DeviceStatus::State::kMisconfigured) {
      present.push_back(d.spec->id);
    }
  }
  plan_ = make_cycle_plan(layout_, present, options_.plan);
}

bool BusCycle::wheels_driven() const {
  for (const auto& d : devices_) {
    if (is_wheel(*d.spec) && !(d.state == DeviceStatus::State::kOk && d.torque_on)) return false;
  }
  return true;
}

void BusCycle::write_goals() {
  auto sync_write_of = [this](std::uint16_t address, std::uint16_t size,
                              const std::vector<SyncWriteEntry>& entries) {
    if (!entries.empty()) master_.send(sync_write(address, size, entries));
  };
  auto driven = [this](const ServoGoal& g) {
    const DeviceStatus* d = device(g.spec->id);
    return d && d->state == DeviceStatus::State::kOk && d->torque_on;
  };
  // Three wheels of four would drive the base where nobody asked: the others hold still (their
  // goals are kept, and taken again once every wheel is back).
  const bool all_wheels = wheels_driven();
  std::vector<SyncWriteEntry> profile, current, velocity, position;
  for (ServoGoal& g : goals_.servos()) {
    const DeviceStatus* d = device(g.spec->id);
    if (!d || d->state != DeviceStatus::State::kOk) continue;
    // Limits of a move (RAM items) are written when a command changed them, torque on or off.
    if (g.profile_dirty && g.profile_velocity)
      profile.push_back({g.spec->id, le_bytes(*g.profile_velocity, 4)});
    if (g.current_dirty && g.goal_current)
      current.push_back({g.spec->id, le_bytes(*g.goal_current, 2)});
    g.profile_dirty = g.current_dirty = false;
    if (!driven(g) || !g.goal) continue;
    if (g.velocity_joint()) {
      velocity.push_back({g.spec->id, le_bytes(all_wheels ? *g.goal : 0, 4)});
    } else {
      position.push_back({g.spec->id, le_bytes(*g.goal, 4)});
    }
  }
  sync_write_of(mx106_address::kProfileVelocity, 4, profile);
  sync_write_of(mx106_address::kGoalCurrent, 2, current);
  sync_write_of(mx106_address::kGoalVelocity, 4, velocity);
  sync_write_of(mx106_address::kGoalPosition, 4, position);
}

bool BusCycle::take_reply(DeviceStatus& d, const std::optional<Status>& reply, ReplyFault why_none,
                          CycleReport& report) {
  if (!reply) {
    if (why_none == ReplyFault::kCrc) {
      ++d.crc_errors;  // the device is there: a corrupted reply is not a missing device
      ++report.replies;
      return false;
    }
    ++d.timeouts;
    if (++d.consecutive_timeouts >= options_.missing_after &&
        d.state != DeviceStatus::State::kMissing) {
      d.state = DeviceStatus::State::kMissing;
      // Unknown from now on: nothing is written to it until it answers again, and then its
      // settings tell whether it only lost the link or was reset (check_settings()).
      d.problem = "no reply for " + std::to_string(d.consecutive_timeouts) + " reads";
      d.next_probe = std::chrono::nanoseconds(0);
      report.events.push_back(device_name(d) + ": missing (" + d.problem +
                              "), out of the cycle until it answers a ping");
    }
    return false;
  }
  ++report.replies;
  d.consecutive_timeouts = 0;
  if (reply->hardware_alert && d.state != DeviceStatus::State::kFault) fault(d, report);
  if (reply->error != ErrorNumber::kNone) {
    ++d.error_replies;
    d.last_error = reply->error;
    d.problem = "replied with error: " + to_string(reply->error);
    return false;
  }
  return true;
}

void BusCycle::fault(DeviceStatus& d, CycleReport& report) {
  d.state = DeviceStatus::State::kFault;
  if (d.spec->is_servo()) {
    write_item(d, "torque_enable", 0);
    d.torque_on = false;
  }
  const auto status =
      transact_one(read(d.spec->id, mx106_address::kHardwareErrorStatus, 1), d.spec->id);
  if (status && status->data.size() == 1) d.hardware_error = status->data[0];
  d.problem = "hardware error: " + hardware_error_text(d.hardware_error) +
              "; torque off until it is rebooted";
  report.events.push_back(device_name(d) + ": " + d.problem);
  // The base must not drive on with three wheels: write_goals() holds the others still.
  if (is_wheel(*d.spec)) report.events.push_back("every wheel stopped: a wheel is in fault");
}

void BusCycle::read_servo_states(CycleReport& report) {
  const auto& ids = plan_.state_servos;
  if (ids.empty()) return;
  const auto replies = master_.transact(
      sync_read(cycle_span::kServoStateAddress, cycle_span::kServoStateLength, ids), ids,
      options_.reply_timeout);
  const auto faults = master_.last_faults();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    DeviceStatus& d = *status_of(ids[i]);
    if (take_reply(d, replies[i], faults[i], report) &&
        replies[i]->data.size() == cycle_span::kServoStateLength) {
      d.data = replies[i]->data;
      d.fresh = true;
    }
  }
}

void BusCycle::read_modules(std::chrono::nanoseconds now, CycleReport& report) {
  const auto entries = plan_.bulk_entries(cycles_, layout_);
  if (entries.empty()) return;
  std::vector<std::uint8_t> ids;
  for (const auto& e : entries) ids.push_back(e.id);
  const auto replies = master_.transact(bulk_read(entries), ids, options_.reply_timeout);
  const auto faults = master_.last_faults();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    DeviceStatus& d = *status_of(ids[i]);
    if (!take_reply(d, replies[i], faults[i], report) ||
        replies[i]->data.size() != entries[i].length)
      continue;
    const auto& data = replies[i]->data;
    if (d.spec->is_servo()) {
      d.voltage_v = get_le(data, 0, 2) * 0.1;
      d.temperature_c = data[2];
      d.health_read_at = now;
    } else {
      d.data = data;
      d.fresh = true;
    }
  }
}

BusCycle::Settings BusCycle::check_settings(DeviceStatus& d) {
  // A device that lost power or rebooted is back at its factory Return Delay Time (250), or at
  // least with torque off; one that only lost the link still holds what start-up wrote. A read
  // without a reply tells neither: on a link that is still failing (a bus starved of time, a
  // loose connector) taking it for a reset would switch off a servo that was holding, so the
  // device stays missing and is asked again at its next probe.
  const auto delay = transact_one(read(d.spec->id, mx106_address::kReturnDelayTime, 1), d.spec->id);
  if (!delay) return Settings::kNoAnswer;
  if (delay->error != ErrorNumber::kNone || delay->data.size() != 1 ||
      delay->data[0] != options_.return_delay_units) {
    return Settings::kReset;
  }
  if (!d.spec->is_servo()) return Settings::kKept;
  const auto mode = transact_one(read(d.spec->id, mx106_address::kOperatingMode, 1), d.spec->id);
  if (!mode) return Settings::kNoAnswer;
  const auto torque = transact_one(read(d.spec->id, mx106_address::kTorqueEnable, 1), d.spec->id);
  if (!torque) return Settings::kNoAnswer;
  if (mode->data.size() != 1 || mode->data[0] != static_cast<std::uint8_t>(*d.spec->mode))
    return Settings::kReset;
  if (torque->data.size() != 1) return Settings::kReset;
  const bool on = torque->data[0] == 1;
  if (on && !torque_requested_)
    return Settings::kReset;  // torque nobody asked for: configure it (off) again
  if (torque_requested_ && !on)
    return Settings::kReset;  // it dropped torque on its own: treat as a reset
  d.torque_on = on;
  return Settings::kKept;
}

void BusCycle::probe_missing(std::chrono::nanoseconds now, CycleReport& report) {
  // One ping per cycle at most, to the missing device whose turn has come.
  for (std::size_t k = 0; k < devices_.size(); ++k) {
    DeviceStatus& d = devices_[(probe_next_ + k) % devices_.size()];
    if (d.state != DeviceStatus::State::kMissing || d.next_probe > now) continue;
    probe_next_ = (probe_next_ + k + 1) % devices_.size();
    d.next_probe = now + options_.probe_period;
    const auto reply = transact_one(ping(d.spec->id), d.spec->id);
    if (!reply || reply->data.size() < 2) return;
    const bool right_model = get_le(reply->data, 0, 2) == d.spec->model->model_number;
    const Settings settings = right_model ? check_settings(d) : Settings::kReset;
    if (right_model && settings == Settings::kNoAnswer) return;  // asked again at the next probe
    // Another model, or a reset: only when the probe before found the same (see probe_verdict).
    using Verdict = DeviceStatus::Verdict;
    const Verdict verdict = !right_model                   ? Verdict::kAnotherModel
                            : settings == Settings::kReset ? Verdict::kReset
                                                           : Verdict::kNone;
    if (verdict != Verdict::kNone && verdict != d.probe_verdict) {
      d.probe_verdict = verdict;
      d.next_probe = now;  // confirm at the next cycle
      return;
    }
    d.probe_verdict = Verdict::kNone;
    if (!right_model) {
      d.state = DeviceStatus::State::kWrongModel;
      d.problem = "answers with another model number than " + d.spec->model->name;
      report.events.push_back(device_name(d) + ": " + d.problem);
    } else if (settings == Settings::kKept) {
      // Only the link failed (a loose connector, a stalled adapter): the device kept its
      // configuration and its torque, and goes on where it was.
      d.state = DeviceStatus::State::kOk;
      d.problem.clear();
      d.consecutive_timeouts = 0;
      // Out of the cycle, it heard nothing from the DCM: its Bus Watchdog has fired, stopped it
      // and makes it refuse every goal (silently: goals go by Sync Write) until cleared. A wheel
      // left so would hold the base on three. Cleared and armed again as after a stalled cycle:
      // by Sync Write, which waits for no reply (on a link that still loses replies, retried
      // writes stall the cycle and starve the probes of the others).
      if (d.spec->is_servo() && d.torque_on && bus_watchdog_units() > 0) {
        const std::vector<SyncWriteEntry> clear{{d.spec->id, {0}}};
        const std::vector<SyncWriteEntry> arm{
            {d.spec->id, {static_cast<std::uint8_t>(bus_watchdog_units())}}};
        master_.send(sync_write(mx106_address::kBusWatchdog, 1, clear));
        master_.send(sync_write(mx106_address::kBusWatchdog, 1, arm));
      }
      report.events.push_back(device_name(d) + ": answers again with its settings kept" +
                              (d.torque_on ? ", torque still on" : ""));
    } else if (configure(d)) {
      // A wheel holds zero speed with its torque on: no motion, and the base, which held still
      // while it was gone, can drive again. An arm or head joint stays off until asked: it may
      // have sagged, and its controller's next goal, where it was, would pull it back at once.
      std::string torque = d.spec->is_servo() ? ", torque off until asked" : "";
      if (is_wheel(*d.spec) && torque_requested_) {
        const std::string problem = hold_with_torque(d);
        torque = problem.empty() ? ", torque on again at zero speed (a wheel)" : "; " + problem;
      }
      report.events.push_back(device_name(d) + ": answers again after a reset, configured" +
                              torque);
    } else {
      report.events.push_back(device_name(d) +
                              ": answers again, but configuration failed: " + d.problem);
    }
    rebuild_plan();
    return;
  }
}

CycleReport BusCycle::run_cycle(std::chrono::nanoseconds now) {
  CycleReport report;
  const auto started = SteadyClock::now();
  const BusMaster::Stats before = master_.stats();
  for (auto& d : devices_) d.fresh = false;
  const auto stopped = goals_.enforce_watchdog(now, options_.command_timeout);
  if (!stopped.empty()) {
    std::string names;
    for (const auto& n : stopped) names += (names.empty() ? "" : ", ") + n;
    report.events.push_back("watchdog: no command for " +
                            std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                               options_.command_timeout)
                                               .count()) +
                            " ms, stopped " + names);
  }
  const auto states_before = [this] {
    std::vector<DeviceStatus::State> s;
    for (const auto& d : devices_) s.push_back(d.state);
    return s;
  }();
  if (last_cycle_ && bus_watchdog_units() > 0 && now - *last_cycle_ > options_.bus_watchdog) {
    rearm_bus_watchdogs(report, now - *last_cycle_);
  }
  last_cycle_ = now;
  write_goals();
  read_servo_states(report);
  read_modules(now, report);
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    if (devices_[i].state != states_before[i]) {
      rebuild_plan();
      break;
    }
  }
  probe_missing(now, report);
  ++cycles_;
  const BusMaster::Stats& after = master_.stats();
  report.bytes_to_devices = after.bytes_sent - before.bytes_sent;
  report.bytes_from_devices = after.bytes_received - before.bytes_received;
  report.line_time = line_time(report.bytes_to_devices + report.bytes_from_devices, layout_.baud) +
                     std::chrono::microseconds(2 * options_.return_delay_units) *
                         static_cast<std::int64_t>(report.replies);
  report.utilization =
      static_cast<double>(report.line_time.count()) / static_cast<double>(options_.period.count());
  report.duration = SteadyClock::now() - started;
  return report;
}

std::string BusCycle::hold_with_torque(DeviceStatus& d) {
  ServoGoal& g = *goals_.by_id(d.spec->id);
  // Hold where it is: the goal becomes the present position (read now, not from an old cycle).
  const auto present =
      transact_one(read(d.spec->id, mx106_address::kPresentPosition, 4), d.spec->id);
  if (!present || present->error != ErrorNumber::kNone || present->data.size() != 4) {
    return device_name(d) + ": present position not read, torque stays off";
  }
  const std::int64_t here = static_cast<std::int32_t>(get_le(present->data, 0, 4));
  const bool ok =
      g.velocity_joint() ? write_item(d, "goal_velocity", 0) : write_item(d, "goal_position", here);
  if (!ok || !write_item(d, "torque_enable", 1) ||
      (bus_watchdog_units() > 0 && !write_item(d, "bus_watchdog", bus_watchdog_units()))) {
    return device_name(d) + ": " + d.problem + ", torque stays off";
  }
  g.goal = g.velocity_joint() ? 0 : here;
  d.torque_on = true;
  return "";
}

std::vector<std::string> BusCycle::set_torque(bool on) {
  std::vector<std::string> problems;
  torque_requested_ = on;
  if (!on) {
    // No wheel is asked to turn any more, whatever becomes of the write below.
    for (ServoGoal& g : goals_.servos()) {
      if (g.velocity_joint()) g.goal = 0;
    }
    // Off for everyone at once, answered or not: one Sync Write reaches them all. Marked off only
    // once it went out: a write the port refused (it throws) leaves them as the DCM knew them.
    std::vector<DeviceStatus*> servos;
    std::vector<SyncWriteEntry> entries;
    for (auto& d : devices_) {
      if (d.spec->is_servo() && d.state != DeviceStatus::State::kMissing &&
          d.state != DeviceStatus::State::kWrongModel) {
        entries.push_back({d.spec->id, {0}});
        servos.push_back(&d);
      }
    }
    if (!entries.empty()) master_.send(sync_write(mx106_address::kTorqueEnable, 1, entries));
    for (DeviceStatus* d : servos) d->torque_on = false;
    return problems;
  }
  for (auto& d : devices_) {
    if (!d.spec->is_servo() || d.torque_on) continue;
    if (d.state != DeviceStatus::State::kOk) {
      problems.push_back(device_name(d) + ": " + to_string(d.state) + ", torque stays off");
      continue;
    }
    if (const std::string problem = hold_with_torque(d); !problem.empty())
      problems.push_back(problem);
  }
  return problems;
}

}  // namespace mavi::dcm
