#include "plan_png.hpp"

#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace mavi::planner {

bool write_plan_png(const std::string& file, const mapping::OccupancyGrid& grid,
                    const PlanningMap& map, const std::vector<Pose2D>& planned,
                    const std::vector<Pose2D>& reference, const Pose2D& start, const Pose2D& goal) {
  // Small maps scaled up to about 800 px, so that the paths stay visible.
  const int scale = std::max(1, 800 / std::max(grid.width, grid.height));
  const double r_in = map.params().footprint.inscribed_radius() + map.params().footprint.margin_m;
  const double r_circ =
      map.params().footprint.circumscribed_radius() + map.params().footprint.margin_m;
  cv::Mat cells(grid.height, grid.width, CV_8UC3);
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix) {
      const int v = grid.at(ix, iy);
      cv::Vec3b colour = v < 0                                  ? cv::Vec3b(160, 160, 160)
                         : v >= map.params().occupied_threshold ? cv::Vec3b(0, 0, 0)
                                                                : cv::Vec3b(255, 255, 255);
      if (!map.obstacle(ix, iy)) {
        const double e = map.center_distance(ix, iy);
        if (e < r_in)
          colour = cv::Vec3b(150, 150, 255);
        else if (e < r_circ)
          colour = cv::Vec3b(210, 210, 255);
      }
      cells.at<cv::Vec3b>(grid.height - 1 - iy, ix) = colour;  // row 0 is the top
    }
  cv::Mat image;
  cv::resize(cells, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
  const auto pixel = [&](const Pose2D& p) {
    const Pose2D g = map.to_grid(p);
    return cv::Point(int(g.x / map.resolution() * scale),
                     int((grid.height - g.y / map.resolution()) * scale));
  };
  const int thick = std::max(1, scale / 2);
  const auto draw = [&](const std::vector<Pose2D>& path, const cv::Scalar& colour) {
    for (std::size_t i = 1; i < path.size(); ++i)
      cv::line(image, pixel(path[i - 1]), pixel(path[i]), colour, thick, cv::LINE_AA);
  };
  draw(reference, cv::Scalar(0, 170, 0));
  draw(planned, cv::Scalar(255, 80, 0));
  cv::circle(image, pixel(start), 3 * thick + 2, cv::Scalar(255, 80, 0), cv::FILLED);
  cv::circle(image, pixel(goal), 3 * thick + 2, cv::Scalar(0, 0, 230), cv::FILLED);
  try {
    return cv::imwrite(file, image);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace mavi::planner
