#pragma once
// The port's one way of failing: a SerialError naming the path, what failed and errno's words.
#include <cstring>
#include <string>

#include "mavi/serial/serial_port.hpp"

namespace mavi::serial {

[[noreturn]] inline void fail(const std::string& path, const std::string& what, int error) {
  throw SerialError(path + ": " + what + ": " + std::strerror(error));
}

}  // namespace mavi::serial
