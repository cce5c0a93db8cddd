#include "core/door_map_io.h"

#include <set>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_io.h"
#include "core/ros_map.h"

namespace doornav {

DoorMap LoadDoorMap(const std::string& path) {
  using namespace json_io;
  const json j = ParseFile(path);
  const std::string where = path + ":";
  if (!j.is_object()) throw InputError(path + ": must be a JSON object");
  DoorMap dm;
  dm.map_file = String(j, "map", where);
  const json& doors = Require(j, "doors", where);
  if (!doors.is_array()) throw InputError(path + ": doors: must be an array");
  std::set<std::string> ids;
  for (size_t i = 0; i < doors.size(); ++i) {
    const std::string w = path + ": doors[" + std::to_string(i) + "]";
    Door d = DoorFromJson(doors[i], w);
    if (!ids.insert(d.id).second) throw InputError(w + ".id: duplicate id '" + d.id + "'");
    dm.doors.push_back(std::move(d));
  }
  dm.grid = LoadRosMap(ResolveRelative(path, dm.map_file)).grid;
  return dm;
}

void SaveDoorMapJson(const DoorMap& door_map, const std::string& path) {
  nlohmann::json doors = nlohmann::json::array();
  for (const Door& d : door_map.doors) doors.push_back(json_io::DoorToJson(d));
  const nlohmann::json j = {{"map", door_map.map_file}, {"doors", doors}};
  WriteFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace doornav
