// `doornav map`: a door map from a run log (JSONL or CARMEN), with an
// evaluation against the scenario's truth when given.

#include <spdlog/spdlog.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/command.h"
#include "core/carmen_log.h"
#include "core/door_map_io.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/ros_map.h"
#include "core/run_log.h"
#include "core/scenario.h"
#include "mapping/door_mapper.h"

namespace doornav::app {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

struct MapArgs {
  std::string log;
  std::string out;
  std::string truth;
  std::string json;
  double noise_xy = 0.0, noise_theta = 0.0;
  double max_range = 50.0;
};

struct Evaluation {
  nlohmann::json report;
};

nlohmann::json Evaluate(const DoorMap& dm, const Scenario& s, const std::vector<LogRecord>& log,
                        const mapping::MapperOptions& o) {
  const RosMap truth_map = LoadRosMap(s.map_file);
  // Detectable: the log shows the door at two angles at least
  // min_angle_diff apart.
  std::vector<double> lo(s.doors.size(), 1e9), hi(s.doors.size(), -1e9);
  for (const LogRecord& r : log) {
    if (!r.truth) continue;
    for (const auto& [id, a] : r.truth->doors) {
      for (size_t k = 0; k < s.doors.size(); ++k) {
        if (s.doors[k].door.id == id) {
          lo[k] = std::min(lo[k], a);
          hi[k] = std::max(hi[k], a);
        }
      }
    }
  }
  int detectable = 0, matched = 0, missed = 0;
  double hinge_err = 0, length_err = 0, range_err = 0;
  std::vector<bool> used(dm.doors.size(), false);
  nlohmann::json per_door = nlohmann::json::array();
  for (size_t k = 0; k < s.doors.size(); ++k) {
    const Door& t = s.doors[k].door;
    const bool can = hi[k] - lo[k] >= o.min_angle_diff_rad;
    detectable += can;
    int best = -1;
    double best_d = 0.15;  // matching: hinge within 0.15 m
    for (size_t j = 0; j < dm.doors.size(); ++j) {
      const double d = (dm.doors[j].hinge - t.hinge).norm();
      if (!used[j] && d < best_d) {
        best_d = d;
        best = static_cast<int>(j);
      }
    }
    nlohmann::json row = {{"id", t.id}, {"detectable", can}};
    if (best >= 0) {
      used[best] = true;
      const Door& f = dm.doors[best];
      ++matched;
      hinge_err += best_d;
      length_err += std::abs(f.length_m - t.length_m);
      // The range the log showed, as leaf headings, against the found one.
      const double t_lo = t.LeafHeading(lo[k]), t_hi = t.LeafHeading(hi[k]);
      const double f_lo = f.LeafHeading(f.opening_min_rad), f_hi = f.LeafHeading(f.opening_max_rad);
      const double e = 0.5 * (std::min(std::abs(AngleDiff(t_lo, f_lo)) + std::abs(AngleDiff(t_hi, f_hi)),
                                       std::abs(AngleDiff(t_lo, f_hi)) + std::abs(AngleDiff(t_hi, f_lo))));
      range_err += e;
      row["found"] = f.id;
      row["hinge_error_m"] = best_d;
      row["length_error_m"] = std::abs(f.length_m - t.length_m);
      row["range_error_rad"] = e;
    } else if (can) {
      ++missed;
    }
    per_door.push_back(row);
  }
  int false_doors = 0;
  for (bool u : used) false_doors += !u;
  // Spurious occupied cells: occupied in ours, free in the true static map.
  long occupied = 0, spurious = 0;
  for (int y = 0; y < dm.grid.height(); ++y) {
    for (int x = 0; x < dm.grid.width(); ++x) {
      if (dm.grid.State(CellIndex{x, y}) != CellState::kOccupied) continue;
      ++occupied;
      spurious += truth_map.grid.StateAt(dm.grid.CellToWorld({x, y})) == CellState::kFree;
    }
  }
  const double m = std::max(matched, 1);
  return {{"true_doors", s.doors.size()},
          {"detectable_doors", detectable},
          {"matched", matched},
          {"missed", missed},
          {"false_doors", false_doors},
          {"hinge_error_m", hinge_err / m},
          {"length_error_m", length_err / m},
          {"range_error_rad", range_err / m},
          {"spurious_occupied_fraction", occupied ? double(spurious) / occupied : 0.0},
          {"per_door", per_door}};
}

int RunMap(const MapArgs& args) {
  std::vector<LogRecord> log;
  if (EndsWith(args.log, ".jsonl")) {
    log = ReadRunLog(args.log);
  } else {
    CarmenReadOptions co;
    co.max_range_m = args.max_range;
    log = ReadCarmenLog(args.log, co).records;
  }
  if (log.empty()) throw InputError(args.log + ": no scans");
  // Poses: the truth when the log has it, else the odometry (CARMEN's
  // corrected logs carry corrected poses there).
  auto pose_of = [](const LogRecord& r) { return (r.truth ? r.truth->pose : r.odom) * r.robot_T_laser; };
  Vec2 lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const LogRecord& r : log) {
    const Pose2 p = pose_of(r);
    for (int i = 0; i < r.scan.size(); i += 4) {
      if (!r.scan.IsValid(i)) continue;
      const Vec2 e = r.scan.Endpoint(i, p);
      lo = lo.cwiseMin(e);
      hi = hi.cwiseMax(e);
    }
    lo = lo.cwiseMin(p.translation());
    hi = hi.cwiseMax(p.translation());
  }
  mapping::MapperOptions o;
  o.pose_noise_xy_m = args.noise_xy;
  o.pose_noise_theta_rad = args.noise_theta;
  // Grid cells aligned with the truth map when there is one.
  std::optional<Scenario> scenario;
  Vec2 min_corner = lo - Vec2(1.0, 1.0), max_corner = hi + Vec2(1.0, 1.0);
  if (!args.truth.empty()) {
    scenario = LoadScenario(args.truth);
    const RosMap tm = LoadRosMap(scenario->map_file);
    min_corner = tm.grid.MinCorner();
    max_corner = tm.grid.MaxCorner();
    o.resolution_m = tm.grid.resolution();
  }
  mapping::DoorMapper mapper(min_corner, max_corner, o);
  for (size_t i = 0; i < log.size(); ++i) {
    mapper.AddScan(pose_of(log[i]), log[i].scan);
    if (isatty(2) && (i % 100 == 0 || i + 1 == log.size())) {
      std::fprintf(stderr, "\rmapping: %zu / %zu scans", i + 1, log.size());
      if (i + 1 == log.size()) std::fprintf(stderr, "\n");
    }
  }
  DoorMap dm = mapper.Finish();
  const std::filesystem::path out(args.out);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  const std::string name = out.filename().string();
  dm.map_file = name + ".yaml";
  // Grid first, then the door JSON that names it: each written atomically.
  SaveRosMap(dm.grid, args.out + ".yaml");
  SaveDoorMapJson(dm, args.out + ".doors.json");
  nlohmann::json doors = nlohmann::json::array();
  for (const Door& d : dm.doors) doors.push_back(json_io::DoorToJson(d));
  nlohmann::json report = {{"log", args.log},
                           {"scans", mapper.stats().scans},
                           {"doors", doors},
                           {"leaf_candidates", mapper.stats().leaf_candidates},
                           {"candidates", [&] {
                              nlohmann::json c = nlohmann::json::array();
                              for (const auto& l : mapper.candidates()) {
                                c.push_back({l.scan, l.a.x(), l.a.y(), l.b.x(), l.b.y()});
                              }
                              return c;
                            }()},
                           {"dynamic_points", mapper.stats().dynamic_points},
                           {"freed_points", mapper.stats().freed_points},
                           {"pose_noise", {args.noise_xy, args.noise_theta}}};
  if (scenario) report["evaluation"] = Evaluate(dm, *scenario, log, o);
  if (scenario) {
    for (auto it = report["evaluation"].begin(); it != report["evaluation"].end(); ++it) {
      report[it.key()] = it.value();
    }
  }
  WriteJsonReport(args.json, report);
  std::printf("%s: %d scans, %zu doors -> %s.{yaml,pgm,doors.json}\n", args.log.c_str(),
              mapper.stats().scans, dm.doors.size(), args.out.c_str());
  if (scenario) {
    const auto& e = report["evaluation"];
    std::printf("truth: %d doors, %d detectable, %d matched, %d missed, %d false; hinge %.3f m, "
                "length %.3f m, range %.3f rad, spurious occupied %.2f %%\n",
                e["true_doors"].get<int>(), e["detectable_doors"].get<int>(), e["matched"].get<int>(),
                e["missed"].get<int>(), e["false_doors"].get<int>(), e["hinge_error_m"].get<double>(),
                e["length_error_m"].get<double>(), e["range_error_rad"].get<double>(),
                100.0 * e["spurious_occupied_fraction"].get<double>());
  }
  return 0;
}

}  // namespace

void AddMapCommand(CLI::App* app, Runner* run) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* sub = app->add_subcommand(
      "map", "Occupancy mapping with door detection (paper Sec. III) from a run log or CARMEN log");
  sub->add_option("log", args->log, "Run log (*.jsonl) or CARMEN log (.log, .log.gz)")->required();
  sub->add_option("--out", args->out, "Output DIR/NAME: writes NAME.yaml, NAME.pgm, NAME.doors.json")
      ->required();
  sub->add_option("--truth", args->truth, "Scenario that made the log: evaluate against it");
  sub->add_option("--pose-noise", args->noise_xy, "Gaussian pose noise added, xy (m)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--pose-noise-theta", args->noise_theta, "Gaussian pose noise added, theta (rad)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--max-range", args->max_range, "CARMEN readings at or beyond this are max range (m)");
  sub->add_option("--json", args->json, "Write a JSON report here");
  sub->callback([run, args] { *run = [args] { return RunMap(*args); }; });
}

}  // namespace doornav::app
