#pragma once
// StereoSource over OpenCV's VideoCapture: either two devices or files (left, right), or one
// device or file whose frames hold the pair side by side (as many USB stereo cameras deliver
// it), split down the middle. A file is played at its own pace by the caller's timer and, with
// `loop`, starts again at its end.
#include <memory>
#include <string>

#include "mavi/camera/stereo_source.hpp"

namespace mavi::camera {

class VideoCaptureSource : public StereoSource {
 public:
  // `right` empty: `left` holds side-by-side pairs. A name that is all digits is a device index
  // (/dev/videoN). Throws std::runtime_error if a source cannot be opened.
  VideoCaptureSource(const std::string& left, const std::string& right, bool loop);
  ~VideoCaptureSource() override;
  bool grab(Frame& left, Frame& right) override;
  std::string describe() const override;

 private:
  struct Impl;  // OpenCV stays in the .cpp
  std::unique_ptr<Impl> impl_;
};

}  // namespace mavi::camera
