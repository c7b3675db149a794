#include "mavi/runtime/params_path.hpp"

#include <filesystem>
#include <stdexcept>

namespace mavi {

const char* params_dir() { return MAVI_PARAMS_DIR; }

std::string find_params_file(const std::string& name, const std::string& parameter) {
  namespace fs = std::filesystem;
  const fs::path path(name);
  if (path.is_absolute() || fs::exists(path)) return name;
  const fs::path in_params = fs::path(params_dir()) / path;
  if (fs::exists(in_params)) return in_params.string();
  throw std::invalid_argument(parameter + " '" + name + "': not found in the working directory (" +
                              fs::current_path().string() + ") nor in " + params_dir());
}

}  // namespace mavi
