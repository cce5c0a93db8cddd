#ifndef DOORNAV_SIM_RENDER_H_
#define DOORNAV_SIM_RENDER_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/door.h"
#include "core/occupancy_grid.h"
#include "core/scenario.h"

namespace doornav::sim {

struct RenderOptions {
  // The picture is scaled up by a whole number of pixels per cell until it is
  // at least this wide (up to 8 px per cell).
  int target_width_px = 1200;
  bool draw_labels = true;
};

// A door to draw: geometry, the angle its leaf is drawn at, and whether to
// mark its min/max extremes (a door map) or the current angle only.
struct DoorDrawing {
  Door door;
  double angle_rad = 0.0;
  bool show_extremes = false;
};

struct SceneDrawing {
  std::vector<DoorDrawing> doors;
  std::vector<std::pair<Vec2, double>> people;  // centre, radius
  std::vector<std::vector<Vec2>> people_paths;
  std::vector<Vec2> route;
  std::vector<Pose2> goals;
  std::optional<Pose2> robot;
  double robot_radius_m = 0.3;
  // Extra polylines (trajectories) with their BGR colours.
  struct Polyline {
    std::vector<Vec2> points;
    std::array<int, 3> bgr{0, 0, 0};
    double width_px = 2.0;
  };
  std::vector<Polyline> polylines;
};

// Renders the grid (occupied black, free white, unknown grey) with the scene
// on top, as PNG bytes.
std::string RenderPng(const OccupancyGrid& grid, const SceneDrawing& scene,
                      const RenderOptions& options = {});

// The scene of a scenario at t = 0: doors at their angles with their opening
// ranges, people, the route (or goals) and the robot's start.
SceneDrawing ScenarioScene(const Scenario& scenario);

// A door map: every door drawn at its min and max angle (the paper's Fig. 4 top).
SceneDrawing DoorMapScene(const DoorMap& door_map);

}  // namespace doornav::sim

#endif  // DOORNAV_SIM_RENDER_H_
