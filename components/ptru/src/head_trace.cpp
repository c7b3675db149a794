#include "mavi/ptru/head_trace.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mavi::ptru {

HeadTrace load_head_trace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  HeadTrace trace;
  std::string line;
  int number = 0;
  std::size_t columns = 0;
  const Eigen::Quaterniond P{0.5, -0.5, 0.5, -0.5};
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    const auto fail = [&](const std::string& why) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + why);
    };
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || !std::isfinite(x)) fail("'" + cell + "' is not a finite number");
      v.push_back(x);
    }
    if (columns == 0) columns = v.size();
    if (v.size() != columns || (columns != 5 && columns != 8)) {
      fail(std::to_string(v.size()) +
           " columns: expected 5 (t, qw, qx, qy, qz) or 8 (t, qx, qy, qz, qw, vx, vy, vz)");
    }
    Eigen::Quaterniond q = columns == 5 ? Eigen::Quaterniond{v[1], v[2], v[3], v[4]}
                                        : Eigen::Quaterniond{v[4], v[1], v[2], v[3]};
    if (std::fabs(q.norm() - 1) > 0.05) fail("the quaternion is not of unit length");
    q = canonical(q);
    if (columns == 8) {
      q = canonical(P * q * P.conjugate());
      const Vec3 sight = rotate(q, {1, 0, 0});
      if (std::hypot(std::hypot(sight[0] - v[7], sight[1] + v[5]), sight[2] - v[6]) > 0.01) {
        fail(
            "the view vector does not match the quaternion (is this the recorded traces' format?)");
      }
    }
    if (!trace.empty() && v[0] <= trace.back().t) fail("time does not increase");
    trace.push_back({v[0], q});
  }
  if (trace.size() < 2) throw std::runtime_error(path + ": fewer than two samples");
  return trace;
}

Eigen::Quaterniond orientation_at(const HeadTrace& trace, double t) {
  if (t <= trace.front().t) return trace.front().q;
  if (t >= trace.back().t) return trace.back().q;
  const auto it = std::upper_bound(trace.begin(), trace.end(), t,
                                   [](double v, const TraceSample& s) { return v < s.t; });
  const TraceSample& b = *it;
  const TraceSample& a = *(it - 1);
  return a.q.slerp((t - a.t) / (b.t - a.t), b.q);
}

double uncovered_share(const Eigen::Quaterniond& view, const Eigen::Quaterniond& camera,
                       const ReplayOptions& o) {
  // A 15 × 15 grid of directions over the display's square view.
  constexpr int kGrid = 15;
  const double half = std::tan(o.display_fov / 2);
  const Eigen::Quaterniond to_camera = camera.conjugate() * view;
  int outside = 0;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const double u = (2.0 * (i + 0.5) / kGrid - 1) * half,
                   v = (2.0 * (j + 0.5) / kGrid - 1) * half;
      const Vec3 d = rotate(to_camera, {1, u, v});  // the direction in the camera's frame
      const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      bool seen;
      if (o.camera_fisheye) {
        seen = std::acos(std::clamp(d[0] / n, -1.0, 1.0)) <= o.camera_fov / 2;
      } else {
        const double h = std::tan(o.camera_fov / 2), vert = h * 0.75;
        seen = d[0] > 0 && std::fabs(d[1] / d[0]) <= h && std::fabs(d[2] / d[0]) <= vert;
      }
      if (!seen) ++outside;
    }
  }
  return static_cast<double>(outside) / (kGrid * kGrid);
}

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min(k, v.size() - 1)),
                   v.end());
  return v[std::min(k, v.size() - 1)];
}

// The PTRU's joints at 100 Hz, each moving towards its command at most at `joint_speed`.
struct PtruModel {
  PtruAngles now;
  void step(const PtruAngles& goal, double speed, double dt) {
    const auto move = [&](double& a, double g) { a += std::clamp(g - a, -speed * dt, speed * dt); };
    move(now.pan, goal.pan);
    move(now.tilt, goal.tilt);
    move(now.roll, goal.roll);
  }
};

}  // namespace

