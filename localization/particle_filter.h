#ifndef DOORNAV_LOCALIZATION_PARTICLE_FILTER_H_
#define DOORNAV_LOCALIZATION_PARTICLE_FILTER_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <unordered_map>
#include <vector>

#include "core/laser_scan.h"
#include "core/occupancy_grid.h"
#include "core/pose2.h"
#include "localization/likelihood_field.h"
#include "localization/parallel.h"

namespace doornav::localization {

// Options of the Monte-Carlo localization baseline; the door-aware filter
// uses the same ones (the paper: "the parameter sets used in both approaches
// were the same, with the exception of parameters related to door state
// estimation"). Defaults follow ROS amcl where it has one.
struct MclOptions {
  int min_particles = 500;
  int max_particles = 10000;
  // KLD-sampling (Fox 2003): the particle count is chosen at each resampling
  // so that, with probability 1 - delta (z = quantile), the K-L divergence
  // between the sample and the true posterior stays below epsilon. Off: the
  // count stays fixed at its initial value.
  bool adaptive = true;
  double kld_epsilon = 0.01;   // amcl kld_err
  double kld_z = 2.326;        // upper 1 - delta quantile, delta = 0.01 (amcl kld_z 0.99)
  double kld_bin_xy_m = 0.5;
  double kld_bin_theta_rad = 10.0 * M_PI / 180.0;
  // Resample when the effective sample size falls below this fraction of N.
  double resample_ess_fraction = 0.5;
  // Update only after this much motion (amcl update_min_d / update_min_a).
  double update_min_d_m = 0.1;
  double update_min_a_rad = 0.1;
  // Odometry that claims more motion than this between two updates (a wheel
  // slip, an odometry reset, a driver glitch) is not taken as motion: the
  // filter re-bases on the new reading and keeps its particles. Odometry
  // that is not finite is dropped.
  double max_odom_step_m = 1.0;
  double max_odom_step_rad = 1.5;
  // Beams used per update, evenly spaced over the scan (amcl max_beams).
  int beams = 60;
  // Neighbouring beams are not independent (they see the same wall), so the
  // product of 60 beam likelihoods is overconfident: a single scan then wipes
  // out all but a few particles and KLD shrinks the set before the robot has
  // moved. The log-likelihood is scaled by this exponent (Thrun et al.,
  // Sec. 6.3.5: "the measurement model is made less confident"). 1 = the
  // plain product of Eq. (5).
  double likelihood_exponent = 1.0;
  // sample_motion_model_odometry noise, alpha1..alpha4 (see core/odometry_model.h).
  std::array<double, 4> alpha{0.05, 0.01, 0.05, 0.01};
  LikelihoodFieldOptions field;
  // Augmented MCL (Thrun et al., Table 8.3): inject random particles with
  // probability max(0, 1 - w_fast / w_slow). Off by default, as in amcl.
  bool augmented = false;
  double alpha_slow = 0.001;
  double alpha_fast = 0.1;
  // Converged: the heaviest cluster (particles in 8-connected 0.5 m bins)
  // holds this share of the weight and its spread is below these.
  double converged_weight = 0.8;
  double converged_xy_std_m = 0.3;
  double converged_theta_std_rad = 0.25;
  double cluster_bin_m = 0.5;
  int threads = 2;
};

// Where an update's time went (milliseconds), for benchmarks and /metrics.
// Milliseconds per step of the last full update. The door-aware filter's
// door state update counts as state_update_ms, except when the update
// resamples: then it runs on the particles drawn, inside resample_ms.
struct UpdateTimings {
  double motion_ms = 0, importance_ms = 0, state_update_ms = 0, estimate_ms = 0,
         resample_ms = 0;
};

struct PoseEstimate {
  Pose2 pose;                                           // map_T_robot
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // x, y, theta
  bool converged = false;
  double cluster_weight = 0.0;  // share of the weight in the chosen cluster
  int clusters = 0;
};

// Particles as struct-of-arrays (iris_lama's habit): x, y, theta and log
// weights in flat arrays, with a second buffer for resampling.
struct ParticleArrays {
  std::vector<double> x, y, theta, log_w;
  void Resize(size_t n) {
    x.resize(n);
    y.resize(n);
    theta.resize(n);
    log_w.resize(n);
  }
  size_t size() const { return x.size(); }
};

// Monte-Carlo localization on a static grid: odometry motion model, likelihood
// field, low-variance resampling on low ESS, KLD-adaptive particle count,
// optional augmented-MCL injection. The door-aware filter derives from it and
// adds per-particle door states through the protected hooks.
// Fox 2003, Eq. (15): the sample size for k occupied bins.
int KldBound(int k, double epsilon, double z);

class ParticleFilter {
 public:
  ParticleFilter(const OccupancyGrid& grid, const MclOptions& options, double range_max_m,
                 uint64_t seed);
  virtual ~ParticleFilter();

