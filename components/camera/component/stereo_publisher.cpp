#include "stereo_publisher.hpp"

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
    : log_(context.log()), frame_(frame), intrinsics_(intrinsics) {
  left_ = context.create_publisher(kLeftImage, prefix);
  right_ = context.create_publisher(kRightImage, prefix);
  left_info_ = context.create_publisher(kLeftInfo, prefix);
  right_info_ = context.create_publisher(kRightInfo, prefix);
  left_jpeg_ = context.create_publisher(kLeftJpeg, prefix);
  right_jpeg_ = context.create_publisher(kRightJpeg, prefix);
  capture_ = context.create_publisher(kCaptureOrientation, prefix);
}

void StereoPublisher::set_jpeg_quality(int quality) {
  if (quality > 0) jpeg_.set_options({.quality = quality});
  jpeg_quality_ = quality;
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

std::unique_ptr<sensor_msgs::msg::CompressedImage> StereoPublisher::jpeg(const Frame& f, bool right,
                                                                         Time t) {
  auto m = std::make_unique<sensor_msgs::msg::CompressedImage>();
  stamp(m->header(), t, frame_ + (right ? "_right_optical" : "_left_optical"));
  // As image_transport's compressed plugin names a JPEG of an rgb8 image (what OpenCV decodes it
  // to is bgr8); the JPEG itself is YCbCr either way.
  m->format("rgb8; jpeg compressed bgr8");
  // Straight into the message's vector: one allocation of the JPEG's exact size, the encoder's
  // worst-case buffer being its own and kept.
  const codec::JpegResult r = jpeg_.encode(f.rgb, f.width, f.height, m->data());
  if (!r) {
    log_.warn(std::string(right ? "the right" : "the left") +
              " frame is not encoded, no JPEG: " + r.message);
    return nullptr;
  }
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
    if (auto m = jpeg(left, false, t)) left_jpeg_->publish(std::move(m));
    if (auto m = jpeg(right, true, t)) right_jpeg_->publish(std::move(m));
  }
  left_->publish(image(std::move(left), false));
  right_->publish(image(std::move(right), true));
  ++published_;
}

}  // namespace mavi::camera
