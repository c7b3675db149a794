#include "mavi/dcm/packet.hpp"

#include <string>

#include "mavi/dcm/crc16.hpp"

namespace mavi::dcm {

void put_le(std::vector<std::uint8_t>& out, std::uint32_t value, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i)
    out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

std::uint32_t get_le(std::span<const std::uint8_t> in, std::size_t offset, std::size_t bytes) {
  if (offset + bytes > in.size() || bytes > 4) throw std::out_of_range("get_le beyond the data");
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i)
    v |= static_cast<std::uint32_t>(in[offset + i]) << (8 * i);
  return v;
}

void encode_into(const Packet& packet, std::vector<std::uint8_t>& out) {
  const std::size_t start = out.size();
  out.insert(out.end(), std::begin(kHeader), std::end(kHeader));
  out.push_back(packet.id);
  out.push_back(0);  // LEN, filled in below
  out.push_back(0);
  // Stuffing runs over INST and PARAM together: the pattern may start in INST's position only in
  // theory (INST is never 0xFF), but the rule is defined on the whole field, so apply it there.
  const std::size_t body = out.size();
  auto push = [&](std::uint8_t b) {
    out.push_back(b);
    const std::size_t n = out.size();
    if (n - body >= 3 && out[n - 3] == 0xFF && out[n - 2] == 0xFF && out[n - 1] == 0xFD)
      out.push_back(0xFD);
  };
  push(packet.instruction);
  for (const std::uint8_t b : packet.params) push(b);
  const std::size_t length = out.size() - body + 2;
  if (length > 0xFFFF) {
    out.resize(start);
    throw std::length_error("packet of " + std::to_string(packet.params.size()) +
                            " parameter bytes does not fit a 16-bit LEN");
  }
  out[start + 5] = static_cast<std::uint8_t>(length & 0xFF);
  out[start + 6] = static_cast<std::uint8_t>(length >> 8);
  const std::uint16_t crc =
      crc16(std::span<const std::uint8_t>(out.data() + start, out.size() - start));
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
}

std::vector<std::uint8_t> encode(const Packet& packet) {
  std::vector<std::uint8_t> out;
  out.reserve(packet.params.size() + 12);
  encode_into(packet, out);
  return out;
}

namespace {

Packet instruction(std::uint8_t id, Instruction i) {
  return Packet{id, static_cast<std::uint8_t>(i), {}};
}

Packet addressed(std::uint8_t id, Instruction i, std::uint16_t address,
                 std::span<const std::uint8_t> data) {
  Packet p = instruction(id, i);
  put_le(p.params, address, 2);
  p.params.insert(p.params.end(), data.begin(), data.end());
  return p;
}

}  // namespace

Packet ping(std::uint8_t id) { return instruction(id, Instruction::kPing); }

Packet read(std::uint8_t id, std::uint16_t address, std::uint16_t length) {
  Packet p = instruction(id, Instruction::kRead);
  put_le(p.params, address, 2);
  put_le(p.params, length, 2);
  return p;
}

Packet write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data) {
  return addressed(id, Instruction::kWrite, address, data);
}

Packet reg_write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data) {
  return addressed(id, Instruction::kRegWrite, address, data);
}

Packet action(std::uint8_t id) { return instruction(id, Instruction::kAction); }

Packet factory_reset(std::uint8_t id, std::uint8_t option) {
  Packet p = instruction(id, Instruction::kFactoryReset);
  p.params.push_back(option);
  return p;
}

Packet reboot(std::uint8_t id) { return instruction(id, Instruction::kReboot); }

Packet clear_multi_turn(std::uint8_t id) {
  Packet p = instruction(id, Instruction::kClear);
  p.params = {0x01, 0x44, 0x58, 0x4C, 0x22};
  return p;
}

Packet sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids) {
  Packet p = instruction(kBroadcastId, Instruction::kSyncRead);
  put_le(p.params, address, 2);
  put_le(p.params, length, 2);
  p.params.insert(p.params.end(), ids.begin(), ids.end());
  return p;
}

Packet sync_write(std::uint16_t address, std::uint16_t length,
                  std::span<const SyncWriteEntry> entries) {
  Packet p = instruction(kBroadcastId, Instruction::kSyncWrite);
  put_le(p.params, address, 2);
  put_le(p.params, length, 2);
  for (const auto& e : entries) {
    if (e.data.size() != length) {
      throw std::invalid_argument("sync_write: " + std::to_string(e.data.size()) +
                                  " bytes for ID " + std::to_string(e.id) + ", expected " +
                                  std::to_string(length));
    }
    p.params.push_back(e.id);
    p.params.insert(p.params.end(), e.data.begin(), e.data.end());
  }
  return p;
}

Packet bulk_read(std::span<const BulkReadEntry> entries) {
  Packet p = instruction(kBroadcastId, Instruction::kBulkRead);
  for (const auto& e : entries) {
    p.params.push_back(e.id);
    put_le(p.params, e.address, 2);
    put_le(p.params, e.length, 2);
  }
  return p;
}

Packet bulk_write(std::span<const BulkWriteEntry> entries) {
  Packet p = instruction(kBroadcastId, Instruction::kBulkWrite);
  for (const auto& e : entries) {
    p.params.push_back(e.id);
    put_le(p.params, e.address, 2);
    put_le(p.params, static_cast<std::uint32_t>(e.data.size()), 2);
    p.params.insert(p.params.end(), e.data.begin(), e.data.end());
  }
  return p;
}

Packet make_status(std::uint8_t id, std::uint8_t error_byte, std::span<const std::uint8_t> data) {
  Packet p = instruction(id, Instruction::kStatus);
  p.params.push_back(error_byte);
  p.params.insert(p.params.end(), data.begin(), data.end());
  return p;
}

std::optional<Status> parse_status(const Packet& packet) {
  if (packet.instruction != static_cast<std::uint8_t>(Instruction::kStatus) ||
      packet.params.empty()) {
    return std::nullopt;
  }
  Status s;
  s.id = packet.id;
  s.hardware_alert = (packet.params[0] & kHardwareAlertBit) != 0;
  s.error = static_cast<ErrorNumber>(packet.params[0] & 0x7F);
  s.data.assign(packet.params.begin() + 1, packet.params.end());
  return s;
}

}  // namespace mavi::dcm
