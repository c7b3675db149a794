#include "mavi/dcm/cycle_plan.hpp"

#include <algorithm>

#include "mavi/dcm/bus_master.hpp"

namespace mavi::dcm {

std::uint16_t cycle_span::module_output_length(const DeviceModel& model) {
  // From the first output to the end of the last item (the sample counter).
  std::uint16_t end = kModuleOutputAddress;
  for (const ControlItem& item : model.items) {
    if (item.address >= kModuleOutputAddress)
      end = std::max<std::uint16_t>(end, item.address + item.size);
  }
  return static_cast<std::uint16_t>(end - kModuleOutputAddress);
}

namespace {

bool is_ultrasonic(const DeviceSpec& d) { return d.model == &ultrasonic_module(); }

}  // namespace

CyclePlan make_cycle_plan(const BusLayout& layout, const std::vector<std::uint8_t>& present,
                          const CyclePlanOptions& options) {
  CyclePlan plan;
  plan.options = options;
  for (const DeviceSpec& d : layout.devices) {
    if (std::find(present.begin(), present.end(), d.id) == present.end()) continue;
    if (d.is_servo()) {
      (*d.mode == OperatingMode::kVelocity ? plan.velocity_servos : plan.position_servos)
          .push_back(d.id);
      plan.state_servos.push_back(d.id);
    } else if (is_ultrasonic(d)) {
      plan.rotating_modules.push_back(d.id);
    } else {
      plan.every_cycle_modules.push_back(d.id);
    }
  }
  return plan;
}

std::vector<BulkReadEntry> CyclePlan::bulk_entries(std::uint64_t cycle,
                                                   const BusLayout& layout) const {
  std::vector<BulkReadEntry> entries;
  for (std::uint8_t id : every_cycle_modules) {
    entries.push_back({id, cycle_span::kModuleOutputAddress,
                       cycle_span::module_output_length(*layout.by_id(id)->model)});
  }
  auto take_in_turn = [cycle](const std::vector<std::uint8_t>& ids, std::size_t per_cycle,
                              auto&& add) {
    if (ids.empty() || per_cycle == 0) return;
    const std::size_t n = std::min(per_cycle, ids.size());
    for (std::size_t k = 0; k < n; ++k) add(ids[(cycle * n + k) % ids.size()]);
  };
  take_in_turn(rotating_modules, options.ultrasonic_per_cycle, [&](std::uint8_t id) {
    entries.push_back({id, cycle_span::kModuleOutputAddress,
                       cycle_span::module_output_length(*layout.by_id(id)->model)});
  });
  take_in_turn(state_servos, options.servo_health_per_cycle, [&](std::uint8_t id) {
    entries.push_back({id, cycle_span::kServoHealthAddress, cycle_span::kServoHealthLength});
  });
  // A device may appear only once in a Bulk Read.
  std::vector<BulkReadEntry> unique;
  for (const auto& e : entries) {
    if (std::none_of(unique.begin(), unique.end(),
                     [&](const BulkReadEntry& u) { return u.id == e.id; }))
      unique.push_back(e);
  }
  return unique;
}

BusBudget cycle_budget(const CyclePlan& plan, const BusLayout& layout, std::uint32_t baud,
                       std::uint8_t return_delay_units, std::chrono::nanoseconds period) {
  BusBudget budget;
  auto sync_write_bytes = [](std::uint16_t address,
                             const std::vector<std::uint8_t>& ids) -> std::size_t {
    if (ids.empty()) return 0;
    std::vector<SyncWriteEntry> entries;
    for (std::uint8_t id : ids) entries.push_back({id, {0, 0, 0, 0}});
    return encode(sync_write(address, 4, entries)).size();
  };
  auto reply_bytes = [](std::size_t data) { return 11 + data; };
  budget.bytes_to_devices += sync_write_bytes(mx106_address::kGoalVelocity, plan.velocity_servos);
  budget.bytes_to_devices += sync_write_bytes(mx106_address::kGoalPosition, plan.position_servos);
  if (!plan.state_servos.empty()) {
    budget.bytes_to_devices += encode(sync_read(cycle_span::kServoStateAddress,
                                                cycle_span::kServoStateLength, plan.state_servos))
                                   .size();
    budget.bytes_from_devices +=
        plan.state_servos.size() * reply_bytes(cycle_span::kServoStateLength);
    budget.replies += plan.state_servos.size();
  }
  // The largest Bulk Read over one full turn of the rotating part.
  const std::size_t turn =
      std::max<std::size_t>({1, plan.rotating_modules.size(), plan.state_servos.size()});
  std::size_t worst_out = 0, worst_in = 0, worst_replies = 0;
  for (std::uint64_t cycle = 0; cycle < turn; ++cycle) {
    const auto entries = plan.bulk_entries(cycle, layout);
    if (entries.empty()) continue;
    std::size_t in = 0;
    for (const auto& e : entries) in += reply_bytes(e.length);
    const std::size_t out = encode(bulk_read(entries)).size();
    if (out + in > worst_out + worst_in) {
      worst_out = out;
      worst_in = in;
      worst_replies = entries.size();
    }
  }
  budget.bytes_to_devices += worst_out;
  budget.bytes_from_devices += worst_in;
  budget.replies += worst_replies;
  budget.return_delays =
      std::chrono::microseconds(2 * return_delay_units) * static_cast<std::int64_t>(budget.replies);
  budget.line_time = dcm::line_time(budget.bytes_to_devices + budget.bytes_from_devices, baud) +
                     budget.return_delays;
  budget.utilization = period.count() > 0 ? static_cast<double>(budget.line_time.count()) /
                                                static_cast<double>(period.count())
                                          : 0;
  return budget;
}

}  // namespace mavi::dcm
