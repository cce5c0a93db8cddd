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
#include "mapping/evaluation.h"

namespace doornav::app {
namespace {


struct MapArgs {
  std::string log;
  std::string out;
  std::string truth;
  std::string json;
  double noise_xy = 0.0, noise_theta = 0.0;
  uint64_t noise_seed = mapping::MapperOptions{}.seed;
  double grid_offset = 0.0;
  double max_range = 50.0;
  double mark_range = mapping::MapperOptions{}.max_mark_range_m;
  bool single_pass = false;
};

nlohmann::json EvaluationJson(const mapping::MappingEvaluation& e) {
  nlohmann::json per_door = nlohmann::json::array();
  for (const mapping::DoorRow& d : e.doors) {
    nlohmann::json row = {{"id", d.id}, {"detectable", d.detectable}, {"seen_range_rad", {d.seen_min_rad, d.seen_max_rad}}};
    if (!d.found.empty()) {
      row["found"] = d.found;
      row["hinge_error_m"] = d.hinge_error_m;
      row["length_error_m"] = d.length_error_m;
      row["range_error_rad"] = d.range_error_rad;
      row["closed_heading_error_rad"] = d.closed_heading_error_rad;
    }
    per_door.push_back(row);
  }
  return {{"true_doors", e.true_doors},
          {"detectable_doors", e.detectable_doors},
          {"matched", e.matched},
          {"missed", e.missed},
          {"false_doors", e.false_doors},
          {"hinge_error_m", e.hinge_error_m},
          {"length_error_m", e.length_error_m},
          {"range_error_rad", e.range_error_rad},
          {"spurious_occupied_fraction", e.spurious_occupied_fraction},
          {"spurious_detached_fraction", e.spurious_detached_fraction},
          {"occupied_cells", e.occupied_cells},
          {"true_occupied_cells", e.true_occupied_cells},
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
  Vec2 lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const LogRecord& r : log) {
    const Pose2 p = mapping::LaserPose(r);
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
  o.seed = args.noise_seed;
  o.max_mark_range_m = args.mark_range;
  o.two_pass = !args.single_pass;
  // Grid cells aligned with the truth map when there is one.
  std::optional<Scenario> scenario;
  Vec2 min_corner = lo - Vec2(1.0, 1.0), max_corner = hi + Vec2(1.0, 1.0);
  if (!args.truth.empty()) {
    scenario = LoadScenario(args.truth);
    const RosMap tm = LoadRosMap(scenario->map_file);
    min_corner = tm.grid.MinCorner();
    max_corner = tm.grid.MaxCorner();
    o.resolution_m = tm.grid.resolution();
    // A diagnostic: the grid shifted off the truth's cells (real walls fall
    // anywhere on a grid; a simulated world's lie on the truth's cells).
    min_corner += Vec2(args.grid_offset, args.grid_offset);
    max_corner += Vec2(args.grid_offset, args.grid_offset);
  }
  mapping::DoorMapper mapper(min_corner, max_corner, o);
  const bool tty = isatty(2);
  mapper.MapAll(log, [&](size_t done, size_t total) {
    if (!tty) return;
    std::fprintf(stderr, "\rmapping: %zu / %zu scans", done, total);
    if (done == total) std::fprintf(stderr, "\n");
  });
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
                           {"pose_noise", {args.noise_xy, args.noise_theta}},
                           {"noise_seed", args.noise_seed},
                           {"grid_offset_m", args.grid_offset},
                           {"passes", o.two_pass ? 2 : 1}};
  long cells[3] = {0, 0, 0};  // the finished grid's cells, by CellState
  for (int i = 0; i < dm.grid.width() * dm.grid.height(); ++i) ++cells[static_cast<int>(dm.grid.State(i))];
  report["grid_cells"] = {{"occupied", cells[static_cast<int>(CellState::kOccupied)]},
                          {"free", cells[static_cast<int>(CellState::kFree)]},
                          {"unknown", cells[static_cast<int>(CellState::kUnknown)]}};
  const mapping::MapperStats& st = mapper.stats();
  if (st.registered_scans > 0) {
    // How far the added noise put the poses, and how far registration left
    // them (RMS over the registering pass; map x, y in m, heading in rad).
    auto rms = [&](const Eigen::Vector3d& sum) {
      const Eigen::Vector3d v = (sum / st.registered_scans).cwiseSqrt();
      return nlohmann::json{v.x(), v.y(), v.z()};
    };
    report["registration"] = {{"scans", st.registered_scans},
                              {"noise_rms", rms(st.noise_sq_sum)},
                              {"registered_rms", rms(st.registered_sq_sum)}};
  }
  if (scenario) {
    report["evaluation"] = EvaluationJson(mapping::Evaluate(
        dm, *scenario, LoadRosMap(scenario->map_file).grid, log, o.min_angle_diff_rad));
  }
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
                "length %.3f m, range %.3f rad, spurious occupied %.2f %% (%.2f %% detached from walls)\n",
                e["true_doors"].get<int>(), e["detectable_doors"].get<int>(), e["matched"].get<int>(),
                e["missed"].get<int>(), e["false_doors"].get<int>(), e["hinge_error_m"].get<double>(),
                e["length_error_m"].get<double>(), e["range_error_rad"].get<double>(),
                100.0 * e["spurious_occupied_fraction"].get<double>(),
                100.0 * e["spurious_detached_fraction"].get<double>());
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
  sub->add_option("--noise-seed", args->noise_seed, "Seed of the pose noise's draws (default 1)");
  sub->add_option("--grid-offset", args->grid_offset,
                  "With --truth: shift the grid this far (m, in x and y) off the truth map's cells, to see how the "
                  "results depend on walls lying on cells (default 0: aligned)")
      ->check(CLI::Range(-1.0, 1.0));
  sub->add_option("--max-range", args->max_range, "CARMEN readings at or beyond this are max range (m)");
  sub->add_option("--mark-range", args->mark_range,
                  "Returns from farther than this clear but do not mark (m; default 5: 0.5 deg of heading error "
                  "moves an end point 4 cm there)")
      ->check(CLI::Range(0.5, 100.0));
  sub->add_flag("--single-pass", args->single_pass,
                "One pass over the log, as online (default: two, the second knowing every transient cell)");
  sub->add_option("--json", args->json, "Write a JSON report here");
  sub->callback([run, args] { *run = [args] { return RunMap(*args); }; });
}

}  // namespace doornav::app
