#pragma once
// Data files named by parameters (a bus layout, a world map): an absolute path is taken as it is;
// a relative one is looked up in the working directory, then in the project's params/ folder, so
// that `bus_file: robot_bus.yaml` works from anywhere on a development machine.
#include <string>

namespace mavi {

// Throws std::invalid_argument naming `parameter` and every place looked in.
std::string find_params_file(const std::string& name, const std::string& parameter);

// The project's params/ folder as this build knows it.
const char* params_dir();

}  // namespace mavi
