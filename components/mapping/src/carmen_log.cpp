#include "mavi/mapping/carmen_log.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace mavi::mapping {
namespace {

// Far above any planar laser (a 0.1° 360° scanner has 3600 beams), low enough that a corrupt
// count cannot make the reader reserve gigabytes.
constexpr long long kMaxBeams = 1 << 16;

// The PARAMs that give the front laser's maximum range (CARMEN's robot and laser modules name
// it differently); the first one present wins.
constexpr std::string_view kFrontMaxRangeParams[] = {"robot_front_laser_max",
                                                     "laser_front_laser_max_range"};
// CARMEN's robot module: the front laser's distance ahead of the robot's centre (m).
constexpr std::string_view kFrontOffsetParam = "robot_frontlaser_offset";

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) return;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    out.push_back(line.substr(start, i - start));
  }
}

template <typename T>
bool parse_whole(std::string_view s, T& value) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && end == s.data() + s.size();
}

bool is_number(std::string_view s) {
  double v;
  return parse_whole(s, v);
}

// One line's fields, read left to right; every failure names the file, the line and the field.
class Fields {
 public:
  Fields(const std::string& name, std::size_t line, const std::vector<std::string_view>& tokens)
      : name_(name), line_(line), tokens_(tokens) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(name_ + ":" + std::to_string(line_) + ": " + std::string(tokens_[0]) +
                             ": " + what);
  }

  std::size_t size() const { return tokens_.size(); }
  std::string_view at(std::size_t i) const { return tokens_[i]; }
  void seek(std::size_t i) { pos_ = i; }

  void expect_size(std::size_t expected, const char* layout) const {
    if (tokens_.size() != expected)
      fail("expected " + std::to_string(expected) + " fields (" + layout + "), got " +
           std::to_string(tokens_.size()));
  }

  // Any number, infinities and NaN included (a range of "nan" is a missing return, not an error).
  template <typename T = double>
  T number(const char* what) {
    T v{};
    const std::string_view s = next(what);
    if (!parse_whole(s, v)) fail(std::string(what) + " is not a number: '" + std::string(s) + "'");
    return v;
  }

  double finite(const char* what) {
    const double v = number(what);
    if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
    return v;
  }

  Pose2D pose(const char* what) {
    Pose2D p;
    p.x = number(what);
    p.y = number(what);
    p.yaw = number(what);
    if (!is_finite(p)) fail(std::string(what) + " is not finite");
    return p;
  }

  std::size_t count(const char* what) {
    long long v = 0;
    const std::string_view s = next(what);
    if (!parse_whole(s, v))
      fail(std::string(what) + " is not an integer: '" + std::string(s) + "'");
    if (v < 0 || v > kMaxBeams)
      fail(std::string(what) + " " + std::to_string(v) + " is out of [0, " +
           std::to_string(kMaxBeams) + "]");
    return static_cast<std::size_t>(v);
  }

  void skip() { ++pos_; }

 private:
  std::string_view next(const char* what) {
    if (pos_ >= tokens_.size()) fail(std::string("line ends before ") + what);
    return tokens_[pos_++];
  }

  const std::string& name_;
  std::size_t line_;
  const std::vector<std::string_view>& tokens_;
  std::size_t pos_ = 1;  // past the message name
};

// The three trailing fields of every message; only the IPC stamp is used (see LaserReading).
double trailer(Fields& f) {
  const double ipc_ts = f.finite("ipc_ts");
  f.skip();  // host
  f.finite("logger_ts");
  return ipc_ts;
}

void read_ranges(Fields& f, std::size_t n, std::vector<float>& ranges) {
  ranges.resize(n);
  for (auto& r : ranges) r = f.number<float>("range");
}

LaserReading read_flaser(Fields& f, std::size_t line) {
  LaserReading r;
  r.line = line;
  if (f.size() < 2) f.fail("line ends before the beam count");
  f.seek(1);
  const std::size_t n = f.count("beam count");
  f.expect_size(2 + n + 6 + 3, "FLASER n ranges laser_pose odom_pose ipc_ts host logger_ts");
  read_ranges(f, n, r.ranges);
  const Pose2D laser = f.pose("laser pose");
  r.odom = f.pose("odometry pose");
  r.stamp = trailer(f);
  // The line has no angles: the beams span 180° counter-clockwise from −90°, and CARMEN's own
  // reader (carmen_laser_guess_fov / _angle_increment) gives 181 and 361 beams the full 180°
  // at 1° and 0.5°, 180 and 360 beams the same spacing with the last beam dropped (179° and
  // 179.5°). Gmapping differs for even counts (symmetric about 0 with no centre beam, which no
  // (angle_min, increment) describes); CARMEN wrote these logs, so CARMEN's reading is used.
  r.angle_min = -M_PI / 2;
  r.angle_increment =
      n < 2 ? 0.0
            : (n % 2 == 1 ? M_PI / static_cast<double>(n - 1) : M_PI / static_cast<double>(n));
  // x y theta is the laser's pose in the odometry frame, so its pose in the robot frame is
  // what the odometry pose sees of it.
  r.laser_offset = between(r.odom, laser);
  return r;
}

