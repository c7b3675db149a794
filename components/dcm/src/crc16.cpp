#include "mavi/dcm/crc16.hpp"

#include <array>

namespace mavi::dcm {
namespace {

// Byte-wise table of the MSB-first CRC: entry i is the CRC register after shifting the byte i
// through eight polynomial divisions, computed at compile time instead of copied from the manual.
constexpr std::array<std::uint16_t, 256> make_table() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    std::uint16_t r = static_cast<std::uint16_t>(i << 8);
    for (int bit = 0; bit < 8; ++bit) {
      r = (r & 0x8000) ? static_cast<std::uint16_t>((r << 1) ^ 0x8005)
                       : static_cast<std::uint16_t>(r << 1);
    }
    table[i] = r;
  }
  return table;
}

constexpr auto kTable = make_table();

}  // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ kTable[((crc >> 8) ^ b) & 0xFF]);
  }
  return crc;
}

}  // namespace mavi::dcm
