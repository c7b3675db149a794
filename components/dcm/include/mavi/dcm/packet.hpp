#pragma once
// Building and encoding Dynamixel Protocol 2.0 packets (see protocol.hpp for the layout).
// Packets hold their parameters unstuffed; encode() stuffs them, counts LEN and appends the CRC.
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include "mavi/dcm/protocol.hpp"

namespace mavi::dcm {

struct Packet {
  std::uint8_t id = 0;
  std::uint8_t instruction = 0;      // raw: a decoder also reports instructions it does not know
  std::vector<std::uint8_t> params;  // unstuffed
  bool operator==(const Packet&) const = default;
};

// Largest parameter block whose stuffed form still fits LEN (16 bits, minus INST and CRC).
inline constexpr std::size_t kMaxStuffedParams = 0xFFFF - 3;

// Appends the wire form of `packet` to `out`. Throws std::length_error if it cannot fit LEN.
void encode_into(const Packet& packet, std::vector<std::uint8_t>& out);
std::vector<std::uint8_t> encode(const Packet& packet);

// Little-endian fields, as every multi-byte value on the bus.
void put_le(std::vector<std::uint8_t>& out, std::uint32_t value, std::size_t bytes);
std::uint32_t get_le(std::span<const std::uint8_t> in, std::size_t offset, std::size_t bytes);

// --- Instruction packets -------------------------------------------------------------------
Packet ping(std::uint8_t id);
Packet read(std::uint8_t id, std::uint16_t address, std::uint16_t length);
Packet write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data);
Packet reg_write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data);
Packet action(std::uint8_t id);
// option: 0xFF resets everything, 0x01 everything but ID, 0x02 everything but ID and baud rate.
Packet factory_reset(std::uint8_t id, std::uint8_t option);
Packet reboot(std::uint8_t id);
// Clear (0x10) with option 0x01: resets the multi-turn revolution count (fixed key 44 58 4C 22).
Packet clear_multi_turn(std::uint8_t id);
Packet sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids);

struct SyncWriteEntry {
  std::uint8_t id;
  std::vector<std::uint8_t> data;  // exactly `length` bytes
};
// Throws std::invalid_argument if an entry's data is not `length` bytes long.
Packet sync_write(std::uint16_t address, std::uint16_t length,
                  std::span<const SyncWriteEntry> entries);

struct BulkReadEntry {
  std::uint8_t id;
  std::uint16_t address;
  std::uint16_t length;
};
Packet bulk_read(std::span<const BulkReadEntry> entries);

struct BulkWriteEntry {
  std::uint8_t id;
  std::uint16_t address;
  std::vector<std::uint8_t> data;
};
Packet bulk_write(std::span<const BulkWriteEntry> entries);

// --- Status packets ------------------------------------------------------------------------
struct Status {
  std::uint8_t id = 0;
  bool hardware_alert = false;
  ErrorNumber error = ErrorNumber::kNone;  // may also hold a number the spec does not define
  std::vector<std::uint8_t> data;          // the parameters after the ERROR byte
};

Packet make_status(std::uint8_t id, std::uint8_t error_byte, std::span<const std::uint8_t> data);
// Nothing if `packet` is not a status packet or lacks its ERROR byte.
std::optional<Status> parse_status(const Packet& packet);

}  // namespace mavi::dcm