ReplayResult replay(const HeadTrace& trace, const ReplayOptions& o) {
  const double up = o.latency / 2, down = o.latency / 2;
  auto robot_raw = make_predictor("hold");
  auto robot_pred = make_predictor(o.predictor, o.params);
  auto client = make_predictor(o.predictor, o.params);
  if (!robot_pred)
    throw std::invalid_argument("predictor '" + o.predictor +
                                "' is unknown, or has no coefficients (linear)");
  // Robot side at 100 Hz: what the PTRU does, kept for the pictures' capture times.
  constexpr double kDt = 0.01;
  std::vector<Eigen::Quaterniond> raw_head, pred_head;  // the head's orientation at t0 + k·kDt
  const double t0 = trace.front().t;
  PtruModel raw_model, pred_model;
  const auto first = command_for(trace.front().q, o.limits);
  raw_model.now = pred_model.now = first->angles;
  std::size_t fed = 0;
  double horizon_sum = 0;
  std::size_t horizons = 0;
  for (double t = t0; t <= trace.back().t + kDt / 2; t += kDt) {
    while (fed < trace.size() && trace[fed].t + up <= t) {
      robot_raw->add(trace[fed].t, trace[fed].q);
      robot_pred->add(trace[fed].t, trace[fed].q);
      ++fed;
    }
    if (!robot_pred->empty()) {
      const double horizon = t + down - robot_pred->last_time();
      if (t - t0 >= o.warm_up) {
        horizon_sum += horizon;
        ++horizons;
      }
      raw_model.step(command_for(robot_raw->predict(0), o.limits, raw_model.now)->angles,
                     o.joint_speed, kDt);
      pred_model.step(command_for(robot_pred->predict(horizon), o.limits, pred_model.now)->angles,
                      o.joint_speed, kDt);
    }
    raw_head.push_back(orientation_of(raw_model.now));
    pred_head.push_back(orientation_of(pred_model.now));
  }
  const auto head_at = [&](const std::vector<Eigen::Quaterniond>& h, double t) {
    const double x = std::clamp((t - t0) / kDt, 0.0, static_cast<double>(h.size() - 1));
    const auto i = std::min(static_cast<std::size_t>(x), h.size() - 1);
    return i + 1 < h.size() ? h[i].slerp(x - static_cast<double>(i), h[i + 1]) : h[i];
  };
  // Display side, at every sample of the trace.
  std::vector<double> raw, pred, reproj, uncovered, range;
  std::size_t client_fed = 0;
  for (const TraceSample& s : trace) {
    while (client_fed < trace.size() && trace[client_fed].t <= s.t - o.display_latency + 1e-12) {
      client->add(trace[client_fed].t, trace[client_fed].q);
      ++client_fed;
    }
    if (s.t - t0 < o.warm_up || client->empty()) continue;
    const Eigen::Quaterniond shown_raw = head_at(raw_head, s.t - down),
                             captured = head_at(pred_head, s.t - down);
    const auto best = command_for(s.q, o.limits);  // what the PTRU could show of this head at best
    range.push_back(best->view_error * 180 / M_PI);
    raw.push_back(view_angle(s.q, shown_raw) * 180 / M_PI);
    pred.push_back(view_angle(s.q, captured) * 180 / M_PI);
    const Eigen::Quaterniond expected = client->predict(s.t - client->last_time());
    reproj.push_back(view_angle(s.q, expected) * 180 / M_PI);
    uncovered.push_back(uncovered_share(expected, captured, o));
  }
  ReplayResult r;
  r.samples = raw.size();
  r.horizon_mean_ms = horizons ? 1000 * horizon_sum / static_cast<double>(horizons) : 0.0;
  r.raw_p50 = percentile(raw, 0.5);
  r.raw_p95 = percentile(raw, 0.95);
  r.predicted_p50 = percentile(pred, 0.5);
  r.predicted_p95 = percentile(pred, 0.95);
  r.reprojected_p95 = percentile(reproj, 0.95);
  r.uncovered_p95 = percentile(uncovered, 0.95);
  r.out_of_range_p95 = percentile(range, 0.95);
  r.out_of_range_share = range.empty()
                             ? 0.0
                             : static_cast<double>(std::count_if(
                                   range.begin(), range.end(), [](double e) { return e > 0.5; })) /
                                   static_cast<double>(range.size());
  return r;
}

}  // namespace mavi::ptru
