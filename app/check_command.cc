// `doornav check FILE...`: loads each file with the same reader the other
// commands use and prints what it holds, or the one-line error (exit 2).

#include <cstdio>
#include <string>
#include <vector>

#include "app/command.h"
#include "core/carmen_log.h"
#include "core/door_map_io.h"
#include "core/ros_map.h"
#include "core/run_log.h"
#include "core/scenario.h"

namespace doornav::app {
namespace {


void CheckOne(const std::string& path) {
  if (EndsWith(path, ".yaml") || EndsWith(path, ".yml")) {
    const RosMap m = LoadRosMap(path);
    std::printf("%s: ROS map %dx%d cells at %.3f m (%s)\n", path.c_str(), m.grid.width(),
                m.grid.height(), m.grid.resolution(), MapModeName(m.info.mode));
  } else if (EndsWith(path, ".doors.json")) {
    const DoorMap dm = LoadDoorMap(path);
    std::printf("%s: door map with %zu doors on a %dx%d grid\n", path.c_str(), dm.doors.size(),
                dm.grid.width(), dm.grid.height());
  } else if (EndsWith(path, ".json")) {
    const Scenario s = LoadScenario(path);
    LoadRosMap(s.map_file);
    std::printf("%s: scenario '%s' with %zu doors, %zu people, %zu waypoints, %zu goals\n",
                path.c_str(), s.name.c_str(), s.doors.size(), s.people.size(), s.route.size(),
                s.goals.size());
  } else if (EndsWith(path, ".jsonl")) {
    const std::vector<LogRecord> log = ReadRunLog(path);
    std::printf("%s: run log with %zu scans\n", path.c_str(), log.size());
  } else {
    const CarmenLog log = ReadCarmenLog(path);
    std::printf("%s: CARMEN log with %zu scans, %d ODOM lines, %d other lines skipped\n",
                path.c_str(), log.records.size(), log.odom_lines, log.skipped_lines);
  }
}

}  // namespace

void AddCheckCommand(CLI::App* app, Runner* run) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* sub = app->add_subcommand(
      "check",
      "Load files and report what they hold: map YAML, *.doors.json, scenario *.json, run log "
      "*.jsonl, or CARMEN log (.log, .log.gz)");
  sub->add_option("files", *files, "Files to check")->required();
  sub->callback([run, files] {
    *run = [files] {
      for (const std::string& f : *files) CheckOne(f);
      return 0;
    };
  });
}

}  // namespace doornav::app
