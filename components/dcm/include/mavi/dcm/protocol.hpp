#pragma once
// Dynamixel Protocol 2.0 constants (ROBOTIS e-Manual, "Protocol 2.0").
//
// Packet: FF FF FD 00 | ID | LEN_L LEN_H | INST | PARAM... | CRC_L CRC_H
//   LEN counts INST + the parameters after byte stuffing + the two CRC bytes.
//   Byte stuffing: inside INST..PARAM every FF FF FD is sent as FF FF FD FD, so a header can never
//   appear inside a packet; the receiver removes the extra FD.
// Status packets carry INST = 0x55 and, first among their parameters, the ERROR byte: bit 7 is
// the hardware alert (read Hardware Error Status for details), bits 0..6 an error number.
#include <cstdint>
#include <string>

namespace mavi::dcm {

inline constexpr std::uint8_t kHeader[4] = {0xFF, 0xFF, 0xFD, 0x00};
inline constexpr std::uint8_t kBroadcastId = 0xFE;
inline constexpr std::uint8_t kMaxId = 0xFC;  // 0xFD is reserved, 0xFE is broadcast

enum class Instruction : std::uint8_t {
  kPing = 0x01,
  kRead = 0x02,
  kWrite = 0x03,
  kRegWrite = 0x04,
  kAction = 0x05,
  kFactoryReset = 0x06,
  kReboot = 0x08,
  kClear = 0x10,
  kStatus = 0x55,
  kSyncRead = 0x82,
  kSyncWrite = 0x83,
  kBulkRead = 0x92,
  kBulkWrite = 0x93,
};

// Bits 0..6 of a status packet's ERROR byte.
enum class ErrorNumber : std::uint8_t {
  kNone = 0,
  kResultFail = 1,   // the instruction could not be processed
  kInstruction = 2,  // undefined instruction, or Action without Reg Write
  kCrc = 3,          // the packet's CRC does not match
  kDataRange = 4,    // the value is outside the address's range
  kDataLength = 5,   // fewer bytes than the address needs
  kDataLimit = 6,    // the value is beyond a configured limit
  kAccess = 7,       // read-only / write-only address, or EEPROM with torque on
};
inline constexpr std::uint8_t kHardwareAlertBit = 0x80;

std::string to_string(Instruction instruction);
std::string to_string(ErrorNumber error);

// True for the instructions a device answers when addressed by broadcast ID.
constexpr bool answered_on_broadcast(Instruction i) {
  return i == Instruction::kPing || i == Instruction::kSyncRead || i == Instruction::kBulkRead;
}

}  // namespace mavi::dcm
