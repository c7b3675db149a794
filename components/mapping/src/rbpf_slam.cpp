#include "mavi/mapping/rbpf_slam.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "mavi/mapping/parallel_for.hpp"

namespace mavi::mapping {

// A particle's trajectory as a chain of nodes, one per scan, shared between the particles that
// descend from it: resampling copies a pointer, not a path.
struct RbpfSlam::Node {
  Pose2D pose;  // robot in the map frame
  Pose2D odom;  // the laser odometry at the scan
  bool updated = false;
  std::shared_ptr<const Node> parent;

  // Unlinks the chain iteratively: a recursive destruction of a path of 10⁴ scans could overflow
  // the stack.
  ~Node() {
    std::shared_ptr<const Node> next = std::move(parent);
    while (next && next.use_count() == 1) next = std::move(const_cast<Node&>(*next).parent);
  }
};

struct RbpfSlam::Particle {
  TiledMap map;
  Pose2D pose;
  double log_weight = 0;
  Eigen::Matrix3d proposal_covariance = Eigen::Matrix3d::Zero();
  std::shared_ptr<const Node> node;
};

void SlamParams::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("SLAM parameter out of range: ") + what);
  };
  require(std::isfinite(resolution) && resolution >= 0.005 && resolution <= 1.0,
          "resolution (0.005 … 1 m)");
  require(particles >= 1 && particles <= 10000, "particles (1 … 10000)");
  require(std::isfinite(linear_update) && linear_update >= 0, "linear_update (>= 0 m)");
  require(std::isfinite(angular_update) && angular_update >= 0, "angular_update (>= 0 rad)");
  require(std::isfinite(min_range) && min_range >= 0, "min_range (>= 0 m)");
  require(std::isfinite(usable_range) && usable_range > min_range && usable_range <= 200,
          "usable_range (> min_range, <= 200 m)");
  require(std::isfinite(likelihood_sigma) && likelihood_sigma > 0, "likelihood_sigma (> 0)");
  require(std::isfinite(likelihood_gain) && likelihood_gain >= 1, "likelihood_gain (>= 1)");
  for (double s : {srr, srt, str, stt})
    require(std::isfinite(s) && s >= 0 && s <= 10, "srr/srt/str/stt (0 … 10)");
  require(std::isfinite(min_translation_sigma) && min_translation_sigma > 0,
          "min_translation_sigma (> 0 m)");
  require(std::isfinite(min_rotation_sigma) && min_rotation_sigma > 0,
          "min_rotation_sigma (> 0 rad)");
  require(std::isfinite(match_range_offset) && std::abs(match_range_offset) <= 0.5,
          "match_range_offset (|offset| <= 0.5 m)");
  require(std::isfinite(resample_threshold) && resample_threshold >= 0 && resample_threshold <= 1,
          "resample_threshold (0 … 1)");
  require(std::isfinite(occupied_above) && occupied_above > 0 && occupied_above < 1,
          "occupied_above (0 … 1)");
  require(max_match_points >= 10, "max_match_points (>= 10)");
  odometry.validate();
  for (int it : matcher.iterations_per_level)
    require(it >= 0 && it <= 100, "matcher iterations (0 … 100)");
}

namespace {

// SplitMix64 (Steele, Lea, Flood 2014): independent seeds for each (seed, update, particle).
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
std::mt19937_64 rng_for(std::uint64_t seed, std::uint64_t update, std::uint64_t index) {
  return std::mt19937_64(mix(mix(mix(seed) ^ update) ^ index));
}

Eigen::Vector3d as_vector(const Pose2D& p) { return {p.x, p.y, p.yaw}; }

void check_scan(const ScanInput& scan) {
  if (!is_finite(scan.odom) || !is_finite(scan.laser_offset))
    throw std::invalid_argument("scan rejected: odometry or laser pose is not finite");
  if (scan.ranges.empty()) throw std::invalid_argument("scan rejected: no beams");
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) ||
      scan.angle_increment == 0 ||
      std::abs(scan.angle_increment) * static_cast<double>(scan.ranges.size() - 1) >
          2 * M_PI + 1e-6)
    throw std::invalid_argument(
        "scan rejected: its angles are not finite or cover more than a turn");
  if (!(scan.max_range > 0))
    throw std::invalid_argument("scan rejected: max_range is not positive");
}

}  // namespace

RbpfSlam::RbpfSlam(const SlamParams& params, std::uint64_t seed, int threads)
    : params_(params),
      seed_(seed),
      odometry_((params.validate(), params.odometry), params.matcher, params.resolution,
                params.beam_limits()) {
  if (threads < 1) throw std::invalid_argument("SLAM threads must be >= 1");
  pool_ = std::make_unique<ParallelFor>(threads);
  particles_.resize(static_cast<std::size_t>(params_.particles),
                    Particle{TiledMap(params_.resolution), {}, 0, {}, {}});
}

