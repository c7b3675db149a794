// mavi::Navigator: the planning thread (navigator_component.hpp).
#include "navigator_component.hpp"

namespace mavi::planner {
namespace {

// The margin of a plan out of a tight spot: the collision monitor's stop margin.
constexpr double kTightMargin = 0.05;

}  // namespace

void NavigatorComponent::request_plan(const Pose2D& start) {
  // Where the base stands is free, whatever the map says: a SLAM map has not seen the floor
  // under the base (its lidar is on top, and starts there), and unknown counts as an obstacle,
  // so every plan from the start pose was start_in_collision. Only unknown cells are cleared, in
  // the footprint grown by the margin and a cell (the base may stand there, so may its margin).
  if (std::abs(goal_map_.origin_yaw) < 1e-9) {
    const double c = std::cos(start.yaw), s = std::sin(start.yaw), r = goal_map_.resolution;
    const double grow = map_params_.footprint.margin_m + r;
    const double hl = map_params_.footprint.length_m / 2 + grow,
                 hw = map_params_.footprint.width_m / 2 + grow;
    for (double bx = -hl; bx <= hl; bx += r / 2)
      for (double by = -hw; by <= hw; by += r / 2) {
        const int ix =
            static_cast<int>(std::floor((start.x + c * bx - s * by - goal_map_.origin_x) / r));
        const int iy =
            static_cast<int>(std::floor((start.y + s * bx + c * by - goal_map_.origin_y) / r));
        if (ix < 0 || iy < 0 || ix >= goal_map_.width || iy >= goal_map_.height) continue;
        std::int8_t& cell = goal_map_.data[static_cast<std::size_t>(iy) * goal_map_.width + ix];
        if (cell < 0) cell = 0;
      }
  }
  std::shared_ptr<const PlanningMap> map;
  try {
    map = std::make_shared<const PlanningMap>(goal_map_, map_params_);
  } catch (const std::exception& e) {
    finish(std::string("failed: invalid_input: ") + e.what());
    return;
  }
  PlanRequest request;
  request.start = start;
  request.goal = *goal_;
  request.planner = planner_name_;
  request.time_budget_s = time_budget_s_;
  request.seed = seed_ + plans_requested_++;  // a retry samples anew
  {
    std::lock_guard lock(mutex_);
    job_ = Job{std::move(map), std::make_shared<const mapping::OccupancyGrid>(goal_map_), request};
    ++job_id_;
    wake_.notify_one();
  }
  state_ = State::kPlanning;
  publish_cmd({});
  set_status("planning");
}

void NavigatorComponent::plan_worker() {
  pthread_setname_np(pthread_self(), "navigator_plan");
  for (;;) {
    Job job;
    std::uint64_t id;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || job_; });
      if (stopping_) return;
      job = std::move(*job_);
      job_.reset();
      id = job_id_;
    }
    PlanResult r = plan(*job.map, job.request, planner_params_);
    std::shared_ptr<const PlanningMap> used = job.map;
    if (r.status == PlanStatus::kStartInCollision &&
        map_params_.footprint.margin_m > kTightMargin) {
      // The base stands closer to something than the planning margin (it was held in a door,
      // a person came close): out of there with the collision monitor's margin only.
      PlanningMapParams tight = map_params_;
      tight.footprint.margin_m = kTightMargin;
      used = std::make_shared<const PlanningMap>(*job.grid, tight);
      r = plan(*used, job.request, planner_params_);
      if (r.status == PlanStatus::kOk) r.message += " (from a tight spot, with a margin of 0.05 m)";
    }
    std::vector<double> limits;
    if (r.status == PlanStatus::kOk) {
      r.path = steady_headings(*used, r.path, heading_params_);
      // Slow where the footprint passes close to something: a door at tight_speed.
      const double margin = used->params().footprint.margin_m;
      for (const Pose2D& p : r.path) {
        const double g = footprint_clearance(*used, used->to_grid(p));
        limits.push_back(tight_speed_ +
                         (max_speed_ - tight_speed_) * std::clamp((g - margin) / 0.2, 0.0, 1.0));
      }
    }
    std::lock_guard lock(mutex_);
    result_limits_ = std::move(limits);
    result_ = std::move(r);
    result_id_ = id;
  }
}

}  // namespace mavi::planner
