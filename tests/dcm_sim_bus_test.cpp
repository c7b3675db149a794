// The DCM's bus master against the simulated bus, over a real pty: the scan, missing devices, and
// corrupted replies that must never come out as data.
#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "mavi/dcm/bus_master.hpp"
#include "mavi/sim/bus_line_server.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;

class DcmOnSimBus : public ::testing::Test {
 protected:
  void SetUp() override {
    layout = dcm::load_bus_layout(std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml");
    for (const auto& spec : layout.devices) {
      sim::SimulatedDevice device(*spec.model, spec.id);
      if (spec.is_servo())
        device.set_value("goal_position", 1000 + spec.id);  // a value to recognise
      bus.add(std::move(device));
    }
  }
  void serve() {
    link = "/tmp/mavi_dcm_sim_test_" + std::to_string(getpid());
    server = std::make_unique<sim::BusLineServer>(bus, link);
    thread = std::thread([this] { server->run(stop); });
  }
  void TearDown() override {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  std::vector<std::uint8_t> servo_ids() const {
    std::vector<std::uint8_t> ids;
    for (const auto& d : layout.devices) {
      if (d.is_servo()) ids.push_back(d.id);
    }
    return ids;
  }

  dcm::BusLayout layout;
  sim::SimulatedBus bus;
  std::string link;
  std::unique_ptr<sim::BusLineServer> server;
  std::atomic<bool> stop{false};
  std::thread thread;
};

TEST_F(DcmOnSimBus, TheScanFindsEveryDeviceOfTheLayout) {
  serve();
  serial::SerialPort port(link, layout.baud);
  dcm::BusMaster master(port);
  const auto report = dcm::scan_bus(master, layout, 20ms);
  EXPECT_TRUE(report.complete());
  EXPECT_EQ(report.present.size(), layout.devices.size());
}

TEST_F(DcmOnSimBus, AMissingServoIsReportedAndItsDataIsNeverInvented) {
  bus.remove(7);
  serve();
  serial::SerialPort port(link, layout.baud);
  dcm::BusMaster master(port);
  // 20 ms for a reply, as the scan above: 5 ms, on a machine loaded by a parallel build and ctest,
  // once took the gripper (id 11) for missing too.
  const auto report = dcm::scan_bus(master, layout, 20ms);
  EXPECT_EQ(report.missing, (std::vector<std::uint8_t>{7}));
  const auto ids = servo_ids();
  const auto replies =
      master.transact(dcm::sync_read(dcm::mx106_address::kGoalPosition, 4, ids), ids, 20ms);
  ASSERT_EQ(replies.size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == 7) {
      EXPECT_FALSE(replies[i]);
    } else {
      ASSERT_TRUE(replies[i]) << "ID " << int(ids[i]);
      EXPECT_EQ(dcm::get_le(replies[i]->data, 0, 4), 1000u + ids[i]);
    }
  }
  EXPECT_GE(master.stats().timeouts, 2u);  // the scan's ping and the sync read
}

TEST_F(DcmOnSimBus, CorruptedRepliesAreDroppedNeverPassedOn) {
  serve();
  sim::BusLineServer::Faults faults;
  faults.corrupt_fraction = 0.01;  // of reply bytes: about one reply in five is hit
  faults.seed = 7;
  server->set_faults(faults);
  serial::SerialPort port(link, layout.baud);
  dcm::BusMaster master(port);
  const auto ids = servo_ids();
  std::size_t received = 0, missing = 0;
  for (int cycle = 0; cycle < 100; ++cycle) {
    const auto replies =
        master.transact(dcm::sync_read(dcm::mx106_address::kGoalPosition, 4, ids), ids, 10ms);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (!replies[i]) {
        ++missing;
        continue;
      }
      ++received;
      ASSERT_EQ(replies[i]->data.size(), 4u);
      ASSERT_EQ(dcm::get_le(replies[i]->data, 0, 4), 1000u + ids[i])
          << "a corrupted value got through";
    }
  }
  EXPECT_GT(missing, 0u) << "the corruption did hit replies";
  EXPECT_GT(received, 1000u);
  EXPECT_GT(master.decoder_stats().crc_errors + master.stats().timeouts, 0u);
}

}  // namespace
