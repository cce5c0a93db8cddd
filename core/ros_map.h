#ifndef DOORNAV_CORE_ROS_MAP_H_
#define DOORNAV_CORE_ROS_MAP_H_

#include <string>

#include "core/occupancy_grid.h"

namespace doornav {

// How image pixels become occupancy, as in ROS map_server.
enum class MapMode { kTrinary, kScale, kRaw };

const char* MapModeName(MapMode m);

// The fields of a ROS map YAML.
struct RosMapInfo {
  std::string image;  // as written in the YAML (relative to it, or absolute)
  double resolution_m = 0.05;
  Pose2 origin;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

struct RosMap {
  RosMapInfo info;
  OccupancyGrid grid;
};

// Loads a map_server YAML and its image (PGM P5 or P2; PNG also works).
// Pixels follow map_server: p = (255 - v) / 255 (v / 255 with negate, channels
// averaged for colour images); trinary: p > occupied_thresh is occupied,
// p < free_thresh free, else unknown; scale: the same, but values in between
// keep their probability; raw: v in 0..100 is the occupancy in percent, other
// values are unknown. Throws InputError naming the file and the key.
RosMap LoadRosMap(const std::string& yaml_path);

// Options for SaveRosMap.
struct RosMapSaveOptions {
  MapMode mode = MapMode::kTrinary;
  bool negate = false;
  bool ascii_pgm = false;  // P2 instead of P5
};

// Writes NAME.yaml and the PGM next to it (named after the YAML: NAME.pgm),
// each atomically. Trinary pixels are map_saver's: 0 occupied, 254 free, 205
// unknown. Loading what this saved gives back an identical grid.
void SaveRosMap(const OccupancyGrid& grid, const std::string& yaml_path,
                const RosMapSaveOptions& options = {});

}  // namespace doornav

#endif  // DOORNAV_CORE_ROS_MAP_H_
