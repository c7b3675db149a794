#include "mavi/mapping/relation_metric.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>

namespace mavi::mapping {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Up to `max` whitespace-separated numbers of a line; returns how many fields the line has
// (counting past max), or -1 with `bad` set to the first field that is not a number.
int parse_numbers(std::string_view line, double* out, int max, std::string_view& bad) {
  int n = 0;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) return n;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (n < max) {
      const auto [end, ec] = std::from_chars(line.data() + start, line.data() + i, out[n]);
      if (ec != std::errc() || end != line.data() + i) {
        bad = line.substr(start, i - start);
        return -1;
      }
    }
    ++n;
  }
}

// The trajectory's stamps sorted, with the index of their pose: the nearest stamp to a relation
// stamp is then a binary search away.
class StampIndex {
 public:
  explicit StampIndex(const std::vector<StampedPose>& trajectory) {
    sorted_.reserve(trajectory.size());
    for (std::size_t i = 0; i < trajectory.size(); ++i) {
      const StampedPose& p = trajectory[i];
      if (!std::isfinite(p.stamp) || !is_finite(p.pose))
        throw std::runtime_error("relation_error: trajectory pose " + std::to_string(i) +
                                 " is not finite");
      sorted_.emplace_back(p.stamp, i);
    }
    // Sorting the pairs puts equal stamps in trajectory order, so the first one wins a tie.
    std::sort(sorted_.begin(), sorted_.end());
  }

  // The index of the pose nearest t within tolerance, or npos.
  std::size_t nearest(double t, double tolerance) const {
    static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
    if (!std::isfinite(t)) return npos;
    const auto after =
        std::lower_bound(sorted_.begin(), sorted_.end(), std::pair{t, std::size_t{0}});
    std::size_t best = npos;
    double best_d = tolerance;
    if (after != sorted_.end() && after->first - t <= best_d) {
      best = after->second;
      best_d = after->first - t;
    }
    if (after != sorted_.begin()) {
      // The last of a run of equal stamps is the one just before; step back to the run's first.
      auto before = std::prev(after);
      const double d = t - before->first;
      if (d < best_d || (best == npos && d <= best_d)) {
        const auto first =
            std::lower_bound(sorted_.begin(), before, std::pair{before->first, std::size_t{0}});
        best = first->second;
      }
    }
    return best;
  }

 private:
  std::vector<std::pair<double, std::size_t>> sorted_;
};

// Mean and sample standard deviation (see RelationError).
std::pair<double, double> mean_std(const std::vector<double>& v) {
  if (v.empty()) return {std::nan(""), std::nan("")};
  double sum = 0;
  for (const double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double sq = 0;  // about the mean, not E[x²] − mean²: no cancellation when the spread is small
  for (const double x : v) sq += (x - mean) * (x - mean);
  return {mean, v.size() < 2 ? 0.0 : std::sqrt(sq / static_cast<double>(v.size() - 1))};
}

}  // namespace

std::vector<Relation> read_relations(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<Relation> relations;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto fail = [&](const std::string& what) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + what);
    };
    const std::size_t first = line.find_first_not_of(" \t\r\v\f");
    if (first == std::string::npos || line[first] == '#') continue;
    double f[8];
    std::string_view bad;
    const int n = parse_numbers(line, f, 8, bad);
    if (n < 0) fail("not a number: '" + std::string(bad) + "'");
    if (n != 8) fail("expected 8 fields (t1 t2 x y z roll pitch yaw), got " + std::to_string(n));
    for (const double x : f)
      if (!std::isfinite(x)) fail("a field is not finite");
    if (f[4] != 0 || f[5] != 0 || f[6] != 0)
      fail("z, roll and pitch must be 0 for a planar relation");
    relations.push_back({f[0], f[1], {f[2], f[3], wrap_angle(f[7])}});
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return relations;
}

RelationError relation_error(const std::vector<StampedPose>& trajectory,
                             const std::vector<Relation>& relations, double tolerance) {
  if (!(tolerance >= 0)) throw std::runtime_error("relation_error: the tolerance must be >= 0");
  const StampIndex index(trajectory);
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
  RelationError result;
  std::vector<double> trans, rot;
  trans.reserve(relations.size());
  rot.reserve(relations.size());
  for (const Relation& r : relations) {
    const std::size_t i = index.nearest(r.t1, tolerance), j = index.nearest(r.t2, tolerance);
    if (i == npos || j == npos) {
      ++result.unmatched;
      continue;
    }
    const Pose2D delta = between(trajectory[i].pose, trajectory[j].pose);
    const Pose2D e = between(r.delta, delta);  // δ*⁻¹ ⊕ δ
    trans.push_back(std::hypot(e.x, e.y));
    rot.push_back(std::abs(wrap_angle(e.yaw)) * 180.0 / M_PI);
  }
  result.used = trans.size();
  std::tie(result.trans_mean_m, result.trans_std_m) = mean_std(trans);
  std::tie(result.rot_mean_deg, result.rot_std_deg) = mean_std(rot);
  return result;
}

}  // namespace mavi::mapping