RbpfSlam::~RbpfSlam() = default;

void RbpfSlam::localize_in(const OccupancyGrid& grid, const Pose2D& initial,
                           const Eigen::Vector3d& initial_std) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.data.size() != static_cast<std::size_t>(grid.width) * grid.height)
    throw std::invalid_argument("localization map is empty or its size does not match its cells");
  if (std::abs(grid.resolution - params_.resolution) > 1e-9)
    throw std::invalid_argument("localization map resolution " + std::to_string(grid.resolution) +
                                " differs from the filter's " + std::to_string(params_.resolution));
  if (std::abs(grid.origin_yaw) > 1e-9)
    throw std::invalid_argument("localization map: a rotated origin is not supported");
  if (!is_finite(initial) || !initial_std.allFinite() || (initial_std.array() < 0).any())
    throw std::invalid_argument("localization: the initial pose or its spread is not finite");
  TiledMap map(params_.resolution);
  const int ox = static_cast<int>(std::lround(grid.origin_x / grid.resolution));
  const int oy = static_cast<int>(std::lround(grid.origin_y / grid.resolution));
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x) {
      const int v = grid.at(x, y);
      if (v >= 0) map.set_cell(ox + x, oy + y, v >= 50 ? 1 : 0, 1);
    }
  map.finish_update();
  std::mt19937_64 rng = rng_for(seed_, 0, std::numeric_limits<std::uint64_t>::max());
  std::normal_distribution<double> normal;
  for (Particle& p : particles_) {
    p.map = map;
    p.pose = {initial.x + initial_std.x() * normal(rng), initial.y + initial_std.y() * normal(rng),
              wrap_angle(initial.yaw + initial_std.z() * normal(rng))};
    p.log_weight = 0;
    p.node.reset();
  }
  initial_pose_ = initial;
  fixed_map_ = true;
  started_ = false;
  odometry_ =
      LaserOdometry(params_.odometry, params_.matcher, params_.resolution, params_.beam_limits());
}

bool RbpfSlam::update_particle(Particle& p, std::size_t index, const std::vector<ScanPoint>& points,
                               const Eigen::Matrix3d& motion_information) const {
  const Pose2D predicted = p.pose;
  const double s2 = params_.likelihood_sigma * params_.likelihood_sigma * params_.likelihood_gain;
  // The mode of likelihood × motion prior; the information is isotropic in translation, so it
  // is the same in the world's axes as in the prediction's.
  MatchPrior prior{predicted, motion_information, s2};
  const MatchResult match = match_scan(p.map, points, predicted, params_.matcher,
                                       params_.prior_in_match ? &prior : nullptr);
  // A match that ran off (not finite, or further than 5 σ of the motion model) is not trusted:
  // the proposal is then sampled around the prediction, where the motion model weighs in.
  Pose2D centre = match.pose;
  bool rejected = false;
  const Eigen::Vector3d off = as_vector(between(predicted, match.pose));
  if (!is_finite(match.pose) || !off.allFinite() || off.dot(motion_information * off) > 25.0) {
    centre = predicted;
    rejected = true;
  }

  // Sample spacing: one standard deviation of the likelihood's Laplace approximation,
  // Σ_obs = s²·(JᵀJ)⁻¹, kept between a quarter and two cells (and 0.1° … 2°).
  const Eigen::Matrix3d obs_cov = s2 * (match.jtj + 1e-6 * Eigen::Matrix3d::Identity()).inverse();
  const double res = params_.resolution;
  auto spacing = [](double variance, double lo, double hi) {
    return std::isfinite(variance) ? std::clamp(std::sqrt(std::max(variance, 0.0)), lo, hi) : hi;
  };
  const Eigen::Vector3d step(spacing(obs_cov(0, 0), 0.25 * res, 2 * res),
                             spacing(obs_cov(1, 1), 0.25 * res, 2 * res),
                             spacing(obs_cov(2, 2), 0.0017, 0.035));
  double log_tau[27];
  Eigen::Vector3d offsets[27];
  int n = 0;
  for (int kx = -1; kx <= 1; ++kx)
    for (int ky = -1; ky <= 1; ++ky)
      for (int kt = -1; kt <= 1; ++kt, ++n) {
        offsets[n] = Eigen::Vector3d(kx * step.x(), ky * step.y(), kt * step.z());
        const Pose2D x{centre.x + offsets[n].x(), centre.y + offsets[n].y(),
                       wrap_angle(centre.yaw + offsets[n].z())};
        const Eigen::Vector3d e = as_vector(between(predicted, x));
        log_tau[n] = -scan_cost(p.map, points, x) / (2 * s2) - 0.5 * e.dot(motion_information * e);
      }
  const double max_log = *std::max_element(log_tau, log_tau + 27);
  double eta = 0, tau[27];
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int j = 0; j < 27; ++j) {
    tau[j] = std::exp(log_tau[j] - max_log);
    eta += tau[j];
    mean += tau[j] * offsets[j];
  }
  mean /= eta;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int j = 0; j < 27; ++j) {
    const Eigen::Vector3d d = offsets[j] - mean;
    cov.noalias() += tau[j] * d * d.transpose();
  }
  cov /= eta;
  // A floor of a tenth of the spacing keeps the Gaussian proper when one sample takes all.
  cov.diagonal() += (0.1 * step).cwiseAbs2();
  p.log_weight += max_log + std::log(eta * step.x() * step.y() * step.z());

  std::mt19937_64 rng = rng_for(seed_, stats_.updates, index);
  std::normal_distribution<double> normal;
  const Eigen::Matrix3d l = cov.llt().matrixL();
  const Eigen::Vector3d draw = mean + l * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  p.pose = {centre.x + draw.x(), centre.y + draw.y(), wrap_angle(centre.yaw + draw.z())};
  p.proposal_covariance = cov;
  return rejected;
}

