#ifndef DOORNAV_CORE_JSON_IO_H_
#define DOORNAV_CORE_JSON_IO_H_

// JSON conversion at the I/O edge. Every reader takes `where`, a prefix such
// as "maps/corridor.scenario.json: doors[2]", so that an error names the file
// and the key: "maps/corridor.scenario.json: doors[2].length: must be > 0".

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/door.h"
#include "core/pose2.h"

namespace doornav::json_io {

using nlohmann::json;

// Parses JSON text; throws InputError "file: not valid JSON: ..." on failure.
json Parse(const std::string& text, const std::string& file);
// Reads and parses a JSON file.
json ParseFile(const std::string& path);

std::string Key(const std::string& where, const std::string& key);

// The member `key` of `obj`; throws "where.key: missing" when absent.
const json& Require(const json& obj, const std::string& key, const std::string& where);

double Number(const json& value, const std::string& where);
double Number(const json& obj, const std::string& key, const std::string& where,
              std::optional<double> fallback);
std::string String(const json& obj, const std::string& key, const std::string& where,
                   std::optional<std::string> fallback = std::nullopt);
Vec2 Point(const json& value, const std::string& where);
Pose2 PoseValue(const json& value, const std::string& where);

// A Door from its DESIGN.md JSON object; validates length > 0 and
// opening_range min < max.
Door DoorFromJson(const json& j, const std::string& where);
json DoorToJson(const Door& door);

json PoseToJson(const Pose2& p);

}  // namespace doornav::json_io

#endif  // DOORNAV_CORE_JSON_IO_H_
