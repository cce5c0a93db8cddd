#include "localization/particle_filter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "core/odometry_model.h"

namespace doornav::localization {
namespace {

// log(exp(a) + exp(b)) without overflow.
double LogAddExp(double a, double b) {
  if (a < b) std::swap(a, b);
  return a + std::log1p(std::exp(b - a));
}

}  // namespace

int KldBound(int k, double epsilon, double z) {
  if (k <= 1) return 1;
  const double a = 2.0 / (9.0 * (k - 1));
  const double b = 1.0 - a + std::sqrt(a) * z;
  return static_cast<int>(std::ceil((k - 1) / (2.0 * epsilon) * b * b * b));
}

namespace {

uint64_t Mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

}  // namespace

ParticleFilter::ParticleFilter(const OccupancyGrid& grid, const MclOptions& options,
                               double range_max_m, uint64_t seed)
    : grid_(grid),
      options_(options),
      field_(grid, options.field, range_max_m),
      pool_(std::make_unique<ThreadPool>(std::max(1, options.threads))),
      rng_(seed) {
  for (int i = 0; i < grid.width() * grid.height(); ++i) {
    if (grid.State(i) == CellState::kFree) free_cells_.push_back(i);
  }
  const size_t cap = std::max(options.max_particles, options.min_particles);
  p_.x.reserve(cap);
  next_.x.reserve(cap);
  bin_table_.assign(2 * cap + 1, 0);
}

ParticleFilter::~ParticleFilter() = default;

Pose2 ParticleFilter::RandomFreePose() {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (free_cells_.empty()) return {};
  const int cell = free_cells_[std::min<size_t>(free_cells_.size() - 1,
                                                 static_cast<size_t>(u(rng_) * free_cells_.size()))];
  const double res = grid_.resolution();
  const int cx = cell % grid_.width(), cy = cell / grid_.width();
  return {grid_.origin().x + (cx + u(rng_)) * res, grid_.origin().y + (cy + u(rng_)) * res,
          NormalizeAngle((u(rng_) * 2.0 - 1.0) * M_PI)};
}

void ParticleFilter::InitGaussian(const Pose2& pose, double std_xy, double std_theta, int n) {
  std::normal_distribution<double> nd(0.0, 1.0);
  p_.Resize(n);
  for (int i = 0; i < n; ++i) {
    p_.x[i] = pose.x + std_xy * nd(rng_);
    p_.y[i] = pose.y + std_xy * nd(rng_);
    p_.theta[i] = NormalizeAngle(pose.theta + std_theta * nd(rng_));
    p_.log_w[i] = 0.0;
  }
  have_odom_ = false;
  have_avg_ = false;
  weights_.assign(n, 1.0 / n);
  OnInit(n);
  ComputeEstimate();
}

void ParticleFilter::InitGlobal(int n) {
  p_.Resize(n);
  for (int i = 0; i < n; ++i) {
    const Pose2 q = RandomFreePose();
    p_.x[i] = q.x;
    p_.y[i] = q.y;
    p_.theta[i] = q.theta;
    p_.log_w[i] = 0.0;
  }
  have_odom_ = false;
  have_avg_ = false;
  weights_.assign(n, 1.0 / n);
  OnInit(n);
  ComputeEstimate();
}

void ParticleFilter::RefreshWeights() {
  const size_t n = p_.size();
  weights_.resize(n);
  const double mx = *std::max_element(p_.log_w.begin(), p_.log_w.end());
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += weights_[i] = std::exp(p_.log_w[i] - mx);
  for (size_t i = 0; i < n; ++i) weights_[i] /= sum;
}

void ParticleFilter::AccumulateLogLikelihood(int begin, int end, double* log_lik) const {
  const size_t nb = beam_points_.size();
  for (int i = begin; i < end; ++i) {
    const double c = std::cos(p_.theta[i]), s = std::sin(p_.theta[i]);
    const double px = p_.x[i], py = p_.y[i];
    double sum = 0.0;
    for (size_t b = 0; b < nb; ++b) {
      const Vec2& q = beam_points_[b];
      sum += field_.LogLikelihood(px + c * q.x() - s * q.y(), py + s * q.x() + c * q.y());
    }
    log_lik[i] += sum;
  }
}

bool ParticleFilter::Update(const Pose2& odom, const LaserScan& scan, const Pose2& robot_T_laser,
                            double t_s) {
  if (!std::isfinite(odom.x) || !std::isfinite(odom.y) || !std::isfinite(odom.theta) ||
      !std::isfinite(t_s)) {
    ++rejected_odometry_;
    return false;
  }
  odom_ = odom;
  if (p_.size() == 0) return false;
  bool first = !have_odom_;
  if (first) {
    have_odom_ = true;
    last_update_odom_ = odom;
    last_update_t_ = t_s;
  }
  const OdometryDelta delta = DecomposeMotion(last_update_odom_, odom);
  const double dtheta = std::abs(AngleDiff(odom.theta, last_update_odom_.theta));
  if (!first && (delta.trans > options_.max_odom_step_m || dtheta > options_.max_odom_step_rad)) {
    last_update_odom_ = odom;
    ++rejected_odometry_;
    return false;
  }
  if (!first && delta.trans < options_.update_min_d_m && dtheta < options_.update_min_a_rad) {
    OnStationaryScan(scan, robot_T_laser, t_s - last_stationary_t_);
    last_stationary_t_ = t_s;
    return false;
  }
  last_stationary_t_ = t_s;
  const auto start = std::chrono::steady_clock::now();
  auto lap = [last = start]() mutable {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last).count();
    last = now;
    return ms;
  };
  const int n = size();