PoseEstimate RbpfSlam::add_scan(const ScanInput& scan) {
  check_scan(scan);
  ++stats_.scans;
  PoseEstimate estimate;
  bool updated = false;
  if (!started_) {
    started_ = true;
    update_odom_ =
        odometry_.add(scan, scan_points(scan, params_.beam_limits(), params_.max_match_points));
    travelled_ = turned_ = 0;
    for (Particle& p : particles_) {
      if (!fixed_map_) {
        p.pose = initial_pose_;
        insert_scan(p.map, p.pose, scan, params_.beam_limits());
      }
    }
    updated = !fixed_map_;
    if (updated) ++stats_.updates;
  } else {
    // The laser odometry matches the end points as they are, to a map of its own; the particles
    // match them with the range offset meant for their (possibly fixed) map.
    const std::vector<ScanPoint> points = scan_points(
        scan, params_.beam_limits(), params_.max_match_points, params_.match_range_offset);
    const Pose2D before = odometry_.pose();
    const Pose2D odom_now = odometry_.add(
        scan, params_.match_range_offset == 0 || !params_.odometry.enabled
                  ? points
                  : scan_points(scan, params_.beam_limits(), params_.max_match_points));
    const Pose2D step = between(before, odom_now);
    travelled_ += std::hypot(step.x, step.y);
    turned_ += std::abs(step.yaw);
    for (Particle& p : particles_) p.pose = compose(p.pose, step);
    if ((travelled_ >= params_.linear_update || turned_ >= params_.angular_update) &&
        points.size() >= 10) {
      const Pose2D motion = between(update_odom_, odom_now);
      const double dt = std::hypot(motion.x, motion.y), dr = std::abs(motion.yaw);
      const double st = params_.srr * dt + params_.srt * dr + params_.min_translation_sigma;
      const double sr = params_.str * dt + params_.stt * dr + params_.min_rotation_sigma;
      const Eigen::Matrix3d information =
          Eigen::Vector3d(1 / (st * st), 1 / (st * st), 1 / (sr * sr)).asDiagonal();
      std::vector<char> rejected(particles_.size(), 0);
      pool_->run(particles_.size(), [&](std::size_t i) {
        Particle& p = particles_[i];
        rejected[i] = update_particle(p, i, points, information) ? 1 : 0;
        if (!fixed_map_) insert_scan(p.map, p.pose, scan, params_.beam_limits());
      });
      stats_.rejected_matches +=
          static_cast<std::size_t>(std::count(rejected.begin(), rejected.end(), 1));
      ++stats_.updates;
      update_odom_ = odom_now;
      travelled_ = turned_ = 0;
      updated = true;
      resample();
    }
  }
  stats_.odometry_corrected = odometry_.corrected();
  stats_.odometry_rejected = odometry_.rejected();
  for (Particle& p : particles_)
    p.node = std::make_shared<const Node>(Node{p.pose, odometry_.pose(), updated, p.node});
  estimate.pose = particles_[best_index()].pose;
  estimate.covariance = covariance();
  estimate.updated = updated;
  return estimate;
}

