#pragma once
// mavi::Lidar — the RPLIDAR A2 driver: it speaks the device's serial protocol to a real or
// simulated device, checks every sample (rplidar_protocol.hpp, scan_assembler.hpp), assembles
// revolutions and publishes them.
//
// Publishes  scan        sensor_msgs/LaserScan   every revolution (10 Hz), frame `frame_id`
// Where the laser sits is the robot description's (params/mavi.urdf, link `laser`): the robot
// state publisher puts base_link -> laser on tf_static, the driver does not.
//
// Start-up and recovery, as a driver for the real sensor must: open the port (retried every
// second while it is missing), STOP, GET_HEALTH (an error status gets a RESET and another try),
// GET_INFO (logged), SCAN. No valid sample for `data_timeout_s` restarts the sequence (the device
// stopped, was reset, or only garbage arrives); a port error reopens it. Diagnostics: state,
// revolutions, rejected bytes and samples, restarts, the device's model, firmware and serial.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mavi/lidar/rplidar_protocol.hpp"
#include "mavi/lidar/scan_assembler.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/serial/serial_port.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"

namespace mavi::lidar {

class LidarComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit LidarComponent(ComponentContext& context);

  void on_start() override;
  void on_stop() override;

 private:
  enum class State { kDisconnected, kAwaitHealth, kAwaitInfo, kAwaitScan, kScanning };
  void poll();
  void restart(const std::string& why);
  void send(Command command);
  // The data of a response of `type`, once its descriptor and `length` bytes have arrived.
  std::optional<std::vector<std::uint8_t>> take_response(std::uint8_t type, std::size_t length);
  void publish(const Scan& scan);
  void update_diagnostics();
  static const char* name_of(State s);

  std::string port_path_;
  std::uint32_t baud_;
  std::string frame_id_;
  double data_timeout_s_;
  std::unique_ptr<serial::SerialPort> port_;
  State state_ = State::kDisconnected;
  Time state_since_{};
  Time last_sample_{};
  Time next_open_{};
  std::vector<std::uint8_t> pending_;  // bytes of a response being awaited
  SampleStream samples_;
  ScanAssembler assembler_;
  std::uint64_t revolutions_ = 0, restarts_ = 0, health_resets_ = 0;
  std::string device_;
  bool reported_missing_ = false;
  std::shared_ptr<Publisher<sensor_msgs::msg::LaserScan>> scans_;
};

}  // namespace mavi::lidar
