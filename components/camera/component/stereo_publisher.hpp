#pragma once
// Publishes stereo pairs as ROS 2 cameras do: <prefix>/left/image_raw and <prefix>/right/image_raw
// (sensor_msgs/Image, rgb8) with <prefix>/{left,right}/camera_info (sensor_msgs/CameraInfo: K, and
// P with the right camera's −f·baseline; distortion model plumb_bob for a pinhole, equidistant for
// a fisheye, with zero coefficients: the simulated lenses are ideal). Frames <frame>_left_optical
// and <frame>_right_optical. With a JPEG quality set, also
// <prefix>/{left,right}/image_raw/compressed (sensor_msgs/CompressedImage, as image_transport's
// compressed plugin names it) for links that leave the robot. With the head's orientation at
// capture, <prefix>/capture_orientation (geometry_msgs/QuaternionStamped in base_link, the frames'
// stamp): what re-projection on the client turns the picture from.
#include <array>
#include <memory>
#include <string>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/camera/stereo_source.hpp"
#include "mavi/runtime/component.hpp"
#include "sensor_msgs/msg/CameraInfo.hpp"
#include "sensor_msgs/msg/CompressedImage.hpp"
#include "sensor_msgs/msg/Image.hpp"

namespace mavi::camera {

struct StereoIntrinsics {
  double focal_px = 0;  // fx = fy
  bool fisheye = false;
  double baseline_m = 0.06;
};

class StereoPublisher {
 public:
  StereoPublisher(ComponentContext& context, const std::string& prefix, const std::string& frame,
                  StereoIntrinsics intrinsics);
  void publish(Frame&& left, Frame&& right, Time stamp);
  // The same, with the head's orientation (w, x, y, z in base_link) when the pair was captured.
  void publish(Frame&& left, Frame&& right, Time stamp,
               const std::array<double, 4>& capture_orientation);
  void set_jpeg_quality(int quality) { jpeg_quality_ = quality; }  // 0: no compressed topics
  void set_intrinsics(const StereoIntrinsics& intrinsics) { intrinsics_ = intrinsics; }
  std::uint64_t published() const { return published_; }

 private:
  std::unique_ptr<sensor_msgs::msg::CameraInfo> info(const Frame& f, bool right, Time stamp) const;

  std::string frame_;
  StereoIntrinsics intrinsics_;
  std::shared_ptr<Publisher<sensor_msgs::msg::Image>> left_, right_;
  std::shared_ptr<Publisher<sensor_msgs::msg::CameraInfo>> left_info_, right_info_;
  std::shared_ptr<Publisher<sensor_msgs::msg::CompressedImage>> left_jpeg_, right_jpeg_;
  std::shared_ptr<Publisher<geometry_msgs::msg::QuaternionStamped>> capture_;
  int jpeg_quality_ = 0;
  std::uint64_t published_ = 0;
};

}  // namespace mavi::camera
