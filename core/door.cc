#include "core/door.h"

#include <algorithm>
#include <cmath>

namespace doornav {

const char* DoorStateName(DoorState s) {
  switch (s) {
    case DoorState::kClosed:
      return "closed";
    case DoorState::kPartial:
      return "partial";
    case DoorState::kOpen:
      return "open";
  }
  return "unknown";
}

DoorState Door::Classify(double angle_rad, const DoorStateOptions& options) const {
  const double a = std::abs(angle_rad);
  if (a < options.closed_below_rad) return DoorState::kClosed;
  const double full = std::abs(FullyOpenAngle());
  const double open_from = std::min(options.open_from_rad, options.open_fraction_of_range * full);
  if (a >= open_from) return DoorState::kOpen;
  return DoorState::kPartial;
}

int DoorMap::FindDoor(const std::string& id) const {
  for (size_t i = 0; i < doors.size(); ++i) {
    if (doors[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace doornav
