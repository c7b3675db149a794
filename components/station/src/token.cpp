#include "mavi/station/token.hpp"

#include <random>

namespace mavi::station {

std::string generate_token() {
  std::random_device device;  // /dev/urandom (libstdc++ on Linux), never a seeded generator
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  token.reserve(32);
  for (int word = 0; word < 4; ++word) {
    std::uint32_t bits = device();  // 32 bits per call
    for (int digit = 0; digit < 8; ++digit, bits >>= 4) token.push_back(kHex[bits & 0xf]);
  }
  return token;
}

bool tokens_equal(std::string_view given, std::string_view expected) {
  if (given.size() != expected.size()) return false;
  unsigned char difference = 0;
  // Every byte is compared, whatever the first difference: the loop has no early exit.
  for (std::size_t i = 0; i < given.size(); ++i)
    difference |= static_cast<unsigned char>(given[i] ^ expected[i]);
  return difference == 0;
}

}  // namespace mavi::station