  // 1. Sampling: the odometry motion model (single-threaded: it draws from
  // the one seeded engine, so runs are reproducible).
  if (!first) {
    for (int i = 0; i < n; ++i) {
      const OdometryDelta d = SampleNoisyDelta(delta, options_.alpha, &rng_);
      const Pose2 q = ApplyDelta({p_.x[i], p_.y[i], p_.theta[i]}, d);
      p_.x[i] = q.x;
      p_.y[i] = q.y;
      p_.theta[i] = q.theta;
    }
  }
  OnPredict(t_s - last_update_t_);
  last_update_odom_ = odom;
  last_update_t_ = t_s;
  timings_.motion_ms = lap();

  // 2. Importance: beams evenly spaced over the scan, invalid and max-range
  // readings skipped (as amcl), endpoints in the robot frame.
  beam_points_.clear();
  beam_indices_.clear();
  const int total = scan.size();
  const int want = std::max(1, options_.beams);
  const double step = total > want ? static_cast<double>(total) / want : 1.0;
  for (double k = 0; k < total; k += step) {
    const int i = static_cast<int>(k);
    if (!scan.IsValid(i)) continue;
    beam_points_.push_back(scan.Endpoint(i, robot_T_laser));
    beam_indices_.push_back(i);
  }
  OnBeamsSelected();
  log_lik_.assign(n, 0.0);
  pool_->ParallelFor(n, [this](int b, int e) { AccumulateLogLikelihood(b, e, log_lik_.data()); });

  // Average likelihood for augmented MCL: sum_i w_prev_i * p(z | x_i), with
  // the previous weights normalised (only needed when injecting).
  double log_norm_prev = 0.0;
  if (options_.augmented) {
    const double mx_prev = *std::max_element(p_.log_w.begin(), p_.log_w.end());
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += std::exp(p_.log_w[i] - mx_prev);
    log_norm_prev = mx_prev + std::log(s);
  }
  double mx = -INFINITY;
  for (int i = 0; i < n; ++i) {
    p_.log_w[i] += options_.likelihood_exponent * log_lik_[i];
    mx = std::max(mx, p_.log_w[i]);
  }
  double sum = 0.0, sum2 = 0.0;
  weights_.resize(n);
  for (int i = 0; i < n; ++i) {
    p_.log_w[i] -= mx;  // normalise by subtracting the maximum
    const double w = std::exp(p_.log_w[i]);
    weights_[i] = w;
    sum += w;
    sum2 += w * w;
  }
  // weights_ holds the normalised weights from here on (the door update, the
  // estimate and resampling all read them).
  for (int i = 0; i < n; ++i) weights_[i] /= sum;
  double p_inject = 0.0;
  if (options_.augmented) {
    const double log_w_avg = mx + std::log(sum) - log_norm_prev;
    if (!have_avg_) {
      log_w_slow_ = log_w_fast_ = log_w_avg;
      have_avg_ = true;
    } else {
      log_w_slow_ = LogAddExp(std::log1p(-options_.alpha_slow) + log_w_slow_,
                              std::log(options_.alpha_slow) + log_w_avg);
      log_w_fast_ = LogAddExp(std::log1p(-options_.alpha_fast) + log_w_fast_,
                              std::log(options_.alpha_fast) + log_w_avg);
    }
    p_inject = std::max(0.0, 1.0 - std::exp(log_w_fast_ - log_w_slow_));
  }

