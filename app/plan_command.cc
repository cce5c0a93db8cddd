// `doornav plan`: one planning query on a door map or a scenario's world.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/command.h"
#include "core/door_map_io.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "planning/planner.h"

namespace doornav::app {
namespace {


Pose2 ParsePose(const std::string& text, const std::string& option) {
  double v[3] = {0, 0, 0};
  size_t pos = 0;
  int n = 0;
  try {
    while (n < 3 && pos <= text.size()) {
      const size_t comma = text.find(',', pos);
      const std::string part = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      size_t used = 0;
      v[n++] = std::stod(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
  } catch (const std::exception&) {
    throw InputError(option + ": '" + text + "' is not x,y,theta");
  }
  if (n < 2) throw InputError(option + ": '" + text + "' is not x,y[,theta]");
  return {v[0], v[1], v[2]};
}

struct PlanArgs {
  std::string input;
  std::string start, goal;
  std::vector<std::string> via;
  std::string door_states;
  std::string policy = "optimistic";
  std::string planner = "bitstar";
  double budget_s = 0.15;
  bool ignore_doors = false;
  std::string json;
};

// Door beliefs: {"d1": {"angle": a, "std": s}, ...} or the shape of GET
// /api/doors ({"doors": [{"id", "angle", "angle_std"}, ...]}).
std::vector<planning::DoorBelief> LoadDoorStates(const std::string& path,
                                                 const std::vector<Door>& doors) {
  const nlohmann::json j = json_io::ParseFile(path);
  std::vector<planning::DoorBelief> out(doors.size());
  std::vector<bool> given(doors.size(), false);
  auto set = [&](const std::string& id, const nlohmann::json& v, const std::string& where) {
    int k = -1;
    for (size_t i = 0; i < doors.size(); ++i) {
      if (doors[i].id == id) k = static_cast<int>(i);
    }
    if (k < 0) throw InputError(where + ": no door '" + id + "' in the map");
    out[k].angle_rad = json_io::Number(v, "angle", where, std::nullopt);
    out[k].std_rad = v.contains("angle_std") ? json_io::Number(v, "angle_std", where, 0.0)
                                             : json_io::Number(v, "std", where, 0.0);
    given[k] = true;
  };
  if (j.is_object() && j.contains("doors") && j["doors"].is_array()) {
    for (size_t i = 0; i < j["doors"].size(); ++i) {
      const std::string w = path + ": doors[" + std::to_string(i) + "]";
      set(json_io::String(j["doors"][i], "id", w), j["doors"][i], w);
    }
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) set(it.key(), it.value(), path + ": " + it.key());
  } else {
    throw InputError(path + ": must be a JSON object");
  }
  for (size_t k = 0; k < doors.size(); ++k) {
    if (!given[k]) {
      out[k].angle_rad = 0.5 * (doors[k].opening_min_rad + doors[k].opening_max_rad);
      out[k].std_rad = 1e9;  // unknown: the policy decides
    }
  }
  return out;
}

int RunPlan(const PlanArgs& args) {
  OccupancyGrid grid;
  std::vector<Door> doors;
  std::vector<planning::DoorBelief> beliefs;
  if (EndsWith(args.input, ".doors.json")) {
    DoorMap dm = LoadDoorMap(args.input);
    grid = std::move(dm.grid);
    doors = std::move(dm.doors);
  } else {
    const Scenario s = LoadScenario(args.input);
    grid = LoadRosMap(s.map_file).grid;
    doors = s.DoorGeometry();
    // A scenario knows its doors' true angles: plan with them, certain.
    for (const ScenarioDoor& d : s.doors) beliefs.push_back({d.angle_rad, 0.0});
  }
  if (!args.door_states.empty()) beliefs = LoadDoorStates(args.door_states, doors);

  planning::PlannerOptions options;
  options.planner = args.planner;
  options.time_budget_s = args.budget_s;
  const planning::Planner planner(grid, doors, options);
  planning::PlanRequest request;
  request.start = ParsePose(args.start, "--start");
  request.goal = ParsePose(args.goal, "--goal");
  for (const std::string& v : args.via) request.via.push_back(ParsePose(v, "--via"));
  request.doors = beliefs;
  request.policy = args.policy == "pessimistic" ? planning::DoorPolicy::kPessimistic
                                                : planning::DoorPolicy::kOptimistic;
  request.ignore_doors = args.ignore_doors;
  const planning::PlanResult r = planner.Plan(request);

  nlohmann::json waypoints = nlohmann::json::array();
  for (const Pose2& p : r.path) waypoints.push_back({p.x, p.y, p.theta});
  nlohmann::json report = {{"status", planning::PlanStatusName(r.status)},
                           {"path_length_m", r.length_m},
                           {"plan_ms", r.plan_ms},
                           {"waypoints", waypoints},
                           {"message", r.message},
                           {"blocking_doors", r.blocking_doors}};
  WriteJsonReport(args.json, report);
  std::printf("%s: %s, %.2f m, %zu waypoints, %.1f ms%s%s\n", args.input.c_str(),
              planning::PlanStatusName(r.status), r.length_m, r.path.size(), r.plan_ms,
              r.message.empty() ? "" : ": ", r.message.c_str());
  return r.status == planning::PlanStatus::kSuccess ? 0 : 1;
}

}  // namespace

void AddPlanCommand(CLI::App* app, Runner* run) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* sub = app->add_subcommand(
      "plan", "Plan a path (OMPL) through the doors believed passable; exit 1 if there is none");
  sub->add_option("input", args->input, "*.doors.json or a scenario JSON")->required();
  sub->add_option("--start", args->start, "Start x,y,theta")->required();
  sub->add_option("--goal", args->goal, "Goal x,y,theta")->required();
  sub->add_option("--via", args->via, "Subgoal x,y,theta (repeatable, visited in order)");
  sub->add_option("--door-states", args->door_states,
                  "Door beliefs JSON: {\"d1\": {\"angle\": a, \"std\": s}} or GET /api/doors output");
  sub->add_option("--policy", args->policy, "Uncertain doors: optimistic or pessimistic")
      ->check(CLI::IsMember({"optimistic", "pessimistic"}));
  sub->add_flag("--ignore-doors", args->ignore_doors, "Plan on the static map alone");
  sub->add_option("--planner", args->planner, "bitstar, informedrrtstar or rrtconnect")
      ->check(CLI::IsMember({"bitstar", "informedrrtstar", "rrtconnect"}));
  sub->add_option("--budget", args->budget_s, "Planner time budget per leg (s)")
      ->check(CLI::Range(0.001, 60.0));
  sub->add_option("--json", args->json, "Write a JSON report here");
  sub->callback([run, args] { *run = [args] { return RunPlan(*args); }; });
}

}  // namespace doornav::app
