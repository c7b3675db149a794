#include "reprojection_reference.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::ptru::reference {
namespace {

void sample(const std::vector<std::uint8_t>& src, int w, int h, double u, double v,
            std::uint8_t* px) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  const double fu = u - u0, fv = v - v0;
  for (int c = 0; c < 3; ++c) {
    double acc = 0;
    for (int dv = 0; dv < 2; ++dv) {
      for (int du = 0; du < 2; ++du) {
        const int x = std::clamp(u0 + du, 0, w - 1), y = std::clamp(v0 + dv, 0, h - 1);
        acc += (du ? fu : 1 - fu) * (dv ? fv : 1 - fv) *
               src[(static_cast<std::size_t>(y) * w + x) * 3 + c];
      }
    }
    px[c] = static_cast<std::uint8_t>(std::lround(acc));
  }
}

}  // namespace

double reproject(const std::vector<std::uint8_t>& source, const Intrinsics& cam,
                 const Eigen::Quaterniond& capture, const Eigen::Quaterniond& display,
                 const Intrinsics& view, std::vector<std::uint8_t>& out) {
  out.assign(static_cast<std::size_t>(view.width) * view.height * 3, 0);
  // The rotation from the display's optical frame into the capture camera's, as columns.
  const Eigen::Quaterniond turn = view_rotation(capture, display);
  Vec3 col[3];
  for (int i = 0; i < 3; ++i) {
    Vec3 e{0, 0, 0};
    e[static_cast<std::size_t>(i)] = 1;
    col[i] = rotate(turn, e);
  }
  std::size_t uncovered = 0;
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const double ox = (u - view.cx) / view.fx, oy = (v - view.cy) / view.fy;
      // The display ray in the capture camera's optical frame: M · (ox, oy, 1), M = R_opt.
      const double x = col[0][0] * ox + col[1][0] * oy + col[2][0];
      const double y = col[0][1] * ox + col[1][1] * oy + col[2][1];
      const double z = col[0][2] * ox + col[1][2] * oy + col[2][2];
      double su, sv;
      if (cam.fisheye) {
        const double r = std::hypot(x, y), theta = std::atan2(r, z);
        // Beyond the lens's field of view (half of it is the image's half width over f) there is
        // no light: the corners of a fisheye picture are black, not picture.
        if (theta > (cam.width / 2.0) / cam.fx) {
          ++uncovered;
          continue;
        }
        const double scale = r > 1e-12 ? theta / r : 1.0 / std::max(z, 1e-12);
        su = cam.fx * x * scale + cam.cx;
        sv = cam.fy * y * scale + cam.cy;
      } else {
        if (z <= 1e-9) {
          ++uncovered;
          continue;
        }
        su = cam.fx * x / z + cam.cx;
        sv = cam.fy * y / z + cam.cy;
      }
      if (su < -0.5 || sv < -0.5 || su > cam.width - 0.5 || sv > cam.height - 0.5) {
        ++uncovered;
        continue;
      }
      sample(source, cam.width, cam.height, su, sv,
             &out[(static_cast<std::size_t>(v) * view.width + u) * 3]);
    }
  }
  return static_cast<double>(uncovered) / (static_cast<double>(view.width) * view.height);
}

std::vector<std::uint8_t> render_world(const Intrinsics& k, const Eigen::Quaterniond& head,
                                       const WorldLight& world) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(k.width) * k.height * 3);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      double x = (u - k.cx) / k.fx, y = (v - k.cy) / k.fy, z = 1;
      if (k.fisheye) {
        const double theta = std::hypot(x, y), s = theta > 1e-12 ? std::sin(theta) / theta : 1;
        x *= s;
        y *= s;
        z = std::cos(theta);
      }
      const auto c = world(rotate(head, {z, -x, -y}));  // optical to head frame, then the world
      std::copy(c.begin(), c.end(),
                img.begin() + (static_cast<std::ptrdiff_t>(v) * k.width + u) * 3);
    }
  }
  return img;
}

}  // namespace mavi::ptru::reference
