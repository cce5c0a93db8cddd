// `doornav navigate`: drives a scenario's goals closed loop (Fig. 11).

#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>

#include "app/command.h"
#include "core/error.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "navigation/session.h"

namespace doornav::app {
namespace {

struct NavigateArgs {
  std::string scenario;
  bool ignore_doors = false;
  std::string json;
  int64_t seed = -1;
  int particles = 3000;
};

int RunNavigate(const NavigateArgs& args) {
  const Scenario scenario = LoadScenario(args.scenario);
  if (scenario.goals.empty()) {
    throw InputError(args.scenario + ": goals: missing (navigate needs 'goals')");
  }
  const RosMap map = LoadRosMap(scenario.map_file);
  navigation::SessionOptions options;
  options.ignore_doors = args.ignore_doors;
  options.particles = args.particles;
  const uint64_t seed = args.seed >= 0 ? static_cast<uint64_t>(args.seed) : scenario.seed;
  navigation::Session session(scenario, map.grid, options, seed);
  const std::vector<Pose2> via(scenario.goals.begin(), scenario.goals.end() - 1);
  const planning::PlanResult first = session.SetGoal(scenario.goals.back(), via);
  if (first.status != planning::PlanStatus::kSuccess) {
    spdlog::warn("first plan: {} ({})", planning::PlanStatusName(first.status), first.message);
  }
  std::string last_message;
  while (session.goal_status() == navigation::GoalStatus::kWarmup ||
         session.goal_status() == navigation::GoalStatus::kDriving) {
    session.Step();
    const auto snap = session.Snapshot();
    if (snap->goal_message != last_message && !snap->goal_message.empty()) {
      spdlog::info("t = {:.1f} s: {}", snap->t_s, snap->goal_message);
      last_message = snap->goal_message;
    }
  }
  const auto snap = session.Snapshot();
  const bool reached = session.goal_status() == navigation::GoalStatus::kReached &&
                       (snap->true_pose.translation() - scenario.goals.back().translation()).norm() < 0.3;
  nlohmann::json trajectory = nlohmann::json::array();
  for (size_t i = 0; i < session.trajectory().size(); i += 5) {
    const Pose2& p = session.trajectory()[i];
    trajectory.push_back({p.x, p.y, p.theta});
  }
  nlohmann::json report = {{"scenario", args.scenario},
                           {"ignore_doors", args.ignore_doors},
                           {"reached", reached},
                           {"status", navigation::GoalStatusName(session.goal_status())},
                           {"message", snap->goal_message},
                           {"path_length_m", session.driven_m()},
                           {"time_s", session.time()},
                           {"replans", session.replans()},
                           {"collisions", session.collisions()},
                           {"trajectory", trajectory}};
  WriteJsonReport(args.json, report);
  std::printf("%s%s: %s in %.1f s, %.1f m driven, %d replans, %d collisions\n", args.scenario.c_str(),
              args.ignore_doors ? " (ignoring doors)" : "", reached ? "reached" : "NOT reached",
              session.time(), session.driven_m(), session.replans(), session.collisions());
  return reached && session.collisions() == 0 ? 0 : 1;
}

}  // namespace

void AddNavigateCommand(CLI::App* app, Runner* run) {
  auto args = std::make_shared<NavigateArgs>();
  CLI::App* sub = app->add_subcommand(
      "navigate", "Drive a scenario's goals closed loop: door-aware filter, OMPL planner, replanning");
  sub->add_option("scenario", args->scenario, "Scenario JSON with 'goals'")->required();
  sub->add_flag("--ignore-doors", args->ignore_doors,
                "Plan on the static map alone; learn of closed doors only when blocked");
  sub->add_option("--particles", args->particles, "Filter particles")->check(CLI::Range(100, 100000));
  sub->add_option("--seed", args->seed, "Seed (default: the scenario's)");
  sub->add_option("--json", args->json, "Write a JSON report here");
  sub->callback([run, args] { *run = [args] { return RunNavigate(*args); }; });
}

}  // namespace doornav::app
