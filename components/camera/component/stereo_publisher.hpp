#pragma once
// Publishes stereo pairs as ROS 2 cameras do: <prefix>/left/image_raw and <prefix>/right/image_raw
// (sensor_msgs/Image, rgb8) with <prefix>/{left,right}/camera_info (sensor_msgs/CameraInfo: K, and
// P with the right camera's −f·baseline; distortion model plumb_bob for a pinhole, equidistant for
// a fisheye, with zero coefficients: the simulated lenses are ideal). Frames <frame>_left_optical
// and <frame>_right_optical.
#include <memory>
#include <string>

#include "mavi/camera/stereo_source.hpp"
#include "mavi/runtime/component.hpp"
#include "sensor_msgs/msg/CameraInfo.hpp"
#include "sensor_msgs/msg/Image.hpp"

namespace mavi::camera {

struct StereoIntrinsics {
  double focal_px = 0;  // fx = fy
  bool fisheye = false;
  double baseline_m = 0.06;
};

class StereoPublisher {
 public:
  StereoPublisher(ComponentContext& context, const std::string& prefix, const std::string& frame, StereoIntrinsics intrinsics);
  void publish(Frame&& left, Frame&& right, Time stamp);
  void set_intrinsics(const StereoIntrinsics& intrinsics) { intrinsics_ = intrinsics; }
  std::uint64_t published() const { return published_; }

 private:
  std::unique_ptr<sensor_msgs::msg::CameraInfo> info(const Frame& f, bool right, Time stamp) const;

  std::string frame_;
  StereoIntrinsics intrinsics_;
  std::shared_ptr<Publisher<sensor_msgs::msg::Image>> left_, right_;
  std::shared_ptr<Publisher<sensor_msgs::msg::CameraInfo>> left_info_, right_info_;
  std::uint64_t published_ = 0;
};

}  // namespace mavi::camera
