// `doornav experiment tracking|global|mapping|navigation --out DIR`: the
// paper's Sec. V, rerun in the simulator: raw CSV, plots (gnuplot), report.md.

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/command.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/json_io.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "mapping/door_mapper.h"
#include "mapping/evaluation.h"
#include "navigation/localization_run.h"
#include "navigation/session.h"
#include "sim/render.h"
#include "sim/simulator.h"

namespace doornav::app {
namespace {

namespace fs = std::filesystem;


// A terminal progress bar on stderr; silent when stderr is not a terminal.
class Progress {
 public:
  Progress(int total, std::string what) : total_(total), what_(std::move(what)), tty_(isatty(2)) {
    Draw();
  }
  void Tick() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    Draw();
  }

 private:
  void Draw() {
    if (!tty_) return;
    const int width = 30;
    const int filled = total_ ? done_ * width / total_ : width;
    std::fprintf(stderr, "\r%s [%s%s] %d/%d", what_.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done_, total_);
    if (done_ == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
  int total_, done_ = 0;
  std::string what_;
  bool tty_;
  std::mutex mutex_;
};

// Runs job(i) for i in [0, n) on `workers` threads.
template <typename Job>
void ParallelJobs(int n, int workers, const Job& job) {
  std::atomic<int> next{0};
  std::vector<std::thread> threads;
  for (int w = 0; w < std::max(1, workers); ++w) {
    threads.emplace_back([&] {
      for (int i = next++; i < n; i = next++) job(i);
    });
  }
  for (std::thread& t : threads) t.join();
}

void WriteText(const fs::path& p, const std::string& text) { WriteFileAtomic(p.string(), text); }

// Runs a gnuplot script in DIR; false (and a warning) if gnuplot is missing.
bool Gnuplot(const fs::path& dir, const std::string& name, const std::string& script) {
  const fs::path gp = dir / (name + ".gp");
  WriteText(gp, script);
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot '" + gp.filename().string() + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    spdlog::warn("gnuplot failed or is missing: {} not drawn (script kept: {})", name, gp.string());
    return false;
  }
  // The plot is drawn; its script (rewritten on every run) is not kept.
  fs::remove(gp);
  return true;
}

struct ExperimentArgs {
  std::string kind;
  std::string out;
  int runs = 10;
  bool quick = false;
  // Global localization: both filters with augmented MCL's recovery (random
  // particles when the scan likelihood falls below its long-term average).
  bool no_recovery = false;
  // Global localization: the end-point model's sigma_hit for both filters.
  // amcl's default, 0.2 m, is twice the one the filters track with (0.1 m):
  // the wider model widens the basin around the truth that a uniform set of
  // particles must land in.
  double global_sigma_hit_m = 0.2;
  // Global localization: the floor of both filters' KLD-adapted particle
  // count (tracking uses 500). With 500, a cloud that has shrunk onto one
  // wrong hypothesis after a few scans has too few particles to escape it.
  int global_min_particles = 1000;
  std::string json;
  int workers = 0;
};

int Workers(const ExperimentArgs& a) {
  return a.workers > 0 ? a.workers : std::max(1u, std::thread::hardware_concurrency());
}

// ------------------------------------------------------------------ tracking
nlohmann::json Tracking(const ExperimentArgs& args, const fs::path& dir, std::string* md) {
  const std::vector<std::string> configs = {"closed", "open", "partial"};
  const std::vector<std::string> methods = {"mcl", "doors"};
  const int runs = args.quick ? 2 : args.runs;
  struct Job {
    int config, method, run;
    navigation::LocalizationRunResult result;
  };
  std::vector<Job> jobs;
  for (int c = 0; c < 3; ++c) {
    for (int m = 0; m < 2; ++m) {
      for (int r = 0; r < runs; ++r) jobs.push_back({c, m, r, {}});
    }
  }
  std::vector<Scenario> scenarios;
  std::vector<OccupancyGrid> grids;
  for (const std::string& c : configs) {
    scenarios.push_back(LoadScenario(Shipped("maps/corridor-" + c + ".scenario.json")));
    grids.push_back(LoadRosMap(scenarios.back().map_file).grid);
  }
  Progress progress(static_cast<int>(jobs.size()), "tracking");
  ParallelJobs(static_cast<int>(jobs.size()), Workers(args), [&](int i) {
    Job& j = jobs[i];
    navigation::LocalizationRunOptions o;
    o.method = j.method == 0 ? navigation::LocalizationMethod::kMcl : navigation::LocalizationMethod::kDoors;
    o.particles = args.quick ? 2000 : 5000;
    o.mcl.threads = 1;  // the runs are spread over the cores instead
    const Scenario& s = scenarios[j.config];
    j.result = navigation::RunLocalization(s, grids[j.config], s.DoorGeometry(), o,
                                           s.seed + 1000003ULL * j.run);
    progress.Tick();
  });

  std::string runs_csv = "config,method,run,mean_error_m,max_error_m,mean_heading_error_rad,update_ms,door_angle_rmse_rad\n";
  nlohmann::json summary = nlohmann::json::object();
  *md += "## Tracking (paper Figs. 5-7)\n\nLocalization error along the corridor, " + std::to_string(runs) +
         " runs per method and door configuration (" + std::to_string(args.quick ? 2000 : 5000) +
         " particles at most, KLD-adaptive, 60 beams).\n\n"
         "| doors | MCL mean | MCL max | doors mean | doors max | door angle RMSE | paper |\n|---|---|---|---|---|---|---|\n";
  const char* paper[] = {"doors ≈ 0.05 m; MCL 0.05–0.22 m", "doors better than MCL", "doors better than MCL"};
  for (int c = 0; c < 3; ++c) {
    // Error against distance driven: 0.5 m bins, averaged over runs.
    const double bin = 0.5;
    std::map<int, std::array<std::pair<double, int>, 2>> bins;
    double mean[2] = {0, 0}, max[2] = {0, 0}, rmse = 0;
    for (const Job& j : jobs) {
      if (j.config != c) continue;
      const auto& r = j.result;
      char line[256];
      std::snprintf(line, sizeof(line), "%s,%s,%d,%.4f,%.4f,%.4f,%.3f,%.4f\n", configs[c].c_str(),
                    methods[j.method].c_str(), j.run, r.mean_error_m, r.max_error_m,
                    r.mean_heading_error_rad, r.update_ms, r.door_angle_rmse_rad);
      runs_csv += line;
      mean[j.method] += r.mean_error_m / runs;
      max[j.method] = std::max(max[j.method], r.max_error_m);
      if (j.method == 1) rmse += r.door_angle_rmse_rad / runs;
      for (const auto& st : r.steps) {
        auto& b = bins[static_cast<int>(st.distance_m / bin)][j.method];
        b.first += st.error_m;
        ++b.second;
      }
    }
    std::string csv = "distance_m,mcl_error_m,doors_error_m\n";
    for (const auto& [k, b] : bins) {
      char line[128];
      std::snprintf(line, sizeof(line), "%.2f,%.4f,%.4f\n", (k + 0.5) * bin,
                    b[0].second ? b[0].first / b[0].second : NAN, b[1].second ? b[1].first / b[1].second : NAN);
      csv += line;
    }
    const std::string name = "tracking_" + configs[c];
    WriteText(dir / (name + ".csv"), csv);
    Gnuplot(dir, name,
            "set terminal pngcairo size 900,450 font 'sans,11'\nset output '" + name + ".png'\n"
            "set datafile separator ','\nset key top right\nset grid\n"
            "set title 'Localization error along the corridor, doors " + configs[c] + "'\n"
            "set xlabel 'distance driven (m)'\nset ylabel 'position error (m)'\nset yrange [0:*]\n"
            "plot '" + name + ".csv' using 1:2 skip 1 with lines lw 2 lc rgb '#d03a3a' title 'MCL (doors removed from the map)', \\\n"
            "     '' using 1:3 skip 1 with lines lw 2 dt 2 lc rgb '#2563eb' title 'door-aware RBPF'\n");
    char row[256];
    std::snprintf(row, sizeof(row), "| %s | %.3f m | %.3f m | %.3f m | %.3f m | %.3f rad | %s |\n",
                  configs[c].c_str(), mean[0], max[0], mean[1], max[1], rmse, paper[c]);
    *md += row;
    summary[configs[c]] = {{"mcl_mean_error_m", mean[0]}, {"mcl_max_error_m", max[0]},
                           {"doors_mean_error_m", mean[1]}, {"doors_max_error_m", max[1]},
                           {"door_angle_rmse_rad", rmse}};
  }
  WriteText(dir / "tracking_runs.csv", runs_csv);
  *md += "\n![closed](tracking_closed.png)\n![open](tracking_open.png)\n![partial](tracking_partial.png)\n\n";
  return summary;
}

// -------------------------------------------------------------------- global
nlohmann::json Global(const ExperimentArgs& args, const fs::path& dir, std::string* md) {
  const std::vector<int> counts = args.quick ? std::vector<int>{1000, 5000}
                                             : std::vector<int>{1000, 2000, 5000, 10000, 20000, 50000};
  const std::vector<std::string> configs = {"closed", "partial"};
  const int runs = args.quick ? 2 : args.runs;
  struct Job {
    int config, method, count, run;
    navigation::LocalizationRunResult result;
  };
  std::vector<Job> jobs;
  for (int c = 0; c < 2; ++c) {
    for (int m = 0; m < 2; ++m) {
      for (int n : counts) {
        for (int r = 0; r < runs; ++r) jobs.push_back({c, m, n, r, {}});
      }
    }
  }
  // Largest first: they take longest, and finishing them early keeps both
  // cores busy to the end.
  std::sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.count > b.count; });
  std::vector<Scenario> scenarios;
  std::vector<OccupancyGrid> grids;
  for (const std::string& c : configs) {
    scenarios.push_back(LoadScenario(Shipped("maps/corridor-" + c + ".scenario.json")));
    grids.push_back(LoadRosMap(scenarios.back().map_file).grid);
  }
  Progress progress(static_cast<int>(jobs.size()), "global");
  ParallelJobs(static_cast<int>(jobs.size()), Workers(args), [&](int i) {
    Job& j = jobs[i];
    navigation::LocalizationRunOptions o;
    o.method = j.method == 0 ? navigation::LocalizationMethod::kMcl : navigation::LocalizationMethod::kDoors;
    o.particles = j.count;
    o.global = true;
    o.mcl.threads = 1;
    o.mcl.augmented = !args.no_recovery;
    o.mcl.field.sigma_hit_m = args.global_sigma_hit_m;
    o.mcl.min_particles = args.global_min_particles;
    const Scenario& s = scenarios[j.config];
    j.result = navigation::RunLocalization(s, grids[j.config], s.DoorGeometry(), o,
                                           s.seed + 7919ULL * j.run + j.count);
    progress.Tick();
  });
  std::string runs_csv = "config,method,particles,run,localized,time_to_converge_s,final_error_m,update_ms\n";
  nlohmann::json summary = nlohmann::json::object();
  *md += "## Global localization (paper Figs. 8-9)\n\nSuccess rate over " + std::to_string(runs) +
         " runs per initial particle count (localized = converged within 0.3 m of the truth from "
         "some step to the end of the run).\n\n| doors | particles | MCL | doors | paper |\n|---|---|---|---|---|\n";
  for (int c = 0; c < 2; ++c) {
    std::string csv = "particles,mcl_success,doors_success\n";
    for (int n : counts) {
      int localized[2] = {0, 0};
      for (const Job& j : jobs) {
        if (j.config != c || j.count != n) continue;
        localized[j.method] += j.result.localized ? 1 : 0;
        char line[200];
        std::snprintf(line, sizeof(line), "%s,%s,%d,%d,%d,%.1f,%.3f,%.3f\n", configs[c].c_str(),
                      j.method ? "doors" : "mcl", n, j.run, j.result.localized ? 1 : 0,
                      j.result.time_to_converge_s, j.result.final_error_m, j.result.update_ms);
        runs_csv += line;
      }
      // Counted, then divided: a sum of 1 / runs steps is not exactly k / runs.
      const double rate[2] = {static_cast<double>(localized[0]) / runs,
                              static_cast<double>(localized[1]) / runs};
      csv += std::to_string(n) + "," + std::to_string(rate[0]) + "," + std::to_string(rate[1]) + "\n";
      std::string paper = "";
      if (c == 0 && n == 10000) paper = "MCL 80 %, doors 100 %";
      if (c == 0 && n == 50000) paper = "MCL 100 %";
      if (c == 1 && n == 5000) paper = "doors robust";
      if (c == 1 && n == 50000) paper = "MCL needs more";
      char row[160];
      std::snprintf(row, sizeof(row), "| %s | %d | %.0f %% | %.0f %% | %s |\n", configs[c].c_str(), n,
                    100 * rate[0], 100 * rate[1], paper.c_str());
      *md += row;
      summary[configs[c]][std::to_string(n)] = {{"mcl_success_rate", rate[0]}, {"doors_success_rate", rate[1]}};
    }
    const std::string name = "global_" + configs[c];
    WriteText(dir / (name + ".csv"), csv);
    Gnuplot(dir, name,
            "set terminal pngcairo size 800,420 font 'sans,11'\nset output '" + name + ".png'\n"
            "set datafile separator ','\nset style data histograms\nset style histogram clustered gap 1\n"
            "set style fill solid 0.85 border -1\nset boxwidth 0.9\nset yrange [0:105]\nset grid ytics\n"
            "set key top left\nset title 'Global localization, doors " + configs[c] + "'\n"
            "set xlabel 'initial particles'\nset ylabel 'successful runs (%)'\n"
            "plot '" + name + ".csv' using ($2*100):xtic(1) skip 1 lc rgb '#d03a3a' title 'MCL', \\\n"
            "     '' using ($3*100) skip 1 lc rgb '#2563eb' title 'door-aware RBPF'\n");
  }
  WriteText(dir / "global_runs.csv", runs_csv);
  *md += "\n![closed](global_closed.png)\n![partial](global_partial.png)\n\n";
  *md += args.no_recovery
             ? "Both filters without recovery (`--no-recovery`): KLD-sampling MCL as amcl without "
               "`recovery_alpha_*`.\n\n"
             : "Both filters with the same augmented-MCL recovery (alpha_slow 0.001, alpha_fast 0.1: "
               "uniform particles are injected while the scan likelihood is below its long-term "
               "average); `--no-recovery` runs them without.\n\n";
  *md += fmt::format("End-point model sigma_hit {:.2f} m for both filters (`--sigma-hit`; tracking "
                     "uses 0.1 m). The particle count starts at the given number and is KLD-adapted "
                     "(as in the paper) down to {} at least (`--min-particles`; tracking uses 500).\n\n",
                     args.global_sigma_hit_m, args.global_min_particles);
  // The verdict, from the figures: the paper's claim is that the door-aware
  // filter localizes robustly with partly open doors at 5,000 particles where
  // MCL needs far more.
  if (summary.contains("partial") && summary["partial"].contains("5000")) {
    const double d = summary["partial"]["5000"]["doors_success_rate"];
    const double m = summary["partial"]["5000"]["mcl_success_rate"];
    char line[320];
    std::snprintf(line, sizeof(line),
                  "Partly open doors at 5,000 particles: door-aware %.0f %%, MCL %.0f %% (%s).\n\n",
                  100 * d, 100 * m,
                  runs < 10                ? "too few runs for a verdict"
                  : d >= 0.9 && d >= m + 0.1 ? "as the paper: the door-aware filter is robust where MCL is not"
                  : d >= m + 0.1           ? "door-aware ahead, but below the paper's robustness (90 %)"
                                           : "the filters are level here, unlike the paper");
    *md += line;
  }
  return summary;
}

