#pragma once
// Re-projection of a camera image to where the head is now (OpenCV inside, none in this header).
//
// A picture taken with the head at orientation C (the capture), shown to a head now at D (the
// display), must be turned by the rotation between them so that the world stays where it is:
// each display pixel's ray, in the display head's frame, goes to the world by D, back into the
// capture head's frame by C⁻¹, and is looked up in the picture. For a pinhole camera this is the
// rotation-only homography H = K_c · Rᵀ_opt(C⁻¹ D) · K_d⁻¹ (the optical frames' axes: x right,
// y down, z along the line of sight; the head's: x along the line of sight, y left, z up); for a
// fisheye (equidistant, r = f θ) the ray's angle from the axis gives the radius: a remap. The
// cameras sit a few centimetres off the PTRU's axes, so a rotation also moves them a little; that
// parallax is ignored (the world is far compared with it). What the picture does not contain is
// black, and its share of the display is returned.
//
// How (src/reprojection.cpp, src/pinhole_map.cpp, src/fisheye_map.cpp): cv::remap on a
// fixed-point map; pinhole, computed exactly per pixel over the covered pixels' bounding box and
// remapped strip by strip as it is made; fisheye, computed exactly at every 8th display pixel in
// each direction and bilinearly in between. The picture's edge is repeated for the half pixel
// beyond it. OpenCV's bilinear sampling is fixed-point (positions in 1/32 pixel): next to the
// double-precision
// per-pixel loop this replaced (tools/reprojection_reference.hpp) the views differ by well under
// one grey level on average (reprojection_test). OpenCV spreads the work over as many threads as
// cv::setNumThreads allows: the process's setting (mavi::HeadsetView sets one thread, for the CPU).
#include <cstdint>
#include <vector>

#include "mavi/ptru/rotation.hpp"

namespace mavi::ptru {

struct Intrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // px; pixel centres at integers (OpenCV's convention)
  bool fisheye = false;                   // equidistant
  // A pinhole view of `fov` (full horizontal angle) on width × height, principal point centred.
  static Intrinsics pinhole(int width, int height, double fov);
  // A camera reproject() takes: a size in [1, 16384] (16-bit map coordinates), finite positive
  // focal lengths, a finite principal point.
  bool valid() const;
  bool operator==(const Intrinsics&) const = default;
};

// The view's orientation in the capture camera's optical frame: the rotation R_opt(C⁻¹ D) above,
// which takes a ray in the display's optical frame into the capture camera's. It is what the
// headset frames are on tf: the view is the camera's optical frame at capture, turned by it.
Eigen::Quaterniond view_rotation(const Eigen::Quaterniond& capture,
                                 const Eigen::Quaterniond& display);

// `source` and `out` are rgb8, row-major; `out` is resized to the display's size (its storage is
// kept when it has that size already, and every byte is written). `view` is a pinhole (its fisheye
// flag is not read). A display pixel is covered when its ray lands in the picture, up to half a
// pixel beyond its edge pixels' centres, and, for a fisheye, within the lens's field of view (half
// of it is the image's half width over fx); the rest is black.
// Returns the share of display pixels the picture does not cover. Pinhole: exact, the covered
// pixels of each display row being one interval, bounded by the picture's four edges and its
// plane. Fisheye: counted pixel by pixel on the interpolated map (within a few hundredths of a
// pixel of the exact one), so within 0.1 % of the display of the exact count (reprojection_test).
// The scratch (maps, row intervals) is per thread: calls from several threads do not share it. The
// map is kept for the next call on the thread (one per lens model), which reuses it when the
// lenses and the turn are the same (the other eye of a pair).
// Throws std::invalid_argument on intrinsics that are not a camera's (a size not in 1..16384, a
// focal length not positive, a non-finite value), a `source` not of the camera's size, or an
// orientation that is not a rotation (zero or not finite); `out` is then left as it was.
double reproject(const std::vector<std::uint8_t>& source, const Intrinsics& camera,
                 const Eigen::Quaterniond& capture, const Eigen::Quaterniond& display,
                 const Intrinsics& view, std::vector<std::uint8_t>& out);

}  // namespace mavi::ptru
