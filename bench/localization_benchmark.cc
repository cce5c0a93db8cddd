// Filter update time vs particle count, 60 beams, on the corridor with
// partially open doors (10 doors): MCL baseline and the door-aware filter.
// Issue targets on one core: MCL 10k particles <= 5 ms, 50k <= 25 ms; doors
// <= 1.5x MCL at 10k. Run: build/bench/localization_benchmark
// (--benchmark_filter=... to pick; the threads argument is the last one).

#include <benchmark/benchmark.h>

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

const Fixture& GetFixture() {
  static const Fixture* f = [] {
    auto* fx = new Fixture;
    fx->scenario = LoadScenario(std::string(DOORNAV_SOURCE_DIR) + "/maps/corridor-partial.scenario.json");
    fx->map = LoadRosMap(fx->scenario.map_file);
    sim::RunOptions opts;
    opts.max_time_s = 30.0;
    sim::RunScenario(fx->scenario, fx->map.grid, 1, [&](const LogRecord& r) { fx->records.push_back(r); },
                     opts);
    return fx;
  }();
  return *f;
}

void RunFilter(benchmark::State& state, bool doors) {
  const Fixture& fx = GetFixture();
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
  // Scans from the middle of the run, where doors are in view; each call is
  // given odometry far enough from the last to trigger a full update.
  const size_t first = fx.records.size() / 2;
  filter->InitGaussian(fx.records[first].truth->pose, 0.1, 0.05, n);
  size_t k = first;
  Pose2 odom = fx.records[first].odom;
  UpdateTimings sum;
  for (auto _ : state) {
    const LogRecord& r = fx.records[k];
    odom = odom * Pose2(0.11, 0.0, 0.0);
    filter->Update(odom, r.scan, r.robot_T_laser, r.t_s);
    const UpdateTimings& t = filter->last_timings();
    sum.motion_ms += t.motion_ms;
    sum.importance_ms += t.importance_ms;
    sum.state_update_ms += t.state_update_ms;
    sum.estimate_ms += t.estimate_ms;
    sum.resample_ms += t.resample_ms;
    if (++k >= fx.records.size()) k = first;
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

BENCHMARK(BM_MclUpdate)
    ->ArgsProduct({{1000, 10000, 50000}, {1, 2}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DoorFilterUpdate)
    ->ArgsProduct({{1000, 10000, 50000}, {1, 2}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace doornav::localization

BENCHMARK_MAIN();
