#pragma once
// The station's access token: who holds it may control the robot (PROTOCOL.md, "WebSocket"). 128
// random bits as 32 lowercase hex digits, from std::random_device (the kernel's /dev/urandom on
// Linux: a secret must not come from a seeded generator), printed once with the URL; and a compare
// whose time does not depend on where the first wrong digit is, so that timing the refusals does
// not reveal the token digit by digit.
#include <string>
#include <string_view>

namespace mavi::station {

// 32 hex digits.
std::string generate_token();

// Whether `given` equals `expected`, in time that depends only on their lengths (the length of a
// token is no secret: it is always 32).
bool tokens_equal(std::string_view given, std::string_view expected);

}  // namespace mavi::station
