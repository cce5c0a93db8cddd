#ifndef DOORNAV_CORE_DOOR_MAP_IO_H_
#define DOORNAV_CORE_DOOR_MAP_IO_H_

#include <string>

#include "core/door.h"

namespace doornav {

// Loads a `*.doors.json` and the ROS map it names (relative to the JSON).
DoorMap LoadDoorMap(const std::string& path);

// Writes `*.doors.json` atomically; the grid is not written (see SaveRosMap).
void SaveDoorMapJson(const DoorMap& door_map, const std::string& path);

}  // namespace doornav

#endif  // DOORNAV_CORE_DOOR_MAP_IO_H_
