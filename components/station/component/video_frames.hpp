#pragma once
// The video frames the pages get (PROTOCOL.md, binary kind 1): each picture encoded to JPEG once,
// its binary frame built once and shared by every page that watches its stream. A headset view is
// stamped with its display time; the capture stamp its frame carries comes from
// headset/view_capture, kept here for the last views.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "builtin_interfaces/msg/Time.h"
#include "mavi/codec/jpeg_encoder.hpp"
#include "sensor_msgs/msg/Image.hpp"

namespace mavi::station {

class VideoFrames {
 public:
  explicit VideoFrames(int jpeg_quality);

  // A view pair stamped `view_stamp` was made from pictures taken at `capture_s`.
  void view_captured(const builtin_interfaces::msg::Time& view_stamp, double capture_s);

  // The frame of picture `m` on `stream`; `headset`: a view, whose capture stamp is looked up (its
  // own stamp when none came). Null, with `why`, for a picture that is not rgb8 of its size or does
  // not encode.
  std::shared_ptr<const std::vector<std::uint8_t>> frame(const std::string& stream, bool headset,
                                                         const sensor_msgs::msg::Image& m,
                                                         std::string& why);

  std::uint64_t encoded() const { return encoded_; }
  // The mean JPEG encode of the pictures since the last call, ms; nullopt when there were none.
  std::optional<double> take_mean_encode_ms();

 private:
  codec::JpegEncoder jpeg_;
  std::vector<std::uint8_t> jpeg_out_;        // kept across frames: no allocation per encode
  std::map<std::int64_t, double> captures_;   // view stamp (ns) -> capture (s), the last 64
  std::map<std::string, std::uint64_t> seq_;  // per stream
  std::uint64_t encoded_ = 0;
  double encode_s_ = 0;
  int encodes_ = 0;
};

}  // namespace mavi::station
