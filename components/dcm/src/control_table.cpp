#include "mavi/dcm/control_table.hpp"

namespace mavi::dcm {

const ControlItem* DeviceModel::find(const std::string& item_name) const {
  for (const auto& i : items) {
    if (i.name == item_name) return &i;
  }
  return nullptr;
}

const ControlItem* DeviceModel::at(std::uint16_t address) const {
  for (const auto& i : items) {
    if (i.address == address) return &i;
  }
  return nullptr;
}

const DeviceModel& mx106() {
  // name, address, size, writable, eeprom, signed, min, max, initial
  static const DeviceModel model{
      321,
      "MX-106(2.0)",
      147,
      {
          {"model_number", 0, 2, false, true, false, 0, 65535, 321},
          {"model_information", 2, 4, false, true, false, 0, 0xFFFFFFFF, 0},
          {"firmware_version", 6, 1, false, true, false, 0, 255, 45},
          {"id", 7, 1, true, true, false, 0, 252, 1},
          {"baud_rate", 8, 1, true, true, false, 0, 7, 1},
          {"return_delay_time", 9, 1, true, true, false, 0, 254, 250},
          {"drive_mode", 10, 1, true, true, false, 0, 5, 0},
          {"operating_mode", 11, 1, true, true, false, 0, 16, 3},
          {"secondary_id", 12, 1, true, true, false, 0, 255, 255},
          {"protocol_type", 13, 1, true, true, false, 1, 2, 2},
          {"homing_offset", 20, 4, true, true, true, -1044479, 1044479, 0},
          {"moving_threshold", 24, 4, true, true, false, 0, 1023, 10},
          {"temperature_limit", 31, 1, true, true, false, 0, 100, 80},
          {"max_voltage_limit", 32, 2, true, true, false, 95, 160, 160},
          {"min_voltage_limit", 34, 2, true, true, false, 95, 160, 95},
          {"pwm_limit", 36, 2, true, true, false, 0, 885, 885},
          {"current_limit", 38, 2, true, true, false, 0, 2047, 2047},
          {"acceleration_limit", 40, 4, true, true, false, 0, 32767, 32767},
          {"velocity_limit", 44, 4, true, true, false, 0, 1023, 210},
          {"max_position_limit", 48, 4, true, true, false, 0, 4095, 4095},
          {"min_position_limit", 52, 4, true, true, false, 0, 4095, 0},
          {"shutdown", 63, 1, true, true, false, 0, 255, 52},
          {"torque_enable", 64, 1, true, false, false, 0, 1, 0},
          {"led", 65, 1, true, false, false, 0, 1, 0},
          {"status_return_level", 68, 1, true, false, false, 0, 2, 2},
          {"registered_instruction", 69, 1, false, false, false, 0, 1, 0},
          {"hardware_error_status", 70, 1, false, false, false, 0, 255, 0},
          {"velocity_i_gain", 76, 2, true, false, false, 0, 16383, 1920},
          {"velocity_p_gain", 78, 2, true, false, false, 0, 16383, 100},
          {"position_d_gain", 80, 2, true, false, false, 0, 16383, 0},
          {"position_i_gain", 82, 2, true, false, false, 0, 16383, 0},
          {"position_p_gain", 84, 2, true, false, false, 0, 16383, 850},
          {"feedforward_2nd_gain", 88, 2, true, false, false, 0, 16383, 0},
          {"feedforward_1st_gain", 90, 2, true, false, false, 0, 16383, 0},
          // Bus Watchdog, 20 ms units: reads -1 once it fired (the servo stopped because nobody
          // spoke to it for that long); writes take 0..127, and 0 clears the error.
          {"bus_watchdog", 98, 1, true, false, true, 0, 127, 0},
          {"goal_pwm", 100, 2, true, false, true, -885, 885, 0},
          {"goal_current", 102, 2, true, false, true, -2047, 2047, 0},
          {"goal_velocity", 104, 4, true, false, true, -1023, 1023, 0},
          {"profile_acceleration", 108, 4, true, false, false, 0, 32767, 0},
          {"profile_velocity", 112, 4, true, false, false, 0, 32767, 0},
          {"goal_position", 116, 4, true, false, true, -1048575, 1048575, 2048},
          {"realtime_tick", 120, 2, false, false, false, 0, 32767, 0},
          {"moving", 122, 1, false, false, false, 0, 1, 0},
          {"moving_status", 123, 1, false, false, false, 0, 255, 0},
          {"present_pwm", 124, 2, false, false, true, -885, 885, 0},
          {"present_current", 126, 2, false, false, true, -2047, 2047, 0},
          {"present_velocity", 128, 4, false, false, true, -1023, 1023, 0},
          {"present_position", 132, 4, false, false, true, -2147483647, 2147483647, 2048},
          {"velocity_trajectory", 136, 4, false, false, true, -1023, 1023, 0},
          {"position_trajectory", 140, 4, false, false, true, -2147483647, 2147483647, 2048},
          {"present_input_voltage", 144, 2, false, false, false, 95, 160, 120},
          {"present_temperature", 146, 1, false, false, false, 0, 100, 30},
      },
      {
          {"goal_pwm", "pwm_limit", "", {}},
          {"goal_current", "current_limit", "", {}},
          {"goal_velocity", "velocity_limit", "", {}},
          // Position limits bound the goal in position mode only (extended and current-based
          // position modes are multi-turn).
          {"goal_position", "max_position_limit", "min_position_limit", {3}},
      }};
  return model;
}

namespace {

// The first 14 bytes of every module follow the servo table (model number, firmware, ID, baud,
// return delay), so a generic master can ping and configure them like any Dynamixel device.
std::vector<ControlItem> module_header(std::uint16_t model_number) {
  return {
      {"model_number", 0, 2, false, true, false, 0, 65535, model_number},
      {"firmware_version", 6, 1, false, true, false, 0, 255, 1},
      {"id", 7, 1, true, true, false, 0, 252, 1},
      {"baud_rate", 8, 1, true, true, false, 0, 7, 3},
      {"return_delay_time", 9, 1, true, true, false, 0, 254, 0},
      {"torque_enable", 64, 1, true, false, false, 0, 1,
       0},  // here: "measuring"; EEPROM lock as on servos
      {"status_return_level", 68, 1, true, false, false, 0, 2, 2},
      {"hardware_error_status", 70, 1, false, false, false, 0, 255, 0},
  };
}

// A sensor module: the common header, then its read-only outputs.
DeviceModel module_model(std::uint16_t number, const char* name, std::uint16_t size,
                         const std::vector<ControlItem>& outputs) {
  DeviceModel m{number, name, size, module_header(number), {}};
  m.items.insert(m.items.end(), outputs.begin(), outputs.end());
  return m;
}

}  // namespace

const DeviceModel& imu_module() {
  static const DeviceModel model = [] {
    // BNO055 register units: quaternion 2^-14, angular velocity 1/16 °/s, linear acceleration
    // 1/100 m/s², calibration status 2 bits each for system/gyro/accelerometer/magnetometer.
    const std::vector<ControlItem> outputs = {
        {"quaternion_w", 128, 2, false, false, true, -32768, 32767, 16384},
        {"quaternion_x", 130, 2, false, false, true, -32768, 32767, 0},
        {"quaternion_y", 132, 2, false, false, true, -32768, 32767, 0},
        {"quaternion_z", 134, 2, false, false, true, -32768, 32767, 0},
        {"gyro_x", 136, 2, false, false, true, -32768, 32767, 0},
        {"gyro_y", 138, 2, false, false, true, -32768, 32767, 0},
        {"gyro_z", 140, 2, false, false, true, -32768, 32767, 0},
        {"linear_acceleration_x", 142, 2, false, false, true, -32768, 32767, 0},
        {"linear_acceleration_y", 144, 2, false, false, true, -32768, 32767, 0},
        {"linear_acceleration_z", 146, 2, false, false, true, -32768, 32767, 0},
        {"calibration_status", 148, 1, false, false, false, 0, 255, 0xFF},
        {"sample_counter", 150, 2, false, false, false, 0, 65535, 0},
    };
    return module_model(0x4D01, "MAVI-IMU", 160, outputs);
  }();
  return model;
}

const DeviceModel& ultrasonic_module() {
  static const DeviceModel model =
      module_model(0x4D02, "MAVI-US", 136,
                   {
                       {"distance_mm", 128, 2, false, false, false, 0, 65535, 0},  // 0: no echo
                       {"sample_counter", 130, 2, false, false, false, 0, 65535, 0},
                   });
  return model;
}

const DeviceModel& force_module() {
  static const DeviceModel model = [] {
    // Eight strain-gauge channels (four wheels, lift, shoulder, elbow, gripper) in 0.01 N.
    std::vector<ControlItem> outputs;
    for (int c = 0; c < 8; ++c) {
      outputs.push_back({"force_" + std::to_string(c), static_cast<std::uint16_t>(128 + 2 * c), 2,
                         false, false, true, -32768, 32767, 0});
    }
    outputs.push_back({"sample_counter", 144, 2, false, false, false, 0, 65535, 0});
    return module_model(0x4D03, "MAVI-FORCE", 148, outputs);
  }();
  return model;
}

const DeviceModel* find_model(const std::string& name) {
  for (const DeviceModel* m : {&mx106(), &imu_module(), &ultrasonic_module(), &force_module()}) {
    if (m->name == name) return m;
  }
  return nullptr;
}

std::vector<std::string> model_names() {
  return {mx106().name, imu_module().name, ultrasonic_module().name, force_module().name};
}

}  // namespace mavi::dcm
