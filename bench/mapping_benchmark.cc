// Door-detecting mapping throughput on 541-beam scans (issue target: >= 200
// scans/s). BM_MapperAddScan541: one scan of the corridor-mapping run per
// iteration (one pass, as online). BM_MapWholeLog: `doornav map`'s work on the
// whole run (two passes, then door extraction and the grid's clean-up),
// counted in log scans per second.
// Run: build/bench/mapping_benchmark

#include <benchmark/benchmark.h>

#include "core/ros_map.h"
#include "core/scenario.h"
#include "mapping/door_mapper.h"
#include "sim/simulator.h"

namespace doornav::mapping {
namespace {

void BM_MapperAddScan541(benchmark::State& state) {
  const Scenario s =
      LoadScenario(std::string(DOORNAV_SOURCE_DIR) + "/maps/corridor-mapping.scenario.json");
  const RosMap map = LoadRosMap(s.map_file);
  std::vector<LogRecord> log;
  sim::RunScenario(s, map.grid, s.seed, [&](const LogRecord& r) { log.push_back(r); });
  DoorMapper mapper(map.grid.MinCorner(), map.grid.MaxCorner());
  size_t i = 0;
  for (auto _ : state) {
    const LogRecord& r = log[i];
    mapper.AddScan(r.truth->pose * r.robot_T_laser, r.scan);
    if (++i == log.size()) i = 0;
  }
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MapperAddScan541)->Unit(benchmark::kMicrosecond);

void BM_MapWholeLog(benchmark::State& state) {
  const Scenario s =
      LoadScenario(std::string(DOORNAV_SOURCE_DIR) + "/maps/corridor-mapping.scenario.json");
  const RosMap map = LoadRosMap(s.map_file);
  std::vector<LogRecord> log;
  sim::RunScenario(s, map.grid, s.seed, [&](const LogRecord& r) { log.push_back(r); });
  size_t doors = 0;
  for (auto _ : state) {
    DoorMapper mapper(map.grid.MinCorner(), map.grid.MaxCorner());
    mapper.MapAll(
        log.size(), [&](size_t i) { return log[i].truth->pose * log[i].robot_T_laser; },
        [&](size_t i) -> const LaserScan& { return log[i].scan; });
    doors = mapper.Finish().doors.size();
    benchmark::DoNotOptimize(doors);
  }
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * log.size()),
                                                     benchmark::Counter::kIsRate);
  state.counters["doors"] = static_cast<double>(doors);
}
BENCHMARK(BM_MapWholeLog)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace doornav::mapping

BENCHMARK_MAIN();
