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

// The corridor-mapping run, simulated once, and its map.
struct CorridorRun {
  RosMap map;
  std::vector<LogRecord> log;
};

const CorridorRun& Corridor() {
  static const CorridorRun run = [] {
    const Scenario s =
        LoadScenario(std::string(DOORNAV_SOURCE_DIR) + "/maps/corridor-mapping.scenario.json");
    CorridorRun r{LoadRosMap(s.map_file), {}};
    sim::RunScenario(s, r.map.grid, s.seed, [&](const LogRecord& rec) { r.log.push_back(rec); });
    return r;
  }();
  return run;
}

void BM_MapperAddScan541(benchmark::State& state) {
  const auto& [map, log] = Corridor();
  DoorMapper mapper(map.grid.MinCorner(), map.grid.MaxCorner());
  size_t i = 0;
  for (auto _ : state) {
    const LogRecord& r = log[i];
    mapper.AddScan(LaserPose(r), r.scan);
    if (++i == log.size()) i = 0;
  }
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MapperAddScan541)->Unit(benchmark::kMicrosecond);

void BM_MapWholeLog(benchmark::State& state) {
  const auto& [map, log] = Corridor();
  size_t doors = 0;
  for (auto _ : state) {
    DoorMapper mapper(map.grid.MinCorner(), map.grid.MaxCorner());
    mapper.MapAll(log);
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