// ---------------------------------------------------------------- navigation
nlohmann::json Navigation(const ExperimentArgs& /*args*/, const fs::path& dir, std::string* md) {
  const Scenario s = LoadScenario(Shipped("maps/room-two-doors.scenario.json"));
  const RosMap map = LoadRosMap(s.map_file);
  nlohmann::json summary;
  sim::SceneDrawing scene = sim::ScenarioScene(s);
  scene.route.clear();
  *md += "## Navigation (paper Fig. 11)\n\nroom-two-doors: goal 2 via subgoal 1 in the room; the left "
         "door open, the right closed.\n\n| run | reached | time | driven | replans | collisions |\n|---|---|---|---|---|---|\n";
  std::string csv = "mode,t_index,x,y\n";
  Progress progress(2, "navigation");
  for (int mode = 0; mode < 2; ++mode) {
    navigation::SessionOptions o;
    o.ignore_doors = mode == 1;
    navigation::Session session(s, map.grid, o, s.seed);
    session.SetGoal(s.goals.back(), {s.goals.begin(), s.goals.end() - 1});
    while (session.goal_status() == navigation::GoalStatus::kWarmup ||
           session.goal_status() == navigation::GoalStatus::kDriving) {
      session.Step();
    }
    const bool reached = session.goal_status() == navigation::GoalStatus::kReached;
    sim::SceneDrawing::Polyline pl;
    pl.bgr = mode == 0 ? std::array<int, 3>{200, 90, 20} : std::array<int, 3>{40, 40, 210};
    pl.width_px = 3.0;
    for (size_t i = 0; i < session.trajectory().size(); ++i) {
      const Pose2& p = session.trajectory()[i];
      pl.points.push_back(p.translation());
      if (i % 5 == 0) csv += std::string(mode ? "ignore_doors" : "doors") + "," + std::to_string(i) + "," +
                             std::to_string(p.x) + "," + std::to_string(p.y) + "\n";
    }
    scene.polylines.push_back(pl);
    const std::string name = mode ? "ignoring door states (red)" : "with door states (blue)";
    char row[200];
    std::snprintf(row, sizeof(row), "| %s | %s | %.1f s | %.1f m | %d | %d |\n", name.c_str(),
                  reached ? "yes" : "no", session.time(), session.driven_m(), session.replans(),
                  session.collisions());
    *md += row;
    summary[mode ? "ignore_doors" : "doors"] = {{"reached", reached}, {"time_s", session.time()},
                                                {"path_length_m", session.driven_m()},
                                                {"replans", session.replans()},
                                                {"collisions", session.collisions()}};
    progress.Tick();
  }
  WriteText(dir / "navigation_trajectories.csv", csv);
  WriteFileAtomic((dir / "navigation.png").string(), sim::RenderPng(map.grid, scene));
  *md += "\n![trajectories](navigation.png)\n\n";
  return summary;
}