LaserReading read_robotlaser1(Fields& f, std::size_t line) {
  LaserReading r;
  r.line = line;
  f.number("laser type");
  r.angle_min = f.finite("start_angle");
  f.finite("fov");
  r.angle_increment = f.finite("resolution");
  r.max_range = f.number("max_range");
  // A line without a usable maximum falls back to the SICK default rather than to "every
  // reading is a return".
  if (!(r.max_range > 0) || !std::isfinite(r.max_range)) r.max_range = kDefaultMaxRange;
  f.number("accuracy");
  f.number("remission_mode");
  const std::size_t n = f.count("beam count");
  read_ranges(f, n, r.ranges);
  const std::size_t m = f.count("remission count");
  f.expect_size(
      1 + 7 + 1 + n + 1 + m + 6 + 5 + 3,
      "ROBOTLASER1 type start fov res max acc mode n ranges m remissions laser_pose robot_pose "
      "tv rv forward_safety side_safety turn_axis ipc_ts host logger_ts");
  for (std::size_t i = 0; i < m; ++i) f.number("remission");
  const Pose2D laser = f.pose("laser pose");
  r.odom = f.pose("robot pose");
  for (const char* what : {"tv", "rv", "forward_safety", "side_safety", "turn_axis"})
    f.number(what);
  r.stamp = trailer(f);
  r.laser_offset = between(r.odom, laser);
  return r;
}

void read_odom(Fields& f) {
  f.expect_size(10, "ODOM x y theta tv rv accel ipc_ts host logger_ts");
  f.pose("pose");
  for (const char* what : {"tv", "rv", "accel"}) f.number(what);
  trailer(f);
}

// PARAM name value [ipc_ts] host logger_ts: Intel's converter wrote no ipc_ts, and a value may
// hold spaces, so the value is everything between the name and the trailer. An ipc_ts is taken
// off only when a value remains after it.
void read_param(Fields& f, std::map<std::string, std::string>& params) {
  if (f.size() < 5)
    f.fail("expected at least 5 fields (PARAM name value [ipc_ts] host logger_ts), got " +
           std::to_string(f.size()));
  f.seek(f.size() - 1);
  f.finite("logger_ts");
  std::size_t end = f.size() - 2;  // past the value: the host, or the ipc_ts before it
  if (end - 2 >= 2 && is_number(f.at(end - 1))) --end;
  std::string value(f.at(2));
  for (std::size_t i = 3; i < end; ++i) (value += ' ') += f.at(i);
  const std::string name(f.at(1));
  // The values this reader acts on are checked here, where the line number is known.
  const bool used = name == kFrontOffsetParam || name == kFrontMaxRangeParams[0] ||
                    name == kFrontMaxRangeParams[1];
  double v = 0;
  if (used && (!parse_whole(std::string_view(value), v) || !std::isfinite(v) ||
               (name != kFrontOffsetParam && !(v > 0))))
    f.fail(name + " is not a " + (name == kFrontOffsetParam ? "number" : "positive number") +
           ": '" + value + "'");
  params[name] = value;
}

double param_number(const CarmenLog& log, std::string_view name, double fallback) {
  const auto it = log.params.find(std::string(name));
  if (it == log.params.end()) return fallback;
  double v = fallback;
  parse_whole(std::string_view(it->second), v);  // validated in read_param
  return v;
}

CarmenLog parse_buffer(std::string_view text, const std::string& name) {
  CarmenLog log;
  std::vector<std::size_t> flaser;  // FLASER scans, which take the PARAMs once all are read
  std::vector<std::string_view> tokens;
  std::size_t line = 0;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ++line;
    split(text.substr(begin, end - begin), tokens);
    begin = end + 1;
    if (tokens.empty() || tokens[0].front() == '#') {
      ++log.skipped_lines;
      continue;
    }
    Fields f(name, line, tokens);
    const std::string_view type = tokens[0];
    if (type == "FLASER") {
      flaser.push_back(log.scans.size());
      log.scans.push_back(read_flaser(f, line));
    } else if (type == "ROBOTLASER1") {
      log.scans.push_back(read_robotlaser1(f, line));
    } else if (type == "ODOM") {
      read_odom(f);
      ++log.odom_lines;
    } else if (type == "PARAM") {
      read_param(f, log.params);
    } else {
      ++log.skipped_lines;
    }
  }

  double max_range = kDefaultMaxRange;
  for (auto it = std::rbegin(kFrontMaxRangeParams); it != std::rend(kFrontMaxRangeParams); ++it)
    max_range = param_number(log, *it, max_range);
  const bool has_offset = log.params.count(std::string(kFrontOffsetParam)) > 0;
  const double offset = param_number(log, kFrontOffsetParam, 0.0);
  for (const std::size_t i : flaser) {
    LaserReading& r = log.scans[i];
    r.max_range = max_range;
    const Pose2D& o = r.laser_offset;
    if (has_offset &&
        (std::abs(o.x - offset) > 1e-3 || std::abs(o.y) > 1e-3 || std::abs(o.yaw) > 1e-4))
      ++log.offset_mismatches;
  }
  return log;
}

}  // namespace

CarmenLog parse_carmen_log(std::istream& in, const std::string& name) {
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(name + ": read error");
  return parse_buffer(text.view(), name);
}

CarmenLog read_carmen_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(path + ": cannot open");
  // One read of the whole file: the lines are then cut out of it in place.
  std::string text(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size())))
    throw std::runtime_error(path + ": read error");
  return parse_buffer(text, path);
}

}  // namespace mavi::mapping
