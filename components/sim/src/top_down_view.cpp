#include "mavi/sim/top_down_view.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace mavi::sim {

bool write_top_down_png(const std::string& path, const OccupancyMap& map,
                        const SimWorld::Snapshot& s, const SimWorldOptions& world,
                        const RobotBody& robot, const TopDownOptions& o) {
  const int k = std::max(1, o.pixels_per_cell);
  cv::Mat image(map.height() * k, map.width() * k, CV_8UC3);
  for (int iy = 0; iy < map.height(); ++iy) {
    for (int ix = 0; ix < map.width(); ++ix) {
      const auto c = map.cell(ix, iy);
      const cv::Scalar colour = c == OccupancyMap::Cell::kFree       ? cv::Scalar(255, 255, 255)
                                : c == OccupancyMap::Cell::kOccupied ? cv::Scalar(0, 0, 0)
                                                                     : cv::Scalar(160, 160, 160);
      cv::rectangle(image, cv::Rect(ix * k, (map.height() - 1 - iy) * k, k, k), colour, cv::FILLED);
    }
  }
  // World (m) to picture (px): y grows up in the world and down in the picture.
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x - map.origin_x()) / map.resolution() * k)),
                     static_cast<int>(std::lround(map.height() * k -
                                                  (y - map.origin_y()) / map.resolution() * k)));
  };
  const double c = std::cos(s.pose.yaw), sn = std::sin(s.pose.yaw);
  auto body = [&](double bx, double by) {
    return px(s.pose.x + c * bx - sn * by, s.pose.y + sn * bx + c * by);
  };
  // Ultrasonic cones: a wedge to the last reading (or a faint one to the range, without an echo).
  const auto& u = world.ultrasonic;
  for (std::size_t i = 0; i < robot.ultrasonics.size() && i < s.ultrasonic_m.size(); ++i) {
    const robot::PlanarMount& m = robot.ultrasonics[i];
    const double range = s.ultrasonic_m[i] > 0 ? s.ultrasonic_m[i] : u.max_range;
    std::vector<cv::Point> wedge{body(m.x, m.y)};
    for (int j = 0; j <= 6; ++j) {
      const double a = m.yaw + u.field_of_view * (j / 6.0 - 0.5);
      wedge.push_back(body(m.x + range * std::cos(a), m.y + range * std::sin(a)));
    }
    cv::Mat overlay = image.clone();
    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{wedge},
                 s.ultrasonic_m[i] > 0 ? cv::Scalar(80, 200, 80) : cv::Scalar(200, 240, 200));
    cv::addWeighted(overlay, 0.35, image, 0.65, 0, image);
  }
  // Lidar beams from where the lidar is, as the emulator casts them (without the noise).
  const robot::PlanarMount& lidar = robot.lidar;
  const double lx = s.pose.x + c * lidar.x - sn * lidar.y,
               ly = s.pose.y + sn * lidar.x + c * lidar.y;
  for (int b = 0; b < o.lidar_beams; ++b) {
    const double a = s.pose.yaw + lidar.yaw + 2 * M_PI * b / o.lidar_beams;
    const auto hit = map.cast(lx, ly, a, o.lidar_range);
    if (hit.hit)
      cv::circle(image, px(lx + hit.distance * std::cos(a), ly + hit.distance * std::sin(a)),
                 std::max(1, k), cv::Scalar(0, 0, 255), cv::FILLED);
  }
  // The footprint and an arrow along x.
  const auto& f = robot.footprint;
  const std::vector<cv::Point> outline{
      body(f.half_length, f.half_width), body(f.half_length, -f.half_width),
      body(-f.half_length, -f.half_width), body(-f.half_length, f.half_width)};
  cv::polylines(image, std::vector<std::vector<cv::Point>>{outline}, true,
                s.colliding ? cv::Scalar(0, 0, 255) : cv::Scalar(200, 80, 0), 2);
  cv::arrowedLine(image, body(0, 0), body(f.half_length + 0.3, 0), cv::Scalar(200, 80, 0), 2);
  char caption[128];
  std::snprintf(caption, sizeof caption, "t=%.1f s  x=%.2f y=%.2f yaw=%.0f deg", s.time_s, s.pose.x,
                s.pose.y, s.pose.yaw * 180 / M_PI);
  cv::putText(image, caption, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 160), 1);
  try {
    return cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace mavi::sim