// ------------------------------------------------------------------- mapping
nlohmann::json Mapping(const ExperimentArgs& /*args*/, const fs::path& dir, std::string* md) {
  nlohmann::json summary;
  *md += "## Mapping (paper Sec. V-A)\n\nBack and forth, doors changed between the passes, two "
         "people walking; corridor-mapping and a second world with other door positions "
         "(office-mapping). Matching: hinge within 0.15 m.\n\n"
         "| world | pose noise | detectable | matched | missed | false | hinge err | length err | spurious occupied |\n"
         "|---|---|---|---|---|---|---|---|---|\n";
  std::string csv = "world,noise_xy_m,noise_theta_rad,detectable,matched,missed,false_doors,hinge_error_m,length_error_m,spurious\n";
  int all_missed = 0, all_false = 0;
  double worst_clean = 0.0, worst_noisy = 0.0;
  // The table's errors are means over the matched doors: the worst door too.
  double worst_hinge = 0.0, worst_length = 0.0;
  std::string worst_hinge_door, worst_length_door;
  for (const std::string world : {"corridor-mapping", "office-mapping"}) {
  const Scenario s = LoadScenario(Shipped("maps/" + world + ".scenario.json"));
  const RosMap truth = LoadRosMap(s.map_file);
  std::vector<LogRecord> log;
  sim::RunScenario(s, truth.grid, s.seed, [&](const LogRecord& r) { log.push_back(r); });
  for (int noisy = 0; noisy < 2; ++noisy) {
    mapping::MapperOptions o;
    if (noisy) {
      o.pose_noise_xy_m = 0.02;
      o.pose_noise_theta_rad = 0.0087;
    }
    mapping::DoorMapper m(truth.grid.MinCorner(), truth.grid.MaxCorner(), o);
    m.MapAll(log);
    const DoorMap dm = m.Finish();
    const mapping::MappingEvaluation ev = mapping::Evaluate(dm, s, truth.grid, log, o.min_angle_diff_rad);
    const int detectable = ev.detectable_doors, matched = ev.matched, false_doors = ev.false_doors;
    const int missed = ev.missed;
    all_missed += missed;
    all_false += false_doors;
    (noisy ? worst_noisy : worst_clean) = std::max(noisy ? worst_noisy : worst_clean, ev.spurious_occupied_fraction);
    const double hinge = ev.hinge_error_m, length = ev.length_error_m;
    const double frac = ev.spurious_occupied_fraction;
    for (const mapping::DoorRow& d : ev.doors) {
      if (d.found.empty()) continue;
      const std::string where = world + " " + d.id + (noisy ? " with pose noise" : "");
      if (d.hinge_error_m > worst_hinge) {
        worst_hinge = d.hinge_error_m;
        worst_hinge_door = where;
      }
      if (d.length_error_m > worst_length) {
        worst_length = d.length_error_m;
        worst_length_door = where;
      }
    }
    char row[256];
    std::snprintf(row, sizeof(row), "| %s | %s | %d | %d | %d | %d | %.3f m | %.3f m | %.1f %% |\n",
                  world.c_str(), noisy ? "2 cm, 0.5°" : "none", detectable, matched, missed, false_doors,
                  hinge, length, 100 * frac);
    *md += row;
    char line[200];
    std::snprintf(line, sizeof(line), "%s,%.3f,%.4f,%d,%d,%d,%d,%.4f,%.4f,%.4f\n", world.c_str(), o.pose_noise_xy_m,
                  o.pose_noise_theta_rad, detectable, matched, missed, false_doors,
                  hinge, length, frac);
    csv += line;
    summary[world][noisy ? "noisy" : "exact"] = {{"detectable_doors", detectable}, {"matched", matched},
                                          {"false_doors", false_doors}, {"hinge_error_m", hinge},
                                          {"length_error_m", length}, {"spurious_occupied_fraction", frac}};
    if (!noisy) {
      WriteFileAtomic((dir / ("mapping_" + world + ".png")).string(),
                      sim::RenderPng(dm.grid, sim::DoorMapScene(dm)));
    }
  }
  }
  WriteText(dir / "mapping.csv", csv);
  *md += fmt::format(
      "\nPaper: every door seen at two distinguishable angles is discovered. Ours: {} detectable "
      "door{} missed and {} false door{} over the four runs; spurious occupied cells at most "
      "{:.1f} % without pose noise and {:.1f} % with it (target 1 %). Worst door: hinge {:.3f} m "
      "({}), length {:.3f} m ({}) (target 0.05 m).\n\n",
      all_missed, all_missed == 1 ? "" : "s", all_false, all_false == 1 ? "" : "s", 100 * worst_clean,
      100 * worst_noisy, worst_hinge, worst_hinge_door, worst_length, worst_length_door);
  *md += "![corridor](mapping_corridor-mapping.png)\n![office](mapping_office-mapping.png)\n\n";
  return summary;
}