  timings_.importance_ms = lap();
  // 3. The derived filter's per-particle state update (door Kalman filters).
  OnWeighted(scan, robot_T_laser);
  timings_.state_update_ms = lap();
  ComputeEstimate();
  timings_.estimate_ms = lap();

  // 4. Resampling when the effective sample size is low (or to inject).
  const double ess = sum * sum / sum2;
  if (ess < options_.resample_ess_fraction * n || p_inject > 0.0) {
    Resample(p_inject);
  }
  timings_.resample_ms = lap();
  OnUpdated();
  timings_.state_update_ms += lap();
  ++updates_;
  last_update_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return true;
}

int ParticleFilter::KldTarget(const std::vector<int>& parents, int n) const {
  // Count the KLD bins occupied by the selected particles (an open-addressing
  // set kept as a member: no allocation).
  std::fill(bin_table_.begin(), bin_table_.end(), 0);
  const size_t cap = bin_table_.size();
  int k = 0;
  for (int j = 0; j < n; ++j) {
    const int i = parents[j];
    if (i < 0) continue;
    const int64_t bx = static_cast<int64_t>(std::floor(p_.x[i] / options_.kld_bin_xy_m));
    const int64_t by = static_cast<int64_t>(std::floor(p_.y[i] / options_.kld_bin_xy_m));
    const int64_t bt = static_cast<int64_t>(std::floor((p_.theta[i] + M_PI) / options_.kld_bin_theta_rad));
    const uint64_t key =
        (static_cast<uint64_t>(bx & 0xFFFFF) << 40) | (static_cast<uint64_t>(by & 0xFFFFF) << 20) |
        static_cast<uint64_t>(bt & 0xFFFFF);
    const uint64_t tag = key + 1;  // 0 marks an empty slot
    size_t h = Mix(key) % cap;
    while (bin_table_[h] != 0 && bin_table_[h] != tag) h = (h + 1) % cap;
    if (bin_table_[h] == 0) {
      bin_table_[h] = tag;
      ++k;
    }
  }
  return KldBound(k, options_.kld_epsilon, options_.kld_z);
}

void ParticleFilter::Resample(double p_inject) {
  const int n = size();
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // Low-variance (systematic) selection of `count` parents (Thrun et al.,
  // Table 4.4) from the normalised weights.
  auto select = [&](int count) {
    parents_.resize(count);
    double total = 0.0;
    for (int i = 0; i < n; ++i) total += weights_[i];
    const double step = total / count;
    double r = u01(rng_) * step;
    double c = weights_[0];
    int i = 0;
    for (int m = 0; m < count; ++m) {
      const double target = r + m * step;
      while (target > c && i < n - 1) c += weights_[++i];
      parents_[m] = i;
    }
  };
  int count = n;
  if (options_.adaptive) {
    select(std::max(options_.max_particles, n));
    count = std::clamp(KldTarget(parents_, static_cast<int>(parents_.size())),
                       options_.min_particles, options_.max_particles);
  }
  select(count);
  if (p_inject > 0.0) {
    for (int m = 0; m < count; ++m) {
      if (u01(rng_) < p_inject) parents_[m] = -1;
    }
  }
  next_.Resize(count);
  for (int m = 0; m < count; ++m) {
    const int i = parents_[m];
    if (i >= 0) {
      next_.x[m] = p_.x[i];
      next_.y[m] = p_.y[i];
      next_.theta[m] = p_.theta[i];
    } else {
      const Pose2 q = RandomFreePose();
      next_.x[m] = q.x;
      next_.y[m] = q.y;
      next_.theta[m] = q.theta;
    }
    next_.log_w[m] = 0.0;
  }
  std::swap(p_, next_);
  weights_.assign(count, 1.0 / count);
  OnResample(parents_);
}

