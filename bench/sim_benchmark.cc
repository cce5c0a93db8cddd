// One simulated 541-beam scan on the corridor map (issue target: < 0.5 ms on
// one core). Run: build/bench/sim_benchmark

#include <benchmark/benchmark.h>

#include <random>

#include "core/ros_map.h"
#include "core/scenario.h"
#include "sim/laser_sim.h"
#include "sim/world.h"

namespace doornav::sim {
namespace {

void BM_CorridorScan541(benchmark::State& state) {
  const std::string name = state.range(0) == 0 ? "corridor-closed" : "corridor-open";
  const Scenario s = LoadScenario(std::string(DOORNAV_SOURCE_DIR) + "/maps/" + name +
                                  ".scenario.json");
  const RosMap map = LoadRosMap(s.map_file);
  const LaserSimulator laser(map.grid);
  const World world(s);
  std::mt19937_64 rng(1);
  LaserScan scan;
  // Poses along the corridor, looking both ways.
  const Pose2 poses[] = {{2.0, 1.0, 0.0}, {10.0, 1.0, 0.0}, {15.0, 1.0, M_PI},
                         {19.9, 1.0, 0.3}, {28.0, 1.0, M_PI}};
  size_t i = 0;
  for (auto _ : state) {
    laser.Scan(poses[i++ % 5], s.laser, world.obstacles(), &rng, &scan);
    benchmark::DoNotOptimize(scan.ranges_m.data());
  }
  state.SetLabel(name);
  state.SetItemsProcessed(state.iterations() * s.laser.beams);
}
BENCHMARK(BM_CorridorScan541)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace doornav::sim

BENCHMARK_MAIN();
