#include "mavi/camera/video_capture_source.hpp"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace mavi::camera {

struct VideoCaptureSource::Impl {
  std::string left_name, right_name;
  bool loop = false;
  bool files = false;
  cv::VideoCapture left, right;
  cv::Mat bgr, rgb;
};

namespace {

bool open(cv::VideoCapture& capture, const std::string& name) {
  const bool device = !name.empty() && std::all_of(name.begin(), name.end(),
                                                   [](unsigned char c) { return std::isdigit(c); });
  return device ? capture.open(std::stoi(name)) : capture.open(name);
}

void to_frame(const cv::Mat& bgr, cv::Mat& rgb, Frame& out) {
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
}

}  // namespace

VideoCaptureSource::VideoCaptureSource(const std::string& left, const std::string& right, bool loop)
    : impl_(std::make_unique<Impl>()) {
  // OpenCV's own warnings for a camera that is not there would repeat at every retry; the
  // exception below says it once, in our words.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  impl_->left_name = left;
  impl_->right_name = right;
  impl_->loop = loop;
  impl_->files = !left.empty() && !std::isdigit(static_cast<unsigned char>(left[0]));
  if (!open(impl_->left, left)) throw std::runtime_error("cannot open video source '" + left + "'");
  if (!right.empty() && !open(impl_->right, right))
    throw std::runtime_error("cannot open video source '" + right + "'");
}

VideoCaptureSource::~VideoCaptureSource() = default;

bool VideoCaptureSource::grab(Frame& left, Frame& right) {
  auto read = [this](cv::VideoCapture& capture, cv::Mat& into) {
    if (capture.read(into) && !into.empty()) return true;
    if (!impl_->loop || !impl_->files) return false;
    capture.set(cv::CAP_PROP_POS_FRAMES, 0);  // the file ended: from the start
    return capture.read(into) && !into.empty();
  };
  if (impl_->right_name.empty()) {
    if (!read(impl_->left, impl_->bgr) || impl_->bgr.cols < 2) return false;
    const int half = impl_->bgr.cols / 2;
    to_frame(impl_->bgr(cv::Rect(0, 0, half, impl_->bgr.rows)), impl_->rgb, left);
    to_frame(impl_->bgr(cv::Rect(half, 0, half, impl_->bgr.rows)), impl_->rgb, right);
    return true;
  }
  if (!read(impl_->left, impl_->bgr)) return false;
  to_frame(impl_->bgr, impl_->rgb, left);
  if (!read(impl_->right, impl_->bgr)) return false;
  to_frame(impl_->bgr, impl_->rgb, right);
  return true;
}

std::string VideoCaptureSource::describe() const {
  return impl_->right_name.empty() ? "side-by-side pairs from " + impl_->left_name
                                   : "left " + impl_->left_name + ", right " + impl_->right_name;
}

}  // namespace mavi::camera