int RunExperiment(const ExperimentArgs& args) {
  const fs::path dir(args.out);
  fs::create_directories(dir);
  const auto t0 = std::chrono::steady_clock::now();
  std::string md = "# doornav experiment: " + args.kind + "\n\nCommand: `doornav experiment " + args.kind +
                   " --out " + args.out + " --runs " + std::to_string(args.runs) +
                   (args.quick ? " --quick" : "") +
                   (args.no_recovery ? " --no-recovery" : "") +
                   (args.kind == "global" ? fmt::format(" --sigma-hit {:.2f} --min-particles {}",
                                                        args.global_sigma_hit_m, args.global_min_particles)
                                          : "") +
                   "`, " + std::to_string(Workers(args)) +
                   " worker threads.\n\n";
  nlohmann::json summary;
  if (args.kind == "tracking") {
    summary = Tracking(args, dir, &md);
  } else if (args.kind == "global") {
    summary = Global(args, dir, &md);
  } else if (args.kind == "navigation") {
    summary = Navigation(args, dir, &md);
  } else {
    summary = Mapping(args, dir, &md);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char tail[120];
  std::snprintf(tail, sizeof(tail), "Wall time: %.0f s.\n", wall_s);
  md += tail;
  WriteText(dir / "report.md", md);
  nlohmann::json report = {{"kind", args.kind}, {"runs", args.quick ? 2 : args.runs}, {"quick", args.quick},
                           {"wall_s", wall_s}, {"results", summary}};
  WriteJsonReport(args.json, report);
  std::printf("%s", md.c_str());
  return 0;
}

}  // namespace

