#include "core/json_io.h"

#include <cmath>

#include "core/error.h"
#include "core/file_util.h"

namespace doornav::json_io {

json Parse(const std::string& text, const std::string& file) {
  try {
    // Comments are allowed, so the annotated examples of DESIGN.md load as is.
    return json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    throw InputError(file + ": not valid JSON: byte " + std::to_string(e.byte));
  } catch (const json::exception& e) {
    // A number too large for a double (out_of_range 406), found by fuzzing.
    throw InputError(file + ": not valid JSON: " + e.what());
  }
}

json ParseFile(const std::string& path) { return Parse(ReadFile(path), path); }

std::string Key(const std::string& where, const std::string& key) {
  if (where.empty()) return key;
  const char last = where.back();
  if (last == ':') return where + " " + key;
  if (last == ' ') return where + key;
  return where + "." + key;
}

const json& Require(const json& obj, const std::string& key, const std::string& where) {
  if (!obj.is_object()) throw InputError(where + ": must be a JSON object");
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(Key(where, key) + ": missing");
  return *it;
}

double Number(const json& value, const std::string& where) {
  if (!value.is_number()) throw InputError(where + ": must be a number");
  const double v = value.get<double>();
  if (!std::isfinite(v)) throw InputError(where + ": must be finite");
  return v;
}

double Number(const json& obj, const std::string& key, const std::string& where,
              std::optional<double> fallback) {
  if (!obj.is_object()) throw InputError(where + ": must be a JSON object");
  const auto it = obj.find(key);
  if (it == obj.end()) {
    if (fallback) return *fallback;
    throw InputError(Key(where, key) + ": missing");
  }
  return Number(*it, Key(where, key));
}

std::string String(const json& obj, const std::string& key, const std::string& where,
                   std::optional<std::string> fallback) {
  if (!obj.is_object()) throw InputError(where + ": must be a JSON object");
  const auto it = obj.find(key);
  if (it == obj.end()) {
    if (fallback) return *fallback;
    throw InputError(Key(where, key) + ": missing");
  }
  if (!it->is_string()) throw InputError(Key(where, key) + ": must be a string");
  return it->get<std::string>();
}

Vec2 Point(const json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 2) throw InputError(where + ": must be [x, y]");
  return {Number(value[0], where + "[0]"), Number(value[1], where + "[1]")};
}

Pose2 PoseValue(const json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3) throw InputError(where + ": must be [x, y, theta]");
  return {Number(value[0], where + "[0]"), Number(value[1], where + "[1]"),
          NormalizeAngle(Number(value[2], where + "[2]"))};
}

Door DoorFromJson(const json& j, const std::string& where) {
  Door d;
  d.id = String(j, "id", where);
  if (d.id.empty()) throw InputError(Key(where, "id") + ": must not be empty");
  d.hinge = Point(Require(j, "hinge", where), Key(where, "hinge"));
  d.length_m = Number(j, "length", where, std::nullopt);
  if (!(d.length_m > 0.0)) {
    throw InputError(Key(where, "length") + ": must be > 0 (got " + std::to_string(d.length_m) +
                     ")");
  }
  d.closed_heading_rad = NormalizeAngle(Number(j, "closed_heading", where, std::nullopt));
  const json& range = Require(j, "opening_range", where);
  const std::string range_key = Key(where, "opening_range");
  if (!range.is_array() || range.size() != 2) throw InputError(range_key + ": must be [min, max]");
  d.opening_min_rad = Number(range[0], range_key + "[0]");
  d.opening_max_rad = Number(range[1], range_key + "[1]");
  if (!(d.opening_min_rad < d.opening_max_rad)) {
    throw InputError(range_key + ": min must be < max");
  }
  if (d.opening_max_rad - d.opening_min_rad > 2.0 * M_PI) {
    throw InputError(range_key + ": spans more than a full turn");
  }
  return d;
}

json DoorToJson(const Door& door) {
  return {{"id", door.id},
          {"hinge", {door.hinge.x(), door.hinge.y()}},
          {"length", door.length_m},
          {"closed_heading", door.closed_heading_rad},
          {"opening_range", {door.opening_min_rad, door.opening_max_rad}}};
}

json PoseToJson(const Pose2& p) { return json::array({p.x, p.y, p.theta}); }

}  // namespace doornav::json_io
