#include "mavi/ptru/head_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mavi::ptru {

double dejittered_stamp(const std::deque<double>& stamps, std::size_t window) {
  const std::size_t n = stamps.size();
  if (window < 2 || n < window) return n ? stamps.back() : 0.0;
  std::vector<double> steps;
  for (std::size_t i = n - window + 1; i < n; ++i) steps.push_back(stamps[i] - stamps[i - 1]);
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (const double d : steps) {
    if (!(d > 0.7 * median && d < 1.3 * median)) return stamps.back();
  }
  // The line t_j = a + b j through (j, t_j), j = 0 … w−1, at j = w−1 (stamps taken relative to
  // the newest, so the sums stay small).
  double sj = 0, st = 0, sjj = 0, sjt = 0;
  const double w = static_cast<double>(window);
  for (std::size_t j = 0; j < window; ++j) {
    const double x = static_cast<double>(j), y = stamps[n - window + j] - stamps.back();
    sj += x;
    st += y;
    sjj += x * x;
    sjt += x * y;
  }
  const double b = (w * sjt - sj * st) / (w * sjj - sj * sj), a = (st - b * sj) / w;
  return stamps.back() + a + b * (w - 1);
}

std::vector<TraceSample> dejittered(const std::vector<TraceSample>& trace, std::size_t window) {
  std::vector<TraceSample> out = trace;
  std::deque<double> stamps;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    stamps.push_back(trace[i].t);
    if (stamps.size() > std::max<std::size_t>(window, 1)) stamps.pop_front();
    // Kept in order: the estimate moves a stamp by a fraction of a step at most.
    out[i].t = std::max(dejittered_stamp(stamps, window), i ? out[i - 1].t + 1e-6 : -1e300);
  }
  return out;
}

void HeadPredictor::add(double t, const Eigen::Quaterniond& q) {
  if (!q.coeffs().allFinite() || !std::isfinite(t) || q.norm() < 0.5) {
    ++rejected_;
    return;
  }
  if (!stamps_.empty() && t <= stamps_.back()) {
    // A little out of order: a late duplicate, dropped. Far back: the HMD's clock restarted (or
    // stepped); the history is of another time line and starts again.
    if (t > stamps_.back() - 0.5) {
      ++rejected_;
      return;
    }
    samples_.clear();
    stamps_.clear();
  }
  // After a gap longer than the history kept, the old samples say nothing about the motion now.
  if (!stamps_.empty() && t - stamps_.back() > keep_s_) {
    samples_.clear();
    stamps_.clear();
  }
  stamps_.push_back(t);
  if (stamps_.size() > std::max<std::size_t>(dejitter_samples_, 1)) stamps_.pop_front();
  const double clock = dejittered_stamp(stamps_, dejitter_samples_);
  samples_.push_back(
      {samples_.empty() ? clock : std::max(clock, samples_.back().t + 1e-6), canonical(q)});
  while (samples_.size() > 2 && t - samples_.front().t > keep_s_) samples_.pop_front();
}

Eigen::Quaterniond HeadPredictor::predict(double horizon) const {
  if (samples_.empty()) return Eigen::Quaterniond::Identity();
  // The horizon counts from the stamp as received; the motion, from the de-jittered one.
  return canonical(exp_map(extrapolate(horizon + stamps_.back() - samples_.back().t)) *
                   samples_.back().q);
}

namespace {

class Hold : public HeadPredictor {
 public:
  explicit Hold(std::size_t dejitter) { dejitter_samples_ = dejitter; }
  std::string name() const override { return "hold"; }

 protected:
  Vec3 extrapolate(double) const override { return {0, 0, 0}; }
};

// r_i = log(q_i · q_last⁻¹): where sample i is, seen from the newest, in the reference frame.
Vec3 relative(const Eigen::Quaterniond& q, const Eigen::Quaterniond& last) {
  return log_map(q * last.conjugate());
}

class ConstantVelocity : public HeadPredictor {
 public:
  ConstantVelocity(double span, std::size_t dejitter) : span_(span) {
    dejitter_samples_ = dejitter;
  }
  std::string name() const override { return "constant_velocity"; }

