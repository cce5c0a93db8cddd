#ifndef DOORNAV_SERVER_VIEWS_H_
#define DOORNAV_SERVER_VIEWS_H_

// JSON and PNG views of session snapshots, one function per route.

#include <nlohmann/json.hpp>
#include <string>

#include "core/occupancy_grid.h"
#include "localization/likelihood_field.h"
#include "navigation/session.h"

namespace doornav::server {

using nlohmann::json;

json PoseJson(const navigation::SessionSnapshot& s);
json DoorsJson(const navigation::SessionSnapshot& s);
json PathJson(const navigation::SessionSnapshot& s);
json ParticlesJson(const navigation::SessionSnapshot& s, size_t max);
json MapJson(const OccupancyGrid& grid, const std::string& name);
json PlanJson(const planning::PlanResult& r);

// Open-RMF DoorState messages (rmf_door_msgs): closed 0, moving 1, open 2,
// unknown 4 for a door the filter has never seen.
json RmfDoors(const navigation::SessionSnapshot& s);

// The static map as PNG; with doors, each leaf at its estimated angle.
std::string MapPng(const OccupancyGrid& grid, const navigation::SessionSnapshot* s, bool doors);
// The likelihood field of the static map with the doors at their estimated
// angles (the paper's Fig. 4, bottom): bright where an endpoint is likely.
std::string LikelihoodPng(const OccupancyGrid& grid, const localization::LikelihoodField& field,
                          const navigation::SessionSnapshot& s);

// ISO 8601 UTC with milliseconds, for VDA 5050 timestamps.
std::string IsoTimestampNow();

}  // namespace doornav::server

#endif  // DOORNAV_SERVER_VIEWS_H_
