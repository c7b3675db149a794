// A Protocol 2.0 master on a real serial-port path talks to the simulated bus through each kind
// of simulated line (a Unix socket, a pty): the same bytes and the same line timing.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include "mavi/serial/serial_port.hpp"
#include "mavi/serial/socket_line.hpp"
#include "mavi/sim/bus_line_server.hpp"

namespace mavi::sim {

void PrintTo(LineKind kind, std::ostream* os) {
  *os << (kind == LineKind::kSocket ? "socket" : "pty");
}

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class LineBus : public ::testing::TestWithParam<LineKind> {
 protected:
  void SetUp() override {
    for (std::uint8_t id : {1, 2, 3}) bus.add(SimulatedDevice(dcm::mx106(), id));
    link = "/tmp/mavi_sim_bus_test_" + std::to_string(getpid());
    server = std::make_unique<BusLineServer>(bus, link, 1'000'000, GetParam());
    thread = std::thread([this] { server->run(stop); });
  }
  void TearDown() override {
    stop = true;
    thread.join();
  }
  // Sends `p` and collects `expected` replies (or what came within `timeout`).
  std::vector<dcm::Packet> transact(serial::SerialPort& port, const dcm::Packet& p,
                                    std::size_t expected,
                                    std::chrono::microseconds timeout = 200ms) {
    port.write_all(dcm::encode(p));
    dcm::PacketDecoder decoder;
    std::vector<dcm::Packet> replies;
    const auto until = Clock::now() + timeout;
    std::uint8_t buffer[512];
    while (replies.size() < expected && Clock::now() < until) {
      const std::size_t n = port.read_some(buffer, 5ms);
      decoder.feed(std::span(buffer, n));
      while (auto r = decoder.next()) replies.push_back(*r);
    }
    return replies;
  }

  SimulatedBus bus;
  std::string link;
  std::unique_ptr<BusLineServer> server;
  std::atomic<bool> stop{false};
  std::thread thread;
};

TEST_P(LineBus, PingReadWriteAndSyncReadThroughTheLinkedPath) {
  serial::SerialPort port(link, 1'000'000);
  auto r = transact(port, dcm::ping(2), 1);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(dcm::get_le(dcm::parse_status(r[0])->data, 0, 2), 321u);
  std::vector<std::uint8_t> goal;
  dcm::put_le(goal, 1234, 4);
  r = transact(port, dcm::write(3, dcm::mx106_address::kGoalPosition, goal), 1);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(dcm::parse_status(r[0])->error, dcm::ErrorNumber::kNone);
  const std::uint8_t ids[] = {3, 1};
  r = transact(port, dcm::sync_read(dcm::mx106_address::kGoalPosition, 4, ids), 2);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].id, 3);
  EXPECT_EQ(dcm::get_le(dcm::parse_status(r[0])->data, 0, 4), 1234u);
  EXPECT_EQ(r[1].id, 1);
}

TEST_P(LineBus, RepliesTakeTheTimeOfARealLine) {
  serial::SerialPort port(link, 1'000'000);
  transact(port, dcm::ping(1), 1);  // warm up
  // Ping (10 bytes) + reply (14 bytes) at 1 Mbps = 240 µs, plus the 500 µs default return delay.
  const auto start = Clock::now();
  ASSERT_EQ(transact(port, dcm::ping(1), 1).size(), 1u);
  const auto fast = Clock::now() - start;
  EXPECT_GE(fast, 740us);
  EXPECT_LT(fast, 20ms);
  // The same at 57600 baud: 24 bytes take 4.2 ms.
  port.set_baud(57600);
  const auto start_slow = Clock::now();
  ASSERT_EQ(transact(port, dcm::ping(1), 1).size(), 1u);
  EXPECT_GE(Clock::now() - start_slow, 4666us);
}