 protected:
  Vec3 extrapolate(double h) const override {
    if (samples_.size() < 2) return {0, 0, 0};
    const Sample& last = samples_.back();
    // The newest sample at least `span` older than the last (or the oldest there is).
    std::size_t i = samples_.size() - 2;
    while (i > 0 && last.t - samples_[i].t < span_) --i;
    const Sample& old = samples_[i];
    const Vec3 r = relative(old.q, last.q);  // = −ω (t_last − t_old)
    const double dt = last.t - old.t;
    return {-r[0] / dt * h, -r[1] / dt * h, -r[2] / dt * h};
  }

 private:
  double span_;
};

class DampedVelocity : public HeadPredictor {
 public:
  explicit DampedVelocity(const PredictorParams& p) : p_(p) {
    keep_s_ = std::max(0.5, 6 * p.window_s);
    dejitter_samples_ = p.dejitter_samples;
  }
  std::string name() const override { return "damped_velocity"; }

 protected:
  Vec3 extrapolate(double h) const override {
    if (samples_.size() < 3) return {0, 0, 0};
    const Sample& last = samples_.back();
    // Weighted least squares of r(τ) = a + ω τ + ½ α τ² (τ = t − t_last ≤ 0), per axis, with
    // weights e^{τ/window}: the normal equations of the three unknowns.
    double m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    double b[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // [axis][unknown]
    for (const Sample& s : samples_) {
      const double tau = s.t - last.t;
      const double w = std::exp(tau / p_.window_s);
      const double f[3] = {1, tau, 0.5 * tau * tau};
      const Vec3 r = relative(s.q, last.q);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m[i][j] += w * f[i] * f[j];
        for (int k = 0; k < 3; ++k) b[k][i] += w * f[i] * r[static_cast<std::size_t>(k)];
      }
    }
    // Solve by Cramer's rule (3 × 3, well conditioned for a window of several samples).
    const auto det3 = [](const double a[3][3]) {
      return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
             a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
             a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    };
    const double d = det3(m);
    if (std::fabs(d) < 1e-30) return {0, 0, 0};
    const double gain = p_.decay_s > 0 ? p_.decay_s * (1 - std::exp(-h / p_.decay_s)) : h;
    Vec3 out;
    for (std::size_t k = 0; k < 3; ++k) {
      double mw[3][3], ma[3][3];
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) mw[i][j] = ma[i][j] = m[i][j];
        mw[i][1] = b[k][i];
        ma[i][2] = b[k][i];
      }
      const double omega = det3(mw) / d, alpha = det3(ma) / d;
      out[k] = omega * gain + 0.5 * alpha * h * h * p_.accel_gain;
    }
    return out;
  }

 private:
  PredictorParams p_;
};

// The orientation at t from samples in time order (slerp; clamped to the ends).
template <class Samples>
Eigen::Quaterniond at_time(const Samples& samples, double t) {
  if (t <= samples.front().t) return samples.front().q;
  if (t >= samples.back().t) return samples.back().q;
  const auto it = std::upper_bound(samples.begin(), samples.end(), t,
                                   [](double v, const auto& s) { return v < s.t; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  return a.q.slerp((t - a.t) / (b.t - a.t), b.q);
}

// r_1 … r_N: the head 1 … N lags before `t_last`, seen from the orientation at t_last.
template <class Samples>
std::vector<double> lagged(const Samples& samples, double t_last, const Eigen::Quaterniond& last,
                           double lag, std::size_t order) {
  std::vector<double> r(3 * order);
  for (std::size_t i = 0; i < order; ++i) {
    const Vec3 v = relative(at_time(samples, t_last - static_cast<double>(i + 1) * lag), last);
    for (std::size_t k = 0; k < 3; ++k) r[3 * i + k] = v[k];
  }
  return r;
}

// The frame the anisotropic predictor works in: turned about the vertical so that x is the newest
// line of sight's heading (yaw axis z, pitch about y, roll about x, roughly): heads turn
// differently about the vertical than up and down.
double heading_of(const Eigen::Quaterniond& q) {
  const Vec3 s = rotate(q, {1, 0, 0});
  return std::atan2(s[1], s[0]);
}
Vec3 turn_z(const Vec3& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]};
}