void AddExperimentCommand(CLI::App* app, Runner* run) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* sub = app->add_subcommand(
      "experiment", "Rerun the paper's Sec. V in the simulator: CSV, plots and report.md in --out");
  sub->add_option("kind", args->kind, "tracking, global, mapping or navigation")
      ->required()
      ->check(CLI::IsMember({"tracking", "global", "mapping", "navigation"}));
  sub->add_option("--out", args->out, "Folder for the CSV, PNG plots and report.md")->required();
  sub->add_option("--runs", args->runs, "Runs per configuration (default 10)")->check(CLI::Range(1, 1000));
  sub->add_flag("--quick", args->quick, "A small version (2 runs, fewer particle counts), for CI");
  sub->add_flag("--no-recovery", args->no_recovery,
                "global: run both filters without augmented-MCL recovery");
  sub->add_option("--sigma-hit", args->global_sigma_hit_m,
                  "global: end-point model sigma_hit for both filters (m, default 0.2)")
      ->check(CLI::Range(0.01, 2.0));
  sub->add_option("--min-particles", args->global_min_particles,
                  "global: floor of both filters' KLD-adapted particle count (default 1000)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--workers", args->workers, "Runs in parallel (default: the machine's cores)");
  sub->add_option("--json", args->json, "Write a JSON summary here");
  sub->callback([run, args] { *run = [args] { return RunExperiment(*args); }; });
}

}  // namespace doornav::app
