// `doornav simulate` and `doornav render`.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "app/command.h"
#include "core/door_map_io.h"
#include "core/file_util.h"
#include "core/ros_map.h"
#include "core/run_log.h"
#include "core/scenario.h"
#include "sim/render.h"
#include "sim/simulator.h"

namespace doornav::app {
namespace {


struct SimulateArgs {
  std::string scenario;
  std::string out;
  std::string json;
  int64_t seed = -1;
};

int RunSimulate(const SimulateArgs& args) {
  const Scenario scenario = LoadScenario(args.scenario);
  const RosMap map = LoadRosMap(scenario.map_file);
  const uint64_t seed = args.seed >= 0 ? static_cast<uint64_t>(args.seed) : scenario.seed;
  RunLogWriter writer(args.out);
  const auto start = std::chrono::steady_clock::now();
  const sim::RunSummary summary =
      sim::RunScenario(scenario, map.grid, seed, [&](const LogRecord& r) { writer.Write(r); });
  writer.Close();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s: %d scans over %.1f s simulated (%.2f s wall), %.1f m driven, route %s, "
              "%d collisions -> %s\n",
              args.scenario.c_str(), summary.steps, summary.time_s, wall_s, summary.distance_m,
              summary.route_finished ? "finished" : "NOT finished", summary.collisions,
              args.out.c_str());
  WriteJsonReport(args.json, {{"scenario", args.scenario},
                              {"seed", seed},
                              {"steps", summary.steps},
                              {"time_s", summary.time_s},
                              {"distance_m", summary.distance_m},
                              {"collisions", summary.collisions},
                              {"route_finished", summary.route_finished},
                              {"wall_s", wall_s}});
  return summary.route_finished && summary.collisions == 0 ? 0 : 1;
}

struct RenderArgs {
  std::string input;
  std::string out;
  int width_px = 1200;
};

int RunRender(const RenderArgs& args) {
  sim::RenderOptions options;
  options.target_width_px = args.width_px;
  std::string png;
  if (EndsWith(args.input, ".doors.json")) {
    const DoorMap dm = LoadDoorMap(args.input);
    png = sim::RenderPng(dm.grid, sim::DoorMapScene(dm), options);
  } else {
    const Scenario scenario = LoadScenario(args.input);
    const RosMap map = LoadRosMap(scenario.map_file);
    png = sim::RenderPng(map.grid, sim::ScenarioScene(scenario), options);
  }
  WriteFileAtomic(args.out, png);
  std::printf("%s -> %s\n", args.input.c_str(), args.out.c_str());
  return 0;
}

}  // namespace

void AddSimulateCommand(CLI::App* app, Runner* run) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app->add_subcommand(
      "simulate", "Drive a scenario's route in the simulator and write a JSONL run log");
  sub->add_option("scenario", args->scenario, "Scenario JSON (maps/*.scenario.json)")->required();
  sub->add_option("--out", args->out, "Run log to write (JSONL)")->required();
  sub->add_option("--seed", args->seed, "Random seed (default: the scenario's)");
  sub->add_option("--json", args->json, "Write a JSON report here");
  sub->callback([run, args] { *run = [args] { return RunSimulate(*args); }; });
}

void AddRenderCommand(CLI::App* app, Runner* run) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub = app->add_subcommand(
      "render", "Draw a scenario (walls, doors and their ranges, people, route) or a "
                "*.doors.json (doors at min and max angle) to PNG");
  sub->add_option("input", args->input, "Scenario JSON or *.doors.json")->required();
  sub->add_option("--out", args->out, "PNG to write")->required();
  sub->add_option("--width", args->width_px, "Approximate picture width in pixels")
      ->check(CLI::Range(100, 10000));
  sub->callback([run, args] { *run = [args] { return RunRender(*args); }; });
}

}  // namespace doornav::app
