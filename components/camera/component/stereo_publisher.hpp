#pragma once
// Publishes stereo pairs as ROS 2 cameras do: <prefix>/left/image_raw and <prefix>/right/image_raw
// (sensor_msgs/Image, rgb8) with <prefix>/{left,right}/camera_info (sensor_msgs/CameraInfo: K, and
// P with the right camera's −f·baseline; distortion model plumb_bob for a pinhole, equidistant for
// a fisheye, with zero coefficients: the simulated lenses are ideal). Frames <frame>_left_optical
// and <frame>_right_optical. With a JPEG quality set, also
// <prefix>/{left,right}/image_raw/compressed (sensor_msgs/CompressedImage, as image_transport's
// compressed plugin names it) for links that leave the robot: libturbojpeg straight from the rgb8
// frame, 4:2:0, its handle and output buffer kept across frames (mavi/codec/jpeg_encoder.hpp). With
// the head's orientation at capture, <prefix>/capture_orientation (geometry_msgs/QuaternionStamped
// in base_link, the frames' stamp): what re-projection on the client turns the picture from.
//
// Its topics are declared once, here, as ports: both components that publish through it
// (mavi::StereoCamera and mavi::Simulator) list them in their describe() with
// StereoPublisher::describe(), and the constructor creates them from the same ports, <prefix>
// filled with its `prefix`. Inline variables, so that they are initialised before the
// RegisterComponent static of each translation unit that includes this header (it calls
// describe() during static initialisation).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/camera/stereo_source.hpp"
#include "mavi/codec/jpeg_encoder.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/port.hpp"
#include "sensor_msgs/msg/CameraInfo.hpp"
#include "sensor_msgs/msg/CompressedImage.hpp"
#include "sensor_msgs/msg/Image.hpp"

namespace mavi::camera {

// Every topic is created at construction, whatever is published later: the compressed ones only
// carry pictures with a JPEG quality set, the capture orientation only when the caller knows it.
// Their rate is the owner's (its rate parameter), given to describe().
inline const auto kLeftImage = publishes<sensor_msgs::msg::Image>(
    "<prefix>/left/image_raw", Qos::sensor_data(), "", "rgb8, frame <frame>_left_optical");
inline const auto kRightImage = publishes<sensor_msgs::msg::Image>(
    "<prefix>/right/image_raw", Qos::sensor_data(), "", "rgb8, frame <frame>_right_optical");
inline const auto kLeftInfo = publishes<sensor_msgs::msg::CameraInfo>(
    "<prefix>/left/camera_info", Qos::sensor_data(), "", "intrinsics K and P of the left camera");
inline const auto kRightInfo = publishes<sensor_msgs::msg::CameraInfo>(
    "<prefix>/right/camera_info", Qos::sensor_data(), "",
    "intrinsics of the right camera, the baseline in P (Tx = -f * baseline)");
inline const auto kLeftJpeg = publishes<sensor_msgs::msg::CompressedImage>(
    "<prefix>/left/image_raw/compressed", Qos::sensor_data(), "",
    "JPEG of the left image, for links off the robot; only while jpeg_quality > 0");
inline const auto kRightJpeg = publishes<sensor_msgs::msg::CompressedImage>(
    "<prefix>/right/image_raw/compressed", Qos::sensor_data(), "",
    "JPEG of the right image, for links off the robot; only while jpeg_quality > 0");
inline const auto kCaptureOrientation = publishes<geometry_msgs::msg::QuaternionStamped>(
    "<prefix>/capture_orientation", Qos::sensor_data(), "",
    "the head in base_link when the pair was taken (the pair's stamp), before the pair; only "
    "when the head's orientation is known");

struct StereoIntrinsics {
  double focal_px = 0;  // fx = fy
  bool fisheye = false;
  double baseline_m = 0.06;
};

class StereoPublisher {
 public:
  // The ports above, as the describe() of a component publishing through a StereoPublisher lists
  // them: at its `rate` (its rate parameter's name), created under its `condition` (empty:
  // always).
  static std::vector<TopicDescription> describe(const std::string& rate,
                                                const std::string& condition = "");

  // Creates every port, <prefix> filled with `prefix`.
  StereoPublisher(ComponentContext& context, const std::string& prefix, const std::string& frame,
                  StereoIntrinsics intrinsics);
  void publish(Frame&& left, Frame&& right, Time stamp);
  // The same, with the head's orientation (w, x, y, z in base_link) when the pair was captured.
  void publish(Frame&& left, Frame&& right, Time stamp,
               const std::array<double, 4>& capture_orientation);
  // 0: no compressed topics; else 1..100 (std::invalid_argument beyond).
  void set_jpeg_quality(int quality);
  void set_intrinsics(const StereoIntrinsics& intrinsics) { intrinsics_ = intrinsics; }
  std::uint64_t published() const { return published_; }

 private:
  std::unique_ptr<sensor_msgs::msg::CameraInfo> info(const Frame& f, bool right, Time stamp) const;
  // The frame as JPEG; null (and a warning) when it cannot be encoded.
  std::unique_ptr<sensor_msgs::msg::CompressedImage> jpeg(const Frame& f, bool right, Time stamp);

  Logger log_;
  std::string frame_;
  StereoIntrinsics intrinsics_;
  std::shared_ptr<Publisher<sensor_msgs::msg::Image>> left_, right_;
  std::shared_ptr<Publisher<sensor_msgs::msg::CameraInfo>> left_info_, right_info_;
  std::shared_ptr<Publisher<sensor_msgs::msg::CompressedImage>> left_jpeg_, right_jpeg_;
  std::shared_ptr<Publisher<geometry_msgs::msg::QuaternionStamped>> capture_;
  int jpeg_quality_ = 0;
  codec::JpegEncoder jpeg_;
  std::uint64_t published_ = 0;
};

}  // namespace mavi::camera