TEST_P(LineBus, InstructionsWrittenBackToBackQueueOnTheLine) {
  serial::SerialPort port(link, 1'000'000);
  for (std::uint8_t id : {1, 2, 3})
    transact(port, dcm::write(id, 9, std::vector<std::uint8_t>{0}), 1);  // return delay 0
  // Ten Sync Writes of 1000 bytes' worth of goals, then a ping: the ping's reply cannot come before
  // all of it has crossed the 1 Mbps line (10 ms), however fast the master wrote it.
  std::vector<dcm::SyncWriteEntry> entries;
  for (std::uint8_t id : {1, 2, 3}) entries.push_back({id, std::vector<std::uint8_t>(30, 0)});
  const auto sync_write =
      dcm::encode(dcm::sync_write(200, 30, entries));  // 14 + 3 × 31 = 107 bytes
  const auto start = Clock::now();
  for (int i = 0; i < 10; ++i) port.write_all(sync_write);
  ASSERT_EQ(transact(port, dcm::ping(1), 1).size(), 1u);
  EXPECT_GE(Clock::now() - start, std::chrono::microseconds(10 * sync_write.size() * 10 + 240));
}

TEST_P(LineBus, SurvivesTheMasterClosingAndReopening) {
  {
    serial::SerialPort port(link, 1'000'000);
    ASSERT_EQ(transact(port, dcm::ping(1), 1).size(), 1u);
  }
  std::this_thread::sleep_for(50ms);
  serial::SerialPort again(link, 3'000'000);
  again.flush_input();
  ASSERT_EQ(transact(again, dcm::ping(2), 1).size(), 1u);
  EXPECT_EQ(server->stats().instructions, 2u);
}

TEST_P(LineBus, ACorruptedInstructionIsAnsweredWithACrcError) {
  serial::SerialPort port(link, 1'000'000);
  auto wire = dcm::encode(dcm::ping(1));
  wire[8] ^= 0x40;  // the CRC no longer matches
  port.write_all(wire);
  dcm::PacketDecoder decoder;
  std::uint8_t buffer[64];
  for (int i = 0; i < 20 && decoder.ready() == 0; ++i)
    decoder.feed(std::span(buffer, port.read_some(buffer, 5ms)));
  const auto reply = decoder.next();
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->id, 1);
  EXPECT_EQ(dcm::parse_status(*reply)->error, dcm::ErrorNumber::kCrc);
  EXPECT_EQ(server->decoder_stats().crc_errors, 1u);
  EXPECT_EQ(transact(port, dcm::ping(1), 1).size(), 1u) << "the next good packet is answered";
}

}  // namespace
}  // namespace mavi::sim

