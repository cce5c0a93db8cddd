// Filter update time vs particle count, 60 beams, on the corridor with
// partially open doors (10 doors): MCL baseline and the door-aware filter;
// the *8Doors pair runs the configuration (10k particles, 60 beams,
// 8 doors): the world of corridor-partial with its first eight doors only.
// Issue targets on one core: MCL 10k particles <= 5 ms, 50k <= 25 ms; doors
// <= 1.5x MCL at 10k. Run: build/bench/localization_benchmark
// (--benchmark_filter=... to pick; the threads argument is the last one).

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "core/ros_map.h"
#include "core/scenario.h"
#include "localization/door_filter.h"
#include "localization/particle_filter.h"
#include "sim/simulator.h"

namespace doornav::localization {
namespace {

struct Fixture {
  Scenario scenario;
  RosMap map;
  std::vector<LogRecord> records;
};

// The world of corridor-partial with its first `doors` doors (all: -1),
// simulated for 30 s.
const Fixture& GetFixture(int doors) {
  static std::map<int, std::unique_ptr<Fixture>> fixtures;
  std::unique_ptr<Fixture>& f = fixtures[doors];
  if (!f) {
    f = std::make_unique<Fixture>();
    f->scenario = LoadScenario(std::string(DOORNAV_SOURCE_DIR) + "/maps/corridor-partial.scenario.json");
    if (doors >= 0 && static_cast<size_t>(doors) < f->scenario.doors.size()) {
      f->scenario.doors.resize(doors);
    }
    f->map = LoadRosMap(f->scenario.map_file);
    sim::RunOptions opts;
    opts.max_time_s = 30.0;
    sim::RunScenario(f->scenario, f->map.grid, 1, [&](const LogRecord& r) { f->records.push_back(r); },
                     opts);
  }
  return *f;
}

void RunFilter(benchmark::State& state, bool doors, int world_doors = -1) {
  const Fixture& fx = GetFixture(world_doors);
  const int n = static_cast<int>(state.range(0));
  MclOptions mcl;
  mcl.adaptive = false;
  mcl.min_particles = mcl.max_particles = n;
  mcl.beams = 60;
  mcl.threads = static_cast<int>(state.range(1));
  mcl.alpha = fx.scenario.odometry_noise;
  std::unique_ptr<ParticleFilter> filter;
  if (doors) {
    filter = std::make_unique<DoorParticleFilter>(fx.map.grid, fx.scenario.DoorGeometry(), mcl,
                                                  DoorFilterOptions{}, 30.0, 1);
  } else {
    filter = std::make_unique<ParticleFilter>(fx.map.grid, mcl, 30.0, 1);
  }
  // Scans and odometry from the second half of the run, where doors are in
  // view, every third record (0.15 m of travel, past update_min_d_m, so each
  // call is a full update): the filter tracks the robot as it would live.
  // At the end of the log it starts over from the truth (not timed).
  constexpr size_t kStride = 3;
  const size_t first = fx.records.size() / 2;
  auto start = [&] { filter->InitGaussian(fx.records[first].truth->pose, 0.1, 0.05, n); };
  start();
  size_t k = first;
  UpdateTimings sum;
  for (auto _ : state) {
    if (k >= fx.records.size()) {
      state.PauseTiming();
      start();
      k = first;
      state.ResumeTiming();
    }
    const LogRecord& r = fx.records[k];
    filter->Update(r.odom, r.scan, r.robot_T_laser, r.t_s);
    const UpdateTimings& t = filter->last_timings();
    sum.motion_ms += t.motion_ms;
    sum.importance_ms += t.importance_ms;
    sum.state_update_ms += t.state_update_ms;
    sum.estimate_ms += t.estimate_ms;
    sum.resample_ms += t.resample_ms;
    k += kStride;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["motion_ms"] = sum.motion_ms / it;
  state.counters["importance_ms"] = sum.importance_ms / it;
  state.counters["doors_ms"] = sum.state_update_ms / it;
  state.counters["estimate_ms"] = sum.estimate_ms / it;
  state.counters["resample_ms"] = sum.resample_ms / it;
  state.counters["particles"] = n;
  state.counters["threads"] = static_cast<double>(state.range(1));
}

void BM_MclUpdate(benchmark::State& state) { RunFilter(state, false); }
void BM_DoorFilterUpdate(benchmark::State& state) { RunFilter(state, true); }
void BM_MclUpdate8Doors(benchmark::State& state) { RunFilter(state, false, 8); }
void BM_DoorFilterUpdate8Doors(benchmark::State& state) { RunFilter(state, true, 8); }

BENCHMARK(BM_MclUpdate)
    ->ArgsProduct({{1000, 10000, 50000}, {1, 2}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DoorFilterUpdate)
    ->ArgsProduct({{1000, 10000, 50000}, {1, 2}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MclUpdate8Doors)->ArgsProduct({{10000}, {1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DoorFilterUpdate8Doors)->ArgsProduct({{10000}, {1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace doornav::localization

BENCHMARK_MAIN();
