// Planning time over random corridor-scale queries (issue target: p95
// plan_ms <= 200 ms over >= 50 start/goal pairs). Each iteration plans one
// query of a fixed, seeded list; p50/p95/max are reported as counters.
// Run: build/bench/planning_benchmark

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "core/ros_map.h"
#include "core/scenario.h"
#include "planning/planner.h"

namespace doornav::planning {
namespace {

void BM_PlanRandomQueries(benchmark::State& state) {
  const std::string name = state.range(0) == 0 ? "corridor-open" : "corridor-partial";
  const Scenario s =
      LoadScenario(std::string(DOORNAV_SOURCE_DIR) + "/maps/" + name + ".scenario.json");
  const RosMap map = LoadRosMap(s.map_file);
  const Planner planner(map.grid, s.DoorGeometry());
  std::vector<DoorBelief> doors;
  for (const ScenarioDoor& d : s.doors) doors.push_back({d.angle_rad, 0.0});
  CollisionModel model = planner.static_model();
  model.SetDoors(doors, DoorPolicy::kOptimistic, false);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.3, 29.7), uy(0.3, 1.7);
  // Queries along the corridor, at least 10 m apart (corridor scale).
  std::vector<std::pair<Vec2, Vec2>> queries;
  while (queries.size() < 60) {
    const Vec2 a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    if ((a - b).norm() < 10.0 || !model.Valid(a) || !model.Valid(b)) continue;
    queries.emplace_back(a, b);
  }
  std::vector<double> ms;
  size_t i = 0;
  int failures = 0;
  for (auto _ : state) {
    PlanRequest req;
    req.doors = doors;
    req.start = {queries[i].first.x(), queries[i].first.y(), 0.0};
    req.goal = {queries[i].second.x(), queries[i].second.y(), 0.0};
    const PlanResult r = planner.Plan(req);
    failures += r.status != PlanStatus::kSuccess;
    ms.push_back(r.plan_ms);
    i = (i + 1) % queries.size();
  }
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p95_ms"] = ms[std::min(ms.size() - 1, static_cast<size_t>(0.95 * ms.size()))];
  state.counters["max_ms"] = ms.back();
  state.counters["failures"] = failures;
  state.SetLabel(name);
}
BENCHMARK(BM_PlanRandomQueries)->Arg(0)->Arg(1)->Iterations(60)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace doornav::planning

BENCHMARK_MAIN();