// The features of the linear predictor, per axis: r_1 … r_N, and with speed terms also
// |ω| r_1 … |ω| r_N (|ω| = |r_1| / lag, the newest speed): the coefficients can then depend on
// how fast the head turns — a slow drift and a fast turn end differently — and the predictor stays
// linear in its coefficients.
std::vector<double> features(const std::vector<double>& r, std::size_t order, double lag,
                             bool speed_terms) {
  if (!speed_terms) return r;
  const double speed = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) / lag;
  std::vector<double> f(r);
  f.resize(6 * order);
  for (std::size_t i = 0; i < 3 * order; ++i) f[3 * order + i] = speed * r[i];
  return f;
}

class Linear : public HeadPredictor {
 public:
  explicit Linear(LinearPredictorModel m) : m_(std::move(m)) {
    dejitter_samples_ = m_.dejitter_samples;
    keep_s_ = std::max(0.5, static_cast<double>(m_.order + 2) * m_.lag_s);
  }
  std::string name() const override { return "linear"; }

 protected:
  Vec3 extrapolate(double h) const override {
    if (samples_.size() < 2 || m_.horizons_s.empty()) return {0, 0, 0};
    const Sample& last = samples_.back();
    std::vector<double> r = lagged(samples_, last.t, last.q, m_.lag_s, m_.order);
    const double heading = m_.per_axis ? heading_of(last.q) : 0.0;
    if (m_.per_axis) {
      for (std::size_t i = 0; i < m_.order; ++i) {
        const Vec3 v = turn_z({r[3 * i], r[3 * i + 1], r[3 * i + 2]}, -heading);
        for (std::size_t k = 0; k < 3; ++k) r[3 * i + k] = v[k];
      }
    }
    r = features(r, m_.order, m_.lag_s, m_.speed_terms);
    const std::size_t n = r.size() / 3;  // features per axis
    const std::size_t sets = m_.per_axis ? 3 : 1;
    // The coefficients at h, linear between the grid's horizons (0 at h = 0: the newest sample).
    std::vector<double> c(n * sets, 0.0);
    const auto& hs = m_.horizons_s;
    if (h <= hs.front()) {
      for (std::size_t i = 0; i < c.size(); ++i)
        c[i] = m_.coefficients.front()[i] * std::max(0.0, h) / hs.front();
    } else if (h >= hs.back()) {
      for (std::size_t i = 0; i < c.size(); ++i) c[i] = m_.coefficients.back()[i];
    } else {
      const auto k =
          static_cast<std::size_t>(std::upper_bound(hs.begin(), hs.end(), h) - hs.begin());
      const double f = (h - hs[k - 1]) / (hs[k] - hs[k - 1]);
      for (std::size_t i = 0; i < c.size(); ++i)
        c[i] = (1 - f) * m_.coefficients[k - 1][i] + f * m_.coefficients[k][i];
    }
    Vec3 out{0, 0, 0};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t set = m_.per_axis ? k : 0;
      for (std::size_t i = 0; i < n; ++i) out[k] += c[set * n + i] * r[3 * i + k];
    }
    return m_.per_axis ? turn_z(out, heading) : out;
  }

 private:
  LinearPredictorModel m_;
};