namespace mavi::sim {
namespace {

TEST_P(LineBus, ServosMoveBetweenInstructions) {
  serial::SerialPort port(link, 1'000'000);
  std::vector<std::uint8_t> one = {1}, velocity;
  dcm::put_le(velocity, 100, 4);
  transact(port, dcm::write(1, dcm::mx106_address::kOperatingMode, std::vector<std::uint8_t>{1}),
           1);
  transact(port, dcm::write(1, dcm::mx106_address::kTorqueEnable, one), 1);
  transact(port, dcm::write(1, dcm::mx106_address::kGoalVelocity, velocity), 1);
  std::this_thread::sleep_for(300ms);
  const auto r = transact(port, dcm::read(1, dcm::mx106_address::kPresentVelocity, 8), 1);
  ASSERT_EQ(r.size(), 1u);
  const auto data = dcm::parse_status(r[0])->data;
  EXPECT_GT(dcm::get_le(data, 0, 4), 90u) << "present velocity follows the goal";
  EXPECT_GT(dcm::get_le(data, 4, 4), 2048u + 200u) << "and the encoder counts";
}

TEST_P(LineBus, InjectedFaultsCorruptAndDelayReplies) {
  serial::SerialPort port(link, 1'000'000);
  BusLineServer::Faults faults;
  faults.extra_delay = 5ms;
  server->set_faults(faults);  // the server thread reads it between packets; fine for a test
  const auto start = Clock::now();
  ASSERT_EQ(transact(port, dcm::ping(1), 1).size(), 1u);
  EXPECT_GE(Clock::now() - start, 5ms);
  faults.extra_delay = 0us;
  faults.corrupt_fraction = 1.0;
  server->set_faults(faults);
  EXPECT_TRUE(transact(port, dcm::ping(1), 1, 30ms).empty())
      << "every byte corrupted: nothing decodes";
}

TEST_P(LineBus, ASecondPortIsRefusedWhileTheFirstIsOpen) {
  serial::SerialPort first(link, 1'000'000);
  EXPECT_THROW(serial::SerialPort(link, 1'000'000), serial::SerialError);
  EXPECT_EQ(transact(first, dcm::ping(1), 1).size(), 1u);  // the first keeps the line
}

INSTANTIATE_TEST_SUITE_P(Kinds, LineBus, ::testing::Values(LineKind::kSocket, LineKind::kPty),
                         [](const auto& info) {
                           return info.param == LineKind::kSocket ? std::string("Socket")
                                                                  : std::string("Pty");
                         });

TEST(SocketLine, TheLinkIsASocketAndAnOrdinaryFileIsNoSerialPort) {
  const std::string link = "/tmp/mavi_socket_line_test_" + std::to_string(getpid());
  {
    SimulatedBus bus;
    BusLineServer server(bus, link);
    std::atomic<bool> stop{false};
    std::thread serving([&] { server.run(stop); });
    {
      serial::SerialPort port(link, 1'000'000);
      EXPECT_TRUE(port.simulated_line());
    }
    stop = true;
    serving.join();
  }
  EXPECT_FALSE(std::filesystem::exists(link));  // the server removes its socket
  std::ofstream(link) << "not a line";
  EXPECT_THROW(serial::SerialPort(link, 1'000'000), serial::SerialError);
  std::filesystem::remove(link);
}

TEST(SocketLine, MalformedRecordsAreIgnoredAndTheLineServesOn) {
  const std::string link = "/tmp/mavi_socket_line_test_malformed_" + std::to_string(getpid());
  SimulatedBus bus;
  bus.add(SimulatedDevice(dcm::mx106(), 1));
  BusLineServer server(bus, link);
  std::atomic<bool> stop{false};
  std::thread serving([&] { server.run(stop); });
  // A client of its own, without SerialPort: records no port would send.
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, link.c_str(), link.size() + 1);
  ASSERT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  const std::vector<std::vector<std::uint8_t>> junk = {
      {0x07, 1, 2, 3},                  // an unknown kind
      {0x01, 0x40},                     // settings cut short
      {0x01, 0, 0, 0, 0, 0, 0},         // settings too long
      {0x01, 0, 0, 0, 0},               // a baud rate of 0
      {0x01, 0x40, 0x42, 0x0F, 0x00}};  // 1 000 000 again
  for (const auto& r : junk) ASSERT_EQ(::send(fd, r.data(), r.size(), 0), ssize_t(r.size()));
  std::vector<std::uint8_t> ping = {0x00};  // line bytes: a ping to device 1
  const auto wire = dcm::encode(dcm::ping(1));
  ping.insert(ping.end(), wire.begin(), wire.end());
  ASSERT_EQ(::send(fd, ping.data(), ping.size(), 0), ssize_t(ping.size()));
  dcm::PacketDecoder decoder;
  std::optional<dcm::Packet> reply;
  for (int i = 0; i < 100 && !reply; ++i) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    std::uint8_t record[serial::socket_line::kMaxRecord];
    const ssize_t n = ::recv(fd, record, sizeof record, 0);
    ASSERT_GT(n, 0);
    if (record[0] != 0x00) continue;  // the answer to the settings
    decoder.feed(std::span(record + 1, static_cast<std::size_t>(n - 1)));
    reply = decoder.next();
  }
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->id, 1);
  ::close(fd);
  stop = true;
  serving.join();
}

TEST(SocketLine, APortWithoutADeviceOnTheOtherEndSaysSo) {
  const std::string link = "/tmp/mavi_socket_line_test_silent_" + std::to_string(getpid());
  // A socket that is listened on but never served: the handshake gets no answer.
  SimulatedBus bus;
  BusLineServer server(bus, link);  // not run
  const auto start = Clock::now();
  EXPECT_THROW(serial::SerialPort(link, 1'000'000), serial::SerialError);
  EXPECT_LT(Clock::now() - start, 5s);
}

}  // namespace
}  // namespace mavi::sim