void ParticleFilter::ComputeEstimate() {
  const int n = size();
  const std::vector<double>& w = weights_;
  // Clusters: particles in 8-connected occupied bins of cluster_bin_m.
  bin_of_key_.clear();
  bin_parent_.clear();
  bin_weight_.clear();
  particle_bin_.resize(n);
  const double inv = 1.0 / options_.cluster_bin_m;
  // Bin (x, y) as one 64-bit key: x in the high 32 bits, y in the low ones
  // (shifted as unsigned: left-shifting a negative value is undefined).
  auto key_of = [](int64_t bx, int64_t by) {
    return static_cast<int64_t>((static_cast<uint64_t>(static_cast<uint32_t>(bx)) << 32) |
                                static_cast<uint32_t>(by));
  };
  for (int i = 0; i < n; ++i) {
    const int64_t bx = static_cast<int64_t>(std::floor(p_.x[i] * inv));
    const int64_t by = static_cast<int64_t>(std::floor(p_.y[i] * inv));
    auto [it, inserted] = bin_of_key_.emplace(key_of(bx, by), static_cast<int>(bin_parent_.size()));
    if (inserted) {
      bin_parent_.push_back(it->second);
      bin_weight_.push_back(0.0);
    }
    particle_bin_[i] = it->second;
    bin_weight_[it->second] += w[i];
  }
  std::function<int(int)> find = [&](int b) {
    while (bin_parent_[b] != b) b = bin_parent_[b] = bin_parent_[bin_parent_[b]];
    return b;
  };
  for (const auto& [key, b] : bin_of_key_) {
    const int64_t bx = static_cast<int32_t>(static_cast<uint64_t>(key) >> 32);
    const int64_t by = static_cast<int32_t>(static_cast<uint64_t>(key) & 0xFFFFFFFFu);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        if (dx == 0 && dy == 0) continue;
        const auto it = bin_of_key_.find(key_of(bx + dx, by + dy));
        if (it == bin_of_key_.end()) continue;
        const int ra = find(b), rb = find(it->second);
        if (ra != rb) bin_parent_[ra] = rb;
      }
    }
  }
  // Weight per cluster root; pick the heaviest.
  std::vector<double>& root_weight = log_lik_;  // scratch reuse
  root_weight.assign(bin_parent_.size(), 0.0);
  int clusters = 0;
  for (size_t b = 0; b < bin_parent_.size(); ++b) {
    const int r = find(static_cast<int>(b));
    if (root_weight[r] == 0.0) ++clusters;
    root_weight[r] += bin_weight_[b];
  }
  int best = 0;
  for (size_t b = 0; b < root_weight.size(); ++b) {
    if (root_weight[b] > root_weight[best]) best = static_cast<int>(b);
  }
  // Weighted mean (circular for theta) and covariance of that cluster.
  double sw = 0, mx = 0, my = 0, sc = 0, ss = 0;
  for (int i = 0; i < n; ++i) {
    if (find(particle_bin_[i]) != best) continue;
    sw += w[i];
    mx += w[i] * p_.x[i];
    my += w[i] * p_.y[i];
    sc += w[i] * std::cos(p_.theta[i]);
    ss += w[i] * std::sin(p_.theta[i]);
  }
  PoseEstimate e;
  if (sw > 0) {
    e.pose = {mx / sw, my / sw, std::atan2(ss, sc)};
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) {
      if (find(particle_bin_[i]) != best) continue;
      const Eigen::Vector3d d(p_.x[i] - e.pose.x, p_.y[i] - e.pose.y,
                              AngleDiff(p_.theta[i], e.pose.theta));
      cov += w[i] * d * d.transpose();
    }
    e.covariance = cov / sw;
  }
  e.cluster_weight = sw;
  e.clusters = clusters;
  const double xy_std = std::sqrt(std::max(e.covariance(0, 0), e.covariance(1, 1)));
  const double th_std = std::sqrt(e.covariance(2, 2));
  e.converged = sw >= options_.converged_weight && xy_std <= options_.converged_xy_std_m &&
                th_std <= options_.converged_theta_std_rad;
  estimate_ = e;
}

PoseEstimate ParticleFilter::Estimate() const {
  PoseEstimate e = estimate_;
  if (have_odom_) {
    // Carry the estimate forward by the odometry since the last update.
    e.pose = e.pose * (last_update_odom_.Inverse() * odom_);
  }
  return e;
}

}  // namespace doornav::localization