// Ridge least squares by Cholesky: (A + λ tr(A)/n I) c = b, A symmetric positive semi-definite.
std::vector<double> solve_ridge(std::vector<double> A, const std::vector<double>& b,
                                std::size_t order, double ridge) {
  double scale = 0;
  for (std::size_t i = 0; i < order; ++i) scale += A[i * order + i];
  for (std::size_t i = 0; i < order; ++i)
    A[i * order + i] += ridge * scale / static_cast<double>(order) + 1e-300;
  std::vector<double> L(order * order, 0.0);
  for (std::size_t i = 0; i < order; ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      double sum = A[i * order + j];
      for (std::size_t k = 0; k < j; ++k) sum -= L[i * order + k] * L[j * order + k];
      L[i * order + j] = i == j ? std::sqrt(std::max(sum, 1e-300)) : sum / L[j * order + j];
    }
  }
  std::vector<double> z(order), c(order);
  for (std::size_t i = 0; i < order; ++i) {
    double sum = b[i];
    for (std::size_t k = 0; k < i; ++k) sum -= L[i * order + k] * z[k];
    z[i] = sum / L[i * order + i];
  }
  for (std::size_t i = order; i-- > 0;) {
    double sum = z[i];
    for (std::size_t k = i + 1; k < order; ++k) sum -= L[k * order + i] * c[k];
    c[i] = sum / L[i * order + i];
  }
  return c;
}

}  // namespace

std::vector<double> LinearFitOptions::default_horizons() {
  std::vector<double> h;
  for (int ms = 10; ms <= 400; ms += 10) h.push_back(ms / 1000.0);
  return h;
}

LinearPredictorModel fit_linear_predictor(const std::vector<std::vector<TraceSample>>& traces,
                                          const LinearFitOptions& o) {
  const double lag_s = o.lag_s, ridge = o.ridge, tail_power = o.tail_power;
  const std::size_t lags = o.lags;
  const bool speed_terms = o.speed_terms, per_axis = o.per_axis;
  if (!(lag_s > 0) || lags == 0 || o.horizons_s.empty() || !(tail_power >= 1)) {
    throw std::invalid_argument(
        "fit_linear_predictor: lag_s > 0, lags > 0, horizons and tail_power >= 1 needed");
  }
  LinearPredictorModel m;
  m.lag_s = lag_s;
  m.order = lags;
  m.dejitter_samples = o.dejitter_samples;
  m.speed_terms = speed_terms;
  m.horizons_s = o.horizons_s;
  m.per_axis = per_axis;
  const std::size_t order = lags * (speed_terms ? 2 : 1);  // coefficients per axis and horizon
  const std::size_t sets = per_axis ? 3 : 1;
  // One row per usable sample: its features (3 × order, axis k of feature i at 3 i + k), the
  // rotation to predict, and the line of sight (in the features' frame) for the residual's weight.
  struct Row {
    std::vector<double> x;
    Vec3 y, sight;
  };
  // The features see the stamps as the predictor will (de-jittered); what they predict is the
  // trace as recorded, `h` after the de-jittered stamp (predict() asks for that horizon).
  std::vector<std::vector<TraceSample>> clocked;
  for (const auto& trace : traces) clocked.push_back(dejittered(trace, o.dejitter_samples));
  for (const double h : o.horizons_s) {
    std::vector<Row> rows;
    for (std::size_t n = 0; n < traces.size(); ++n) {
      const auto& trace = traces[n];
      for (const TraceSample& s : clocked[n]) {
        if (s.t - trace.front().t < static_cast<double>(lags) * lag_s || s.t + h > trace.back().t)
          continue;
        std::vector<double> r = lagged(clocked[n], s.t, s.q, lag_s, lags);
        Vec3 y = relative(at_time(trace, s.t + h), s.q);
        Vec3 sight = rotate(s.q, {1, 0, 0});
        if (per_axis) {
          const double heading = heading_of(s.q);
          for (std::size_t i = 0; i < lags; ++i) {
            const Vec3 v = turn_z({r[3 * i], r[3 * i + 1], r[3 * i + 2]}, -heading);
            for (std::size_t k = 0; k < 3; ++k) r[3 * i + k] = v[k];
          }
          y = turn_z(y, -heading);
          sight = turn_z(sight, -heading);
        }
        rows.push_back({features(r, lags, lag_s, speed_terms), y, sight});
      }
    }
    if (rows.size() < order) throw std::invalid_argument("fit_linear_predictor: too little data");
    // Iteratively reweighted least squares for the L_p norm of the view's error (Lawson's
    // algorithm; Schlossmacher 1973 for p = 1): each pass solves weighted normal equations with
    // w = |e|^(p−2) from the last pass's residuals. Only the part of e across the line of sight
    // turns the view (a rotation by a small e moves the sight by e × sight), so the roll about it
    // is left out of |e|. p = 2 is plain least squares, one pass.
    std::vector<double> weight(rows.size(), 1.0), row;
    const int passes = tail_power == 2.0 ? 1 : 12;
    for (int pass = 0; pass < passes; ++pass) {
      std::vector<std::vector<double>> A(sets, std::vector<double>(order * order, 0.0)),
          b(sets, std::vector<double>(order, 0.0));
      for (std::size_t n = 0; n < rows.size(); ++n) {
        const Row& q = rows[n];
        for (std::size_t k = 0; k < 3; ++k) {
          const std::size_t set = per_axis ? k : 0;
          for (std::size_t i = 0; i < order; ++i) {
            const double wx = weight[n] * q.x[3 * i + k];
            b[set][i] += wx * q.y[k];
            for (std::size_t j = 0; j < order; ++j) A[set][i * order + j] += wx * q.x[3 * j + k];
          }
        }
      }
      row.clear();
      for (std::size_t set = 0; set < sets; ++set) {
        const std::vector<double> c = solve_ridge(A[set], b[set], order, ridge);
        row.insert(row.end(), c.begin(), c.end());
      }
      if (pass + 1 == passes) break;
      for (std::size_t n = 0; n < rows.size(); ++n) {
        const Row& q = rows[n];
        Vec3 e = q.y;
        for (std::size_t k = 0; k < 3; ++k) {
          const std::size_t set = per_axis ? k : 0;
          for (std::size_t i = 0; i < order; ++i) e[k] -= row[set * order + i] * q.x[3 * i + k];
        }
        const double along = e[0] * q.sight[0] + e[1] * q.sight[1] + e[2] * q.sight[2];
        const double across =
            std::sqrt(std::max(0.0, e[0] * e[0] + e[1] * e[1] + e[2] * e[2] - along * along));
        // A floor of 0.05° keeps a sample predicted exactly from taking all the weight (p < 2).
        weight[n] = std::pow(std::max(across, 0.05 * M_PI / 180), tail_power - 2);
      }
    }
    m.coefficients.push_back(row);
  }
  return m;
}

