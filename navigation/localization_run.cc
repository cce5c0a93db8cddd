#include "navigation/localization_run.h"

#include <cmath>
#include <memory>

#include "sim/simulator.h"

namespace doornav::navigation {

LocalizationRunResult RunLocalization(const Scenario& scenario, const OccupancyGrid& static_grid,
                                      const std::vector<Door>& doors,
                                      const LocalizationRunOptions& options, uint64_t seed) {
  localization::MclOptions mcl = options.mcl;
  mcl.max_particles = options.particles;
  mcl.min_particles = std::min(mcl.min_particles, options.particles);
  mcl.adaptive = !options.fixed;
  mcl.alpha = scenario.odometry_noise;
  std::unique_ptr<localization::ParticleFilter> filter;
  localization::DoorParticleFilter* door_filter = nullptr;
  const uint64_t filter_seed = seed ^ 0x9e3779b97f4a7c15ULL;
  if (options.method == LocalizationMethod::kDoors) {
    auto f = std::make_unique<localization::DoorParticleFilter>(
        static_grid, doors, mcl, options.doors, scenario.laser.max_range_m, filter_seed);
    door_filter = f.get();
    filter = std::move(f);
  } else {
    filter = std::make_unique<localization::ParticleFilter>(static_grid, mcl,
                                                            scenario.laser.max_range_m, filter_seed);
  }
  if (options.global) {
    filter->InitGlobal(options.particles);
  } else {
    std::mt19937_64 rng(seed + 17);
    std::normal_distribution<double> nd(0.0, 1.0);
    const Pose2 start = scenario.robot.start;
    const Pose2 guess(start.x + options.init_std_xy_m * nd(rng),
                      start.y + options.init_std_xy_m * nd(rng),
                      start.theta + options.init_std_theta_rad * nd(rng));
    filter->InitGaussian(guess, options.init_std_xy_m, options.init_std_theta_rad,
                         options.particles);
  }

  LocalizationRunResult result;
  double update_ms_sum = 0.0;
  double particles_sum = 0.0;
  Pose2 last_truth = scenario.robot.start;
  double driven = 0.0;
  // Door metrics: the filter's doors matched to the truth's by id.
  std::vector<bool> ever_observed(doors.size(), false);
  long state_total = 0, state_correct = 0;
  double sq_sum = 0.0;
  const sim::RunSummary summary = sim::RunScenario(
      scenario, static_grid, seed, [&](const LogRecord& r) {
        if (filter->Update(r.odom, r.scan, r.robot_T_laser, r.t_s)) {
          update_ms_sum += filter->last_update_ms();
          ++result.updates;
        }
        const localization::PoseEstimate e = filter->Estimate();
        LocalizationStep s;
        s.t_s = r.t_s;
        s.truth = r.truth->pose;
        s.estimate = e.pose;
        s.error_m = (e.pose.translation() - s.truth.translation()).norm();
        s.heading_error_rad = std::abs(AngleDiff(e.pose.theta, s.truth.theta));
        s.converged = e.converged;
        s.particles = filter->size();
        driven += (s.truth.translation() - last_truth.translation()).norm();
        last_truth = s.truth;
        s.distance_m = driven;
        particles_sum += s.particles;
        if (door_filter) {
          const auto& est = door_filter->door_estimates();
          for (size_t k = 0; k < doors.size(); ++k) {
            double truth = 0.0;
            bool known = false;
            for (const auto& [id, a] : r.truth->doors) {
              if (id == doors[k].id) {
                truth = a;
                known = true;
              }
            }
            if (!known) continue;
            if (est[k].observed_weight >= 0.5) {
              ever_observed[k] = true;
              const double e = est[k].angle_rad - truth;
              s.door_sq_error_sum += e * e;
              ++s.doors_observed;
            }
            if (ever_observed[k]) {
              ++state_total;
              state_correct += est[k].state == doors[k].Classify(truth);
            }
          }
          sq_sum += s.door_sq_error_sum;
          result.door_observations += s.doors_observed;
        }
        // Localized: converged within success_error_m of the truth, and
        // staying so to the end of the run (a wrong hypothesis that merely
        // crosses the truth does not count). time_to_converge is when that
        // last began.
        if (s.converged && s.error_m < options.success_error_m) {
          if (!result.localized) result.time_to_converge_s = s.t_s;
          result.localized = true;
        } else {
          result.localized = false;
          result.time_to_converge_s = -1.0;
        }
        result.steps.push_back(s);
      });
  result.collisions = summary.collisions;
  double sum = 0, sum_h = 0;
  for (const LocalizationStep& s : result.steps) {
    sum += s.error_m;
    sum_h += s.heading_error_rad;
    result.max_error_m = std::max(result.max_error_m, s.error_m);
  }
  const double n = std::max<size_t>(1, result.steps.size());
  result.mean_error_m = sum / n;
  result.mean_heading_error_rad = sum_h / n;
  result.final_error_m = result.steps.empty() ? 0.0 : result.steps.back().error_m;
  result.update_ms = result.updates ? update_ms_sum / result.updates : 0.0;
  result.particles_mean = particles_sum / n;
  if (door_filter) {
    result.door_angle_rmse_rad =
        result.door_observations ? std::sqrt(sq_sum / result.door_observations) : 0.0;
    result.door_state_accuracy = state_total ? double(state_correct) / state_total : 0.0;
    for (size_t k = 0; k < doors.size(); ++k) {
      result.door_ids.push_back(doors[k].id);
      result.final_door_angles.push_back(door_filter->door_estimates()[k].angle_rad);
    }
  }
  return result;
}

}  // namespace doornav::navigation
