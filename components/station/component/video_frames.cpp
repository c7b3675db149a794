#include "video_frames.hpp"

#include <chrono>
#include <span>

#include "mavi/geometry/time_conversions.hpp"
#include "mavi/station/binary_frame.hpp"
#include "page_messages.hpp"

namespace mavi::station {
namespace {

std::int64_t ns_of(const builtin_interfaces::msg::Time& t) {
  return std::int64_t{t.sec()} * 1'000'000'000 + t.nanosec();
}

}  // namespace

VideoFrames::VideoFrames(int jpeg_quality)
    : jpeg_(codec::JpegEncoderOptions{.quality = jpeg_quality}) {}

void VideoFrames::view_captured(const builtin_interfaces::msg::Time& view_stamp, double capture_s) {
  captures_[ns_of(view_stamp)] = capture_s;
  while (captures_.size() > 64) captures_.erase(captures_.begin());
}

std::shared_ptr<const std::vector<std::uint8_t>> VideoFrames::frame(
    const std::string& stream, bool headset, const sensor_msgs::msg::Image& m, std::string& why) {
  if (m.encoding() != "rgb8" || m.step() != m.width() * 3 ||
      m.data().size() != std::size_t{m.width()} * m.height() * 3) {
    why = "a picture on " + stream + " that is not rgb8 of its size (" + m.encoding() + ")";
    return nullptr;
  }
  double capture = seconds(m.header().stamp());
  if (headset) {
    const auto it = captures_.find(ns_of(m.header().stamp()));
    if (it != captures_.end()) capture = it->second;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const codec::JpegResult r = jpeg_.encode(std::span(m.data()), static_cast<int>(m.width()),
                                           static_cast<int>(m.height()), jpeg_out_);
  encode_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++encodes_;
  if (!r) {
    why = "a picture on " + stream + " that does not encode: " + r.message;
    return nullptr;
  }
  ++encoded_;
  return std::make_shared<const std::vector<std::uint8_t>>(
      encode_frame(FrameKind::kVideo,
                   video_meta_json(stream, capture, ++seq_[stream], static_cast<int>(m.width()),
                                   static_cast<int>(m.height())),
                   jpeg_out_));
}

std::optional<double> VideoFrames::take_mean_encode_ms() {
  if (encodes_ == 0) return std::nullopt;
  const double ms = 1000 * encode_s_ / encodes_;
  encode_s_ = 0;
  encodes_ = 0;
  return ms;
}

}  // namespace mavi::station