LinearPredictorModel load_linear_predictor(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  LinearPredictorModel m;
  bool have_lag = false, have_order = false;
  std::string line;
  // A small YAML subset, as save_linear_predictor() writes it: `key: value` and `key: [a, b, ...]`
  // lines, `- [..]` lines under `coefficients:`; '#' starts a comment.
  bool in_coefficients = false;
  const auto numbers = [&](const std::string& text) {
    std::vector<double> v;
    const auto open = text.find('['), close = text.find(']');
    if (open == std::string::npos || close == std::string::npos)
      throw std::runtime_error(path + ": '" + text + "' is not a [list]");
    std::stringstream ss(text.substr(open + 1, close - open - 1));
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || !std::isfinite(x))
        throw std::runtime_error(path + ": '" + cell + "' is not a number");
      v.push_back(x);
    }
    return v;
  };
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto first = line.find_first_not_of(" \t");
    if (line[first] == '-') {
      if (!in_coefficients) throw std::runtime_error(path + ": a list item outside coefficients");
      m.coefficients.push_back(numbers(line));
      continue;
    }
    in_coefficients = false;
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      throw std::runtime_error(path + ": '" + line + "' is not `key: value`");
    const std::string key = line.substr(first, colon - first), value = line.substr(colon + 1);
    const auto scalar = [&](double lo, double hi) {
      char* end = nullptr;
      const double x = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || !std::isfinite(x) || x < lo || x > hi ||
          value.find_first_not_of(" \t\r", static_cast<std::size_t>(end - value.c_str())) !=
              std::string::npos) {
        throw std::runtime_error(path + ": " + key + " = '" + value + "' is not a number in [" +
                                 std::to_string(lo) + ", " + std::to_string(hi) + "]");
      }
      return x;
    };
    if (key == "lag_s") {
      m.lag_s = scalar(1e-4, 1.0);
      have_lag = true;
    } else if (key == "order") {
      const double n = scalar(1, 100);
      if (n != std::floor(n)) throw std::runtime_error(path + ": order must be a whole number");
      m.order = static_cast<std::size_t>(n);
      have_order = true;
    } else if (key == "dejitter_samples") {
      const double n = scalar(0, 64);
      if (n != std::floor(n))
        throw std::runtime_error(path + ": dejitter_samples must be a whole number");
      m.dejitter_samples = static_cast<std::size_t>(n);
    } else if (key == "per_axis") {
      if (value.find("true") == std::string::npos && value.find("false") == std::string::npos) {
        throw std::runtime_error(path + ": per_axis must be true or false");
      }
      m.per_axis = value.find("true") != std::string::npos;
    } else if (key == "speed_terms") {
      if (value.find("true") == std::string::npos && value.find("false") == std::string::npos) {
        throw std::runtime_error(path + ": speed_terms must be true or false");
      }
      m.speed_terms = value.find("true") != std::string::npos;
    } else if (key == "horizons_s") {
      m.horizons_s = numbers(value);
    } else if (key == "coefficients") {
      in_coefficients = true;
    } else {
      throw std::runtime_error(path + ": unknown key '" + key +
                               "' (known: lag_s, order, dejitter_samples, speed_terms, per_axis, "
                               "horizons_s, coefficients)");
    }
  }
  if (!have_lag || !have_order || m.horizons_s.empty())
    throw std::runtime_error(path + ": needs lag_s, order, horizons_s and coefficients");
  if (!(m.lag_s > 0) || m.order == 0 || m.coefficients.size() != m.horizons_s.size()) {
    throw std::runtime_error(path + ": one coefficient row per horizon, lag_s > 0, order > 0");
  }
  for (const auto& row : m.coefficients) {
    if (row.size() != m.order * (m.speed_terms ? 2 : 1) * (m.per_axis ? 3 : 1)) {
      throw std::runtime_error(
          path + ": every coefficient row needs `order` values (twice that with speed_terms)");
    }
  }
  for (std::size_t i = 1; i < m.horizons_s.size(); ++i) {
    if (!(m.horizons_s[i] > m.horizons_s[i - 1]))
      throw std::runtime_error(path + ": horizons_s must increase");
  }
  if (!(m.horizons_s.front() > 0)) throw std::runtime_error(path + ": horizons_s must be > 0");
  return m;
}

