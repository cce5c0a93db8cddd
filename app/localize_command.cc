// `doornav localize`: runs a scenario through the simulator and a filter.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <string>

#include "app/command.h"
#include "core/door_map_io.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "navigation/localization_run.h"

namespace doornav::app {
namespace {

struct LocalizeArgs {
  std::string scenario;
  std::string method = "mcl";
  std::string door_map;
  std::string json;
  std::string trace;
  int particles = 5000;
  int min_particles = 500;
  bool fixed = false;
  bool global = false;
  bool augmented = false;
  int runs = 1;
  int64_t seed = -1;
  int beams = 60;
  int threads = 2;
  double sigma_hit_m = 0.1;
  double update_min_d_m = 0.1;
  double exponent = 1.0;
};

int RunLocalize(const LocalizeArgs& args) {
  const Scenario scenario = LoadScenario(args.scenario);
  // The filter's map: the scenario's static grid (door leaves are never in
  // it), or a mapped *.doors.json.
  OccupancyGrid grid;
  std::vector<Door> doors = scenario.DoorGeometry();
  if (!args.door_map.empty()) {
    DoorMap dm = LoadDoorMap(args.door_map);
    grid = std::move(dm.grid);
    doors = std::move(dm.doors);
  } else {
    grid = LoadRosMap(scenario.map_file).grid;
  }
  const OccupancyGrid sim_grid = LoadRosMap(scenario.map_file).grid;

  navigation::LocalizationRunOptions options;
  options.method = args.method == "doors" ? navigation::LocalizationMethod::kDoors
                                          : navigation::LocalizationMethod::kMcl;
  options.particles = args.particles;
  options.mcl.min_particles = args.min_particles;
  options.fixed = args.fixed;
  options.global = args.global;
  options.mcl.beams = args.beams;
  options.mcl.threads = args.threads;
  options.mcl.field.sigma_hit_m = args.sigma_hit_m;
  options.mcl.update_min_d_m = args.update_min_d_m;
  options.mcl.likelihood_exponent = args.exponent;
  options.mcl.augmented = args.augmented;
  const uint64_t base_seed = args.seed >= 0 ? static_cast<uint64_t>(args.seed) : scenario.seed;

  nlohmann::json rows = nlohmann::json::array();
  std::string trace = "run,t_s,distance_m,true_x,true_y,true_theta,est_x,est_y,est_theta,error_m,heading_error_rad,converged,particles\n";
  double sum_mean = 0, max_err = 0, sum_heading = 0, sum_update = 0, sum_particles = 0;
  double sum_ttc = 0, sum_rmse = 0, sum_state = 0;
  int successes = 0;
  for (int run = 0; run < args.runs; ++run) {
    const uint64_t seed = base_seed + 1000003ULL * run;
    const navigation::LocalizationRunResult r =
        navigation::RunLocalization(scenario, grid, doors, options, seed);
    for (const navigation::LocalizationStep& s : r.steps) {
      char line[320];
      std::snprintf(line, sizeof(line), "%d,%.2f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d\n",
                    run, s.t_s, s.distance_m, s.truth.x, s.truth.y, s.truth.theta, s.estimate.x,
                    s.estimate.y, s.estimate.theta, s.error_m, s.heading_error_rad,
                    s.converged ? 1 : 0, s.particles);
      trace += line;
    }
    sum_mean += r.mean_error_m;
    max_err = std::max(max_err, r.max_error_m);
    sum_heading += r.mean_heading_error_rad;
    sum_update += r.update_ms;
    sum_particles += r.particles_mean;
    sum_rmse += r.door_angle_rmse_rad;
    sum_state += r.door_state_accuracy;
    if (r.localized) {
      ++successes;
      sum_ttc += r.time_to_converge_s;
    }
    rows.push_back({{"run", run},
                    {"seed", seed},
                    {"mean_error_m", r.mean_error_m},
                    {"max_error_m", r.max_error_m},
                    {"final_error_m", r.final_error_m},
                    {"mean_heading_error_rad", r.mean_heading_error_rad},
                    {"localized", r.localized},
                    {"time_to_converge_s", r.time_to_converge_s},
                    {"update_ms", r.update_ms},
                    {"updates", r.updates},
                    {"particles_mean", r.particles_mean}});
    if (options.method == navigation::LocalizationMethod::kDoors) {
      rows.back()["door_angle_rmse_rad"] = r.door_angle_rmse_rad;
      rows.back()["door_state_accuracy"] = r.door_state_accuracy;
      nlohmann::json final_doors = nlohmann::json::object();
      for (size_t k = 0; k < r.door_ids.size(); ++k) final_doors[r.door_ids[k]] = r.final_door_angles[k];
      rows.back()["final_door_angles"] = final_doors;
    }
    spdlog::info("run {}/{}: mean error {:.3f} m, max {:.3f} m, update {:.2f} ms{}", run + 1,
                 args.runs, r.mean_error_m, r.max_error_m, r.update_ms,
                 args.global ? (r.localized ? ", localized" : ", NOT localized") : "");
  }
  const double n = args.runs;
  nlohmann::json report = {{"scenario", args.scenario},
                           {"method", args.method},
                           {"particles", args.particles},
                           {"min_particles", std::min(args.min_particles, args.particles)},
                           {"fixed", args.fixed},
                           {"global", args.global},
                           {"augmented", args.augmented},
                           {"sigma_hit_m", args.sigma_hit_m},
                           {"runs", args.runs},
                           {"mean_error_m", sum_mean / n},
                           {"max_error_m", max_err},
                           {"mean_heading_error_rad", sum_heading / n},
                           {"update_ms", sum_update / n},
                           {"particles_mean", sum_particles / n},
                           {"per_run", rows}};
  if (options.method == navigation::LocalizationMethod::kDoors) {
    report["door_angle_rmse_rad"] = sum_rmse / n;
    report["door_state_accuracy"] = sum_state / n;
  }
  if (args.global) {
    report["success_rate"] = successes / n;
    report["time_to_converge_s"] = successes ? sum_ttc / successes : -1.0;
  }
  std::printf("%s %s: %d runs, mean error %.3f m, max %.3f m, heading %.3f rad, update %.2f ms, "
              "%.0f particles",
              args.scenario.c_str(), args.method.c_str(), args.runs, sum_mean / n, max_err,
              sum_heading / n, sum_update / n, sum_particles / n);
  if (args.global) std::printf(", success rate %.2f", successes / n);
  if (options.method == navigation::LocalizationMethod::kDoors) {
    std::printf(", door angle RMSE %.3f rad, door states %.1f %% right", sum_rmse / n,
                100.0 * sum_state / n);
  }
  std::printf("\n");
  WriteJsonReport(args.json, report);
  if (!args.trace.empty()) WriteFileAtomic(args.trace, trace);
  return 0;
}

}  // namespace

void AddLocalizeCommand(CLI::App* app, Runner* run) {
  auto args = std::make_shared<LocalizeArgs>();
  CLI::App* sub = app->add_subcommand(
      "localize", "Run a scenario through the simulator and MCL (static map, doors removed) or "
                  "the door-aware filter; report errors against the truth");
  sub->add_option("scenario", args->scenario, "Scenario JSON")->required();
  sub->add_option("--method", args->method, "mcl or doors")
      ->check(CLI::IsMember({"mcl", "doors"}));
  sub->add_option("--particles", args->particles, "Initial and maximum particle count")
      ->check(CLI::Range(10, 1000000));
  sub->add_option("--min-particles", args->min_particles,
                  "Floor of the KLD-adapted particle count (default 500; at most --particles)")
      ->check(CLI::Range(1, 1000000));
  sub->add_flag("--fixed", args->fixed, "Keep the particle count fixed (no KLD adaptation)");
  sub->add_flag("--global", args->global, "Start from a uniform particle set (global localization)");
  sub->add_flag("--augmented", args->augmented,
                "Augmented MCL: inject uniform particles when the scan likelihood drops below its "
                "long-term average (recovery from a wrong hypothesis)");
  sub->add_option("--runs", args->runs, "Runs with different seeds")->check(CLI::Range(1, 10000));
  sub->add_option("--map", args->door_map, "Use this *.doors.json instead of the scenario's map");
  sub->add_option("--seed", args->seed, "Base seed (default: the scenario's)");
  sub->add_option("--beams", args->beams, "Beams per update")->check(CLI::Range(1, 10000));
  sub->add_option("--threads", args->threads, "Threads for the particle loops")
      ->check(CLI::Range(1, 64));
  sub->add_option("--sigma-hit", args->sigma_hit_m, "End-point model sigma_hit (m)")
      ->check(CLI::Range(0.001, 10.0));
  sub->add_option("--likelihood-exponent", args->exponent,
                  "Scale of the scan log-likelihood (beam correlation)")
      ->check(CLI::Range(0.001, 1.0));
  sub->add_option("--update-min-d", args->update_min_d_m, "Update after this much motion (m)")
      ->check(CLI::Range(0.0, 10.0));
  sub->add_option("--json", args->json, "Write a JSON report here");
  sub->add_option("--trace", args->trace, "Write every step (truth, estimate, error) as CSV here");
  sub->callback([run, args] { *run = [args] { return RunLocalize(*args); }; });
}

}  // namespace doornav::app
