#include "mavi/mapping/slam_params_io.hpp"

#include <charconv>
#include <functional>
#include <map>
#include <stdexcept>

namespace mavi::mapping {
namespace {

using Setter = std::function<void(SlamParams&, double)>;

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"resolution", [](SlamParams& p, double v) { p.resolution = v; }},
      {"particles", [](SlamParams& p, double v) { p.particles = static_cast<int>(v); }},
      {"linear_update", [](SlamParams& p, double v) { p.linear_update = v; }},
      {"angular_update", [](SlamParams& p, double v) { p.angular_update = v; }},
      {"min_range", [](SlamParams& p, double v) { p.min_range = v; }},
      {"usable_range", [](SlamParams& p, double v) { p.usable_range = v; }},
      {"clear_on_no_return", [](SlamParams& p, double v) { p.clear_on_no_return = v != 0; }},
      {"likelihood_sigma", [](SlamParams& p, double v) { p.likelihood_sigma = v; }},
      {"likelihood_gain", [](SlamParams& p, double v) { p.likelihood_gain = v; }},
      {"srr", [](SlamParams& p, double v) { p.srr = v; }},
      {"srt", [](SlamParams& p, double v) { p.srt = v; }},
      {"str", [](SlamParams& p, double v) { p.str = v; }},
      {"stt", [](SlamParams& p, double v) { p.stt = v; }},
      {"min_translation_sigma", [](SlamParams& p, double v) { p.min_translation_sigma = v; }},
      {"min_rotation_sigma", [](SlamParams& p, double v) { p.min_rotation_sigma = v; }},
      {"resample_threshold", [](SlamParams& p, double v) { p.resample_threshold = v; }},
      {"occupied_above", [](SlamParams& p, double v) { p.occupied_above = v; }},
      {"prior_in_match", [](SlamParams& p, double v) { p.prior_in_match = v != 0; }},
      {"match_range_offset", [](SlamParams& p, double v) { p.match_range_offset = v; }},
      {"max_match_points",
       [](SlamParams& p, double v) { p.max_match_points = static_cast<int>(v); }},
      {"matcher_iterations_fine",
       [](SlamParams& p, double v) { p.matcher.iterations_per_level[0] = static_cast<int>(v); }},
      {"matcher_iterations_medium",
       [](SlamParams& p, double v) { p.matcher.iterations_per_level[1] = static_cast<int>(v); }},
      {"matcher_iterations_coarse",
       [](SlamParams& p, double v) { p.matcher.iterations_per_level[2] = static_cast<int>(v); }},
      {"laser_odometry", [](SlamParams& p, double v) { p.odometry.enabled = v != 0; }},
      {"odometry_submap_scans",
       [](SlamParams& p, double v) { p.odometry.submap_scans = static_cast<int>(v); }},
      {"odometry_insert_linear", [](SlamParams& p, double v) { p.odometry.insert_linear = v; }},
      {"odometry_insert_angular", [](SlamParams& p, double v) { p.odometry.insert_angular = v; }},
      {"odometry_min_gain", [](SlamParams& p, double v) { p.odometry.min_gain = v; }},
  };
  return table;
}

const std::map<std::string, bool> kIntegral = {{"particles", true},
                                               {"max_match_points", true},
                                               {"matcher_iterations_fine", true},
                                               {"matcher_iterations_medium", true},
                                               {"matcher_iterations_coarse", true},
                                               {"clear_on_no_return", true},
                                               {"prior_in_match", true},
                                               {"laser_odometry", true},
                                               {"odometry_submap_scans", true}};

}  // namespace

void set_slam_param(SlamParams& params, const std::string& name, const std::string& value) {
  const auto it = setters().find(name);
  if (it == setters().end()) {
    std::string known;
    for (const auto& [k, _] : setters()) {
      if (!known.empty()) known += ", ";
      known += k;
    }
    throw std::invalid_argument("unknown SLAM parameter '" + name + "' (known: " + known + ")");
  }
  std::string text = value;
  if ((name == "clear_on_no_return" || name == "prior_in_match" || name == "laser_odometry") &&
      (text == "true" || text == "false"))
    text.assign(1, text == "true" ? '1' : '0');
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    throw std::invalid_argument("SLAM parameter '" + name + "': '" + value + "' is not a number");
  if (kIntegral.count(name) && (v != std::floor(v) || std::abs(v) > 1e9))
    throw std::invalid_argument("SLAM parameter '" + name + "': '" + value + "' is not an integer");
  it->second(params, v);
}

std::vector<std::string> slam_param_names() {
  std::vector<std::string> names;
  for (const auto& [k, _] : setters()) names.push_back(k);
  return names;
}

}  // namespace mavi::mapping
