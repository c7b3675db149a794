#pragma once
// Where a stereo pair comes from, behind one interface: the simulator renders it from the world
// (mavi/sim/stereo_renderer.hpp), a robot grabs it from its cameras through OpenCV's VideoCapture
// (video_capture_source.hpp: two devices, or one video of side-by-side pairs). The publishers are
// the same for both. No OpenCV in this header.
#include <cstdint>
#include <string>
#include <vector>

namespace mavi::camera {

struct Frame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // rgb8, row-major
};

class StereoSource {
 public:
  virtual ~StereoSource() = default;
  // The next pair; false when there is none (the device is gone, the file ended).
  virtual bool grab(Frame& left, Frame& right) = 0;
  virtual std::string describe() const = 0;
};

}  // namespace mavi::camera
