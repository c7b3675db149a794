#include "stereo_publisher.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mavi/runtime/stamp.hpp"

namespace mavi::camera {

std::vector<TopicDescription> StereoPublisher::describe(const std::string& rate,
                                                        const std::string& condition) {
  std::vector<TopicDescription> topics = {kLeftImage.describe(),         kRightImage.describe(),
                                          kLeftInfo.describe(),          kRightInfo.describe(),
                                          kLeftJpeg.describe(),          kRightJpeg.describe(),
                                          kCaptureOrientation.describe()};
  for (TopicDescription& t : topics) {
    t.rate = rate;
    t.condition = condition;
  }
  return topics;
}

StereoPublisher::StereoPublisher(ComponentContext& context, const std::string& prefix,
                                 const std::string& frame, StereoIntrinsics intrinsics)
    : frame_(frame), intrinsics_(intrinsics) {
  left_ = context.create_publisher(kLeftImage, prefix);
  right_ = context.create_publisher(kRightImage, prefix);
  left_info_ = context.create_publisher(kLeftInfo, prefix);
  right_info_ = context.create_publisher(kRightInfo, prefix);
  left_jpeg_ = context.create_publisher(kLeftJpeg, prefix);
  right_jpeg_ = context.create_publisher(kRightJpeg, prefix);
  capture_ = context.create_publisher(kCaptureOrientation, prefix);
}

void StereoPublisher::publish(Frame&& left, Frame&& right, Time t, const std::array<double, 4>& q) {
  auto m = std::make_unique<geometry_msgs::msg::QuaternionStamped>();
  stamp(m->header(), t, "base_link");
  m->quaternion().w(q[0]);
  m->quaternion().x(q[1]);
  m->quaternion().y(q[2]);
  m->quaternion().z(q[3]);
  capture_->publish(std::move(m));  // first, so that a client has it when the frames arrive
  publish(std::move(left), std::move(right), t);
}

std::unique_ptr<sensor_msgs::msg::CameraInfo> StereoPublisher::info(const Frame& f, bool right,
                                                                    Time t) const {
  auto m = std::make_unique<sensor_msgs::msg::CameraInfo>();
  stamp(m->header(), t, frame_ + (right ? "_right_optical" : "_left_optical"));
  m->width(static_cast<std::uint32_t>(f.width));
  m->height(static_cast<std::uint32_t>(f.height));
  const double fx = intrinsics_.focal_px, cx = f.width / 2.0 - 0.5, cy = f.height / 2.0 - 0.5;
  m->distortion_model(intrinsics_.fisheye ? "equidistant" : "plumb_bob");
  m->d(std::vector<double>(intrinsics_.fisheye ? 4 : 5, 0.0));
  m->k({fx, 0, cx, 0, fx, cy, 0, 0, 1});
  m->r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  // The right camera's projection carries the baseline: Tx = −fx · B.
  m->p({fx, 0, cx, right ? -fx * intrinsics_.baseline_m : 0.0, 0, fx, cy, 0, 0, 0, 1, 0});
  return m;
}

void StereoPublisher::publish(Frame&& left, Frame&& right, Time t) {
  auto image = [&](Frame&& f, bool is_right) {
    auto m = std::make_unique<sensor_msgs::msg::Image>();
    stamp(m->header(), t, frame_ + (is_right ? "_right_optical" : "_left_optical"));
    m->width(static_cast<std::uint32_t>(f.width));
    m->height(static_cast<std::uint32_t>(f.height));
    m->encoding("rgb8");
    m->is_bigendian(0);
    m->step(static_cast<std::uint32_t>(f.width * 3));
    m->data(std::move(f.rgb));
    return m;
  };
  left_info_->publish(info(left, false, t));
  right_info_->publish(info(right, true, t));
  if (jpeg_quality_ > 0) {
    auto jpeg = [&](const Frame& f, bool is_right) {
      auto m = std::make_unique<sensor_msgs::msg::CompressedImage>();
      stamp(m->header(), t, frame_ + (is_right ? "_right_optical" : "_left_optical"));
      m->format("rgb8; jpeg compressed bgr8");
      cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data())), bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      std::vector<std::uint8_t> bytes;
      cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality_});
      m->data(std::move(bytes));
      return m;
    };
    left_jpeg_->publish(jpeg(left, false));
    right_jpeg_->publish(jpeg(right, true));
  }
  left_->publish(image(std::move(left), false));
  right_->publish(image(std::move(right), true));
  ++published_;
}

}  // namespace mavi::camera
