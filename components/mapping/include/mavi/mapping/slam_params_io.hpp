#pragma once
// SLAM parameters by name, for the offline tool's --set and the component's YAML: one table of
// names, so the two cannot disagree. An unknown name or a value that is not a number is an error
// (std::invalid_argument naming it): a typo must not leave a default in place silently.
#include <string>
#include <vector>

#include "mavi/mapping/rbpf_slam.hpp"

namespace mavi::mapping {

void set_slam_param(SlamParams& params, const std::string& name, const std::string& value);
std::vector<std::string> slam_param_names();

}  // namespace mavi::mapping