  // n particles around `pose` (Gaussian, per-axis std).
  void InitGaussian(const Pose2& pose, double std_xy_m, double std_theta_rad, int n);
  // n particles uniform over the free cells, headings uniform (global localization).
  void InitGlobal(int n);

  // Feeds one odometry reading and scan. The filter moves, weighs and
  // resamples only once the robot has moved update_min_d / update_min_a since
  // the last update (or at the first scan); returns whether it did.
  bool Update(const Pose2& odom, const LaserScan& scan, const Pose2& robot_T_laser, double t_s);

  // The estimate of the last update, carried forward by the odometry since.
  PoseEstimate Estimate() const;
  const ParticleArrays& particles() const { return p_; }
  // Normalised weights of the particles (sum 1): uniform after an
  // initialisation or a resampling, the posterior's after a weighting.
  const std::vector<double>& weights() const { return weights_; }
  int size() const { return static_cast<int>(p_.size()); }
  int updates() const { return updates_; }
  // Odometry readings dropped (not finite) or not taken as motion (a jump).
  int rejected_odometry() const { return rejected_odometry_; }
  double last_update_ms() const { return last_update_ms_; }
  const UpdateTimings& last_timings() const { return timings_; }
  const MclOptions& options() const { return options_; }
  const LikelihoodField& field() const { return field_; }
  const OccupancyGrid& grid() const { return grid_; }

 protected:
  // The number of doors per particle the derived filter keeps (0 here).
  virtual void OnInit(int /*n*/) {}
  // Called after the motion step with the time since the last update.
  virtual void OnPredict(double /*dt_s*/) {}
  // Called with the update's beams selected (beam_points()), before the
  // importance loop: e.g. to plan which beams need more than the static map.
  virtual void OnBeamsSelected() {}
  // Adds log p(z | x_i) for particles [begin, end) to log_w. The default is
  // the likelihood field over the selected beams (robot-frame endpoints).
  virtual void AccumulateLogLikelihood(int begin, int end, double* log_lik) const;
  // Called once weights are in (before resampling) with the scan.
  virtual void OnWeighted(const LaserScan& /*scan*/, const Pose2& /*robot_T_laser*/) {}
  // A scan that arrives before the robot has moved enough for a full update
  // (the pose filter waits, as amcl does); the derived filter may still use
  // it, e.g. to follow doors that move while the robot stands.
  virtual void OnStationaryScan(const LaserScan& /*scan*/, const Pose2& /*robot_T_laser*/,
                                double /*dt_s*/) {}
  // Resampling picked parents[i] for new particle i (-1: a fresh random one).
  virtual void OnResample(const std::vector<int>& /*parents*/) {}
  // The update is complete (after resampling, if it resampled).
  virtual void OnUpdated() {}

  // Robot-frame endpoints of the beams selected for this update.
  const std::vector<Vec2>& beam_points() const { return beam_points_; }
  const std::vector<int>& beam_indices() const { return beam_indices_; }
  ThreadPool& pool() { return *pool_; }
  // Low-variance resampling of the current weights (KLD-sized when adaptive);
  // parents with probability p_inject replaced by random particles.
  void Resample(double p_inject);
  // Recomputes the normalised weights from p_.log_w (after a derived class
  // or a test has set them).
  void RefreshWeights();
  ParticleArrays p_;

 private:
  int KldTarget(const std::vector<int>& parents, int n) const;
  void ComputeEstimate();
  Pose2 RandomFreePose();

  const OccupancyGrid& grid_;
  MclOptions options_;
  LikelihoodField field_;
  std::unique_ptr<ThreadPool> pool_;
  std::mt19937_64 rng_;
  std::vector<int> free_cells_;

  ParticleArrays next_;
  std::vector<double> weights_, log_lik_;
  std::vector<int> parents_;
  std::vector<Vec2> beam_points_;
  std::vector<int> beam_indices_;
  mutable std::vector<uint64_t> bin_table_;

  // Cluster scratch, kept between updates so they stop allocating.
  std::unordered_map<int64_t, int> bin_of_key_;
  std::vector<int> bin_parent_, particle_bin_;
  std::vector<double> bin_weight_;

  bool have_odom_ = false;
  Pose2 last_update_odom_;
  Pose2 odom_;
  double last_update_t_ = 0.0;
  double last_stationary_t_ = 0.0;
  PoseEstimate estimate_;
  double log_w_slow_ = 0.0, log_w_fast_ = 0.0;
  bool have_avg_ = false;
  int updates_ = 0;
  int rejected_odometry_ = 0;
  double last_update_ms_ = 0.0;
  UpdateTimings timings_;
};

}  // namespace doornav::localization

#endif  // DOORNAV_LOCALIZATION_PARTICLE_FILTER_H_
