#ifndef DOORNAV_NAVIGATION_LOCALIZATION_RUN_H_
#define DOORNAV_NAVIGATION_LOCALIZATION_RUN_H_

#include <string>
#include <vector>

#include "core/door.h"
#include "core/occupancy_grid.h"
#include "core/scenario.h"
#include "localization/door_filter.h"
#include "localization/particle_filter.h"

namespace doornav::navigation {

enum class LocalizationMethod { kMcl, kDoors };

struct LocalizationRunOptions {
  LocalizationMethod method = LocalizationMethod::kMcl;
  localization::MclOptions mcl;
  localization::DoorFilterOptions doors;
  int particles = 5000;  // initial count (and the maximum)
  bool fixed = false;    // no KLD adaptation
  bool global = false;   // start from a uniform particle set
  // Tracking starts from the true pose disturbed by this much (the particles
  // spread with the same std).
  double init_std_xy_m = 0.1;
  double init_std_theta_rad = 0.05;
  // Global localization: success once the estimate is within this of the
  // truth and converged (the issue: 0.3 m).
  double success_error_m = 0.3;
};

struct LocalizationStep {
  double t_s = 0.0;
  Pose2 truth;
  Pose2 estimate;
  double error_m = 0.0;
  double heading_error_rad = 0.0;
  bool converged = false;
  int particles = 0;
  double distance_m = 0.0;  // true distance driven so far
  // Door-aware filter only: squared angle error summed over the doors it
  // observed at this step, and how many.
  double door_sq_error_sum = 0.0;
  int doors_observed = 0;
};

struct LocalizationRunResult {
  std::vector<LocalizationStep> steps;
  double mean_error_m = 0.0;
  double max_error_m = 0.0;
  double mean_heading_error_rad = 0.0;
  double final_error_m = 0.0;
  // Converged and within success_error_m of the truth from some step to the
  // end of the run; time_to_converge_s is that step's time (-1: not localized).
  bool localized = false;
  double time_to_converge_s = -1;
  double update_ms = 0.0;          // mean filter update time
  int updates = 0;
  double particles_mean = 0.0;
  int collisions = 0;
  // Door-aware filter: RMS angle error over (step, door) pairs where the door
  // was observed (weight share of particles that matched it in the scan >=
  // 0.5); state accuracy over (step, door) pairs from the door's first
  // observation on.
  double door_angle_rmse_rad = 0.0;
  double door_state_accuracy = 0.0;
  int door_observations = 0;
  std::vector<std::string> door_ids;
  std::vector<double> final_door_angles;
};

// Drives a scenario in the simulator and feeds every laser step to the
// filter, which sees the static grid only (the doors' true angles never).
// Errors are measured against the simulator's truth at every step.
LocalizationRunResult RunLocalization(const Scenario& scenario, const OccupancyGrid& static_grid,
                                      const std::vector<Door>& doors,
                                      const LocalizationRunOptions& options, uint64_t seed);

}  // namespace doornav::navigation

#endif  // DOORNAV_NAVIGATION_LOCALIZATION_RUN_H_