void save_linear_predictor(const LinearPredictorModel& m, const std::string& path,
                           const std::string& comment) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot be written");
  out << comment;
  out.precision(9);
  out << "lag_s: " << m.lag_s << "\norder: " << m.order
      << "\ndejitter_samples: " << m.dejitter_samples
      << "\nspeed_terms: " << (m.speed_terms ? "true" : "false")
      << "\nper_axis: " << (m.per_axis ? "true" : "false") << "\nhorizons_s: [";
  for (std::size_t i = 0; i < m.horizons_s.size(); ++i) out << (i ? ", " : "") << m.horizons_s[i];
  out << "]\ncoefficients:  # one row per horizon: c_1 (the newest lag) … c_order\n";
  for (const auto& row : m.coefficients) {
    out << "  - [";
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? ", " : "") << row[i];
    out << "]\n";
  }
}

std::unique_ptr<HeadPredictor> make_predictor(const std::string& name, const PredictorParams& p) {
  if (name == "hold") return std::make_unique<Hold>(p.dejitter_samples);
  if (name == "constant_velocity")
    return std::make_unique<ConstantVelocity>(p.velocity_span_s, p.dejitter_samples);
  if (name == "damped_velocity") return std::make_unique<DampedVelocity>(p);
  if (name == "linear")
    return p.linear.coefficients.empty() ? nullptr : std::make_unique<Linear>(p.linear);
  return nullptr;
}

const std::vector<std::string>& predictor_names() {
  static const std::vector<std::string> names{"hold", "constant_velocity", "damped_velocity",
                                              "linear"};
  return names;
}

}  // namespace mavi::ptru
