#ifndef DOORNAV_CORE_DOOR_H_
#define DOORNAV_CORE_DOOR_H_

#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/occupancy_grid.h"
#include "core/pose2.h"

namespace doornav {

enum class DoorState { kClosed, kPartial, kOpen };

const char* DoorStateName(DoorState s);

// Thresholds that turn an opening angle into closed / partial / open.
struct DoorStateOptions {
  // DESIGN.md: a door is closed when |a| < 0.1 rad.
  double closed_below_rad = 0.1;
  // Open once the leaf has swung this far (80 deg): a robot then passes it
  // like a free doorway.
  double open_from_rad = 1.4;
  // ...or once it reaches this fraction of its fully open extreme, for doors
  // whose range ends earlier (a leaf stopped by furniture at 60 deg is open).
  double open_fraction_of_range = 0.8;
};

// A door leaf hinged on a vertical axis (DESIGN.md "Door"). The leaf points
// from the hinge along closed_heading + a, where the opening angle a lies in
// [opening_min_rad, opening_max_rad] relative to the closed heading.
struct Door {
  std::string id;
  Vec2 hinge = Vec2::Zero();
  double length_m = 0.9;
  double closed_heading_rad = 0.0;
  double opening_min_rad = 0.0;
  double opening_max_rad = M_PI_2;

  // The opening angle of the far extreme: the fully open state.
  double FullyOpenAngle() const {
    return std::abs(opening_max_rad) >= std::abs(opening_min_rad) ? opening_max_rad
                                                                  : opening_min_rad;
  }
  double LeafHeading(double angle_rad) const {
    return NormalizeAngle(closed_heading_rad + angle_rad);
  }
  Vec2 FreeEnd(double angle_rad) const {
    const double h = closed_heading_rad + angle_rad;
    return hinge + length_m * Vec2(std::cos(h), std::sin(h));
  }
  Segment Leaf(double angle_rad) const { return {hinge, FreeEnd(angle_rad)}; }
  DoorState Classify(double angle_rad, const DoorStateOptions& options = {}) const;
};

// The static grid (door leaves removed, hinges kept) plus its doors.
struct DoorMap {
  std::string map_file;  // as written in the JSON, relative to the JSON file
  OccupancyGrid grid;
  std::vector<Door> doors;

  // Index of the door with this id, or -1.
  int FindDoor(const std::string& id) const;
};

}  // namespace doornav

#endif  // DOORNAV_CORE_DOOR_H_
