#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <chrono>

#include "mavi/serial/serial_port.hpp"

namespace mavi::serial {
namespace {

using namespace std::chrono_literals;

struct Pty {
  int master = -1;
  std::string slave_path;
  Pty() {
    int slave = -1;
    char name[128];
    if (openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
    slave_path = name;
    close(slave);  // the port under test opens it by path, as it would a /dev/ttyUSB0
  }
  ~Pty() { close(master); }
};

TEST(SerialPort, OpensAPtyAt1MbpsAndMovesBytesBothWays) {
  Pty pty;
  SerialPort port(pty.slave_path, 1'000'000);
  EXPECT_EQ(port.baud(), 1'000'000u);
  const std::uint8_t out[] = {0xFF, 0xFF, 0xFD, 0x00, 0x0A, 0x0D, 0x11};  // CR, LF, XON pass raw
  port.write_all(out);
  std::uint8_t got[16];
  ssize_t n = 0;
  for (int i = 0; i < 100 && n < 7; ++i) {
    const ssize_t r = read(pty.master, got + n, sizeof got - static_cast<std::size_t>(n));
    if (r > 0) n += r;
  }
  ASSERT_EQ(n, 7);
  EXPECT_EQ(std::vector<std::uint8_t>(got, got + 7), std::vector<std::uint8_t>(out, out + 7));
  const std::uint8_t in[] = {0x55, 0x0D, 0x0A, 0x03};
  ASSERT_EQ(write(pty.master, in, sizeof in), 4);
  std::size_t total = 0;
  for (int i = 0; i < 10 && total < 4; ++i)
    total += port.read_some(std::span(got + total, sizeof got - total), 100ms);
  ASSERT_EQ(total, 4u);
  EXPECT_EQ(std::vector<std::uint8_t>(got, got + 4), std::vector<std::uint8_t>(in, in + 4));
}

TEST(SerialPort, ReadReturnsNothingAfterItsDeadline) {
  Pty pty;
  SerialPort port(pty.slave_path, 57600);
  std::uint8_t buffer[8];
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(port.read_some(buffer, 20ms), 0u);
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_GE(waited, 19ms);
  EXPECT_LT(waited, 500ms);
}

TEST(SerialPort, IsExclusive) {
  Pty pty;
  SerialPort first(pty.slave_path, 1'000'000);
  try {
    SerialPort second(pty.slave_path, 1'000'000);
    FAIL() << "a second open succeeded";
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find(pty.slave_path), std::string::npos) << e.what();
  }
}

TEST(SerialPort, ErrorsNameThePath) {
  try {
    SerialPort port("/dev/nonexistent_mavi_tty", 1'000'000);
    FAIL();
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/nonexistent_mavi_tty"), std::string::npos);
  }
  EXPECT_THROW(SerialPort("/dev/null", 1'000'000), SerialError) << "not a tty";
}

TEST(SerialPort, ChangesBaudWhileOpen) {
  Pty pty;
  SerialPort port(pty.slave_path, 1'000'000);
  port.set_baud(3'000'000);
  EXPECT_EQ(port.baud(), 3'000'000u);
  EXPECT_THROW(port.set_baud(0), SerialError);
}

}  // namespace
}  // namespace mavi::serial