void RbpfSlam::resample() {
  const std::size_t n = particles_.size();
  double max_log = -std::numeric_limits<double>::infinity();
  for (const Particle& p : particles_) max_log = std::max(max_log, p.log_weight);
  std::vector<double> w(n);
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += (w[i] = std::exp(particles_[i].log_weight - max_log));
  double sum_sq = 0;
  for (double& wi : w) {
    wi /= sum;
    sum_sq += wi * wi;
  }
  stats_.neff = 1.0 / sum_sq / static_cast<double>(n);
  // Keep the log weights near 0 so that they never overflow over a long run.
  for (Particle& p : particles_) p.log_weight -= max_log;
  if (stats_.neff >= params_.resample_threshold) return;
  ++stats_.resamples;
  // Systematic resampling: one uniform draw, N equally spaced pointers into the cumulative weights.
  std::mt19937_64 rng = rng_for(seed_, stats_.updates, n);
  const double u0 = std::uniform_real_distribution<double>(0, 1.0 / static_cast<double>(n))(rng);
  std::vector<Particle> next;
  next.reserve(n);
  double cumulative = w[0];
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = u0 + static_cast<double>(i) / static_cast<double>(n);
    while (u > cumulative && k + 1 < n) cumulative += w[++k];
    next.push_back(particles_[k]);
    next.back().log_weight = 0;
  }
  particles_ = std::move(next);
}

std::size_t RbpfSlam::best_index() const {
  std::size_t best = 0;
  for (std::size_t i = 1; i < particles_.size(); ++i)
    if (particles_[i].log_weight > particles_[best].log_weight) best = i;
  return best;
}

Eigen::Matrix3d RbpfSlam::covariance() const {
  double max_log = -std::numeric_limits<double>::infinity();
  for (const Particle& p : particles_) max_log = std::max(max_log, p.log_weight);
  const Pose2D ref = particles_[best_index()].pose;
  double sum = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero(), proposal = Eigen::Matrix3d::Zero();
  std::vector<std::pair<double, Eigen::Vector3d>> d;
  for (const Particle& p : particles_) {
    const double w = std::exp(p.log_weight - max_log);
    const Eigen::Vector3d e(p.pose.x - ref.x, p.pose.y - ref.y, wrap_angle(p.pose.yaw - ref.yaw));
    d.emplace_back(w, e);
    sum += w;
    mean += w * e;
    proposal += w * p.proposal_covariance;
  }
  mean /= sum;
  for (const auto& [w, e] : d) spread += w * (e - mean) * (e - mean).transpose();
  return (spread + proposal) / sum;
}

std::vector<Pose2D> RbpfSlam::trajectory() const {
  std::vector<const Node*> chain;
  for (const Node* n = particles_.empty() ? nullptr : particles_[best_index()].node.get();
       n != nullptr; n = n->parent.get())
    chain.push_back(n);
  std::reverse(chain.begin(), chain.end());
  std::vector<Pose2D> poses(chain.size());
  for (std::size_t i = 0; i < chain.size(); ++i) poses[i] = chain[i]->pose;
  // Between updates a and b the scans have odometry poses from a; the update at b found the
  // correction T = x_b ⊕ x̂_b⁻¹ (x̂_b: odometry from a). Scan i gets the share f of it, f its
  // motion so far over the whole (translation plus rotation, m and rad alike), applied as
  // (f·t, f·θ): first order in T, which is a few centimetres and degrees.
  std::size_t a = 0;
  while (a < chain.size()) {
    std::size_t b = a + 1;
    while (b < chain.size() && !chain[b]->updated) ++b;
    if (b >= chain.size()) break;
    const Pose2D predicted_b = compose(chain[a]->pose, between(chain[a]->odom, chain[b]->odom));
    const Pose2D t = compose(chain[b]->pose, inverse(predicted_b));
    std::vector<double> progress(b - a + 1, 0.0);
    for (std::size_t i = a + 1; i <= b; ++i) {
      const Pose2D d = between(chain[i - 1]->odom, chain[i]->odom);
      progress[i - a] = progress[i - a - 1] + std::hypot(d.x, d.y) + std::abs(d.yaw);
    }
    const double total = progress.back();
    for (std::size_t i = a + 1; i < b; ++i) {
      const double f = total > 0 ? progress[i - a] / total
                                 : static_cast<double>(i - a) / static_cast<double>(b - a);
      const Pose2D partial{f * t.x, f * t.y, f * t.yaw};
      poses[i] = compose(partial, chain[i]->pose);
    }
    a = b;
  }
  return poses;
}

OccupancyGrid RbpfSlam::map() const {
  return particles_[best_index()].map.to_grid(params_.occupied_above);
}

const TiledMap& RbpfSlam::best_map() const { return particles_[best_index()].map; }

}  // namespace mavi::mapping
