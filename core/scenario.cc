#include "core/scenario.h"

#include <set>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_io.h"

namespace doornav {
namespace {

using json_io::json;
using json_io::Key;
using json_io::Number;

std::string Index(const std::string& where, size_t i) {
  return where + "[" + std::to_string(i) + "]";
}

const json* Find(const json& obj, const std::string& key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json& Array(const json& value, const std::string& where) {
  if (!value.is_array()) throw InputError(where + ": must be an array");
  return value;
}

void RequirePositive(double v, const std::string& where) {
  if (!(v > 0.0)) throw InputError(where + ": must be > 0 (got " + std::to_string(v) + ")");
}

void RequireFraction(double v, const std::string& where) {
  if (!(v >= 0.0 && v <= 1.0)) {
    throw InputError(where + ": must lie in [0, 1] (got " + std::to_string(v) + ")");
  }
}

std::vector<Vec2> Points(const json& value, const std::string& where) {
  std::vector<Vec2> out;
  for (size_t i = 0; i < Array(value, where).size(); ++i) {
    out.push_back(json_io::Point(value[i], Index(where, i)));
  }
  return out;
}

ScenarioDoor ParseDoor(const json& j, const std::string& where) {
  ScenarioDoor sd;
  sd.door = json_io::DoorFromJson(j, where);
  sd.angle_rad = Number(j, "angle", where, 0.0);
  if (const json* schedule = Find(j, "schedule")) {
    const std::string w = Key(where, "schedule");
    double last_t = -1e300;
    for (size_t i = 0; i < Array(*schedule, w).size(); ++i) {
      const json& step = (*schedule)[i];
      const std::string ws = Index(w, i);
      if (!step.is_array() || step.size() != 2) throw InputError(ws + ": must be [t, angle]");
      const double t = Number(step[0], ws + "[0]");
      const double a = Number(step[1], ws + "[1]");
      if (t < last_t) throw InputError(ws + ": times must not decrease");
      last_t = t;
      sd.schedule.emplace_back(t, a);
    }
    // A step at t <= 0 sets the starting angle.
    for (const auto& [t, a] : sd.schedule) {
      if (t <= 0.0) sd.angle_rad = a;
    }
  }
  const double lo = sd.door.opening_min_rad - 1e-9, hi = sd.door.opening_max_rad + 1e-9;
  auto check = [&](double a, const std::string& w) {
    if (a < lo || a > hi) {
      throw InputError(w + ": angle " + std::to_string(a) + " is outside opening_range");
    }
  };
  check(sd.angle_rad, Key(where, "angle"));
  for (size_t i = 0; i < sd.schedule.size(); ++i) {
    check(sd.schedule[i].second, Index(Key(where, "schedule"), i));
  }
  return sd;
}

}  // namespace

std::vector<Door> Scenario::DoorGeometry() const {
  std::vector<Door> out;
  for (const ScenarioDoor& d : doors) out.push_back(d.door);
  return out;
}

Scenario ParseScenario(const std::string& text, const std::string& file) {
  const json j = json_io::Parse(text, file);
  const std::string root = file + ":";
  if (!j.is_object()) throw InputError(file + ": must be a JSON object");

  Scenario s;
  s.file = file;
  s.name = json_io::String(j, "name", root, std::string());
  s.map_file = ResolveRelative(file, json_io::String(j, "map", root));

  if (const json* doors = Find(j, "doors")) {
    std::set<std::string> ids;
    for (size_t i = 0; i < Array(*doors, file + ": doors").size(); ++i) {
      const std::string w = Index(file + ": doors", i);
      s.doors.push_back(ParseDoor((*doors)[i], w));
      if (!ids.insert(s.doors.back().door.id).second) {
        throw InputError(w + ".id: duplicate id '" + s.doors.back().door.id + "'");
      }
    }
  }

  const json& robot = json_io::Require(j, "robot", root);
  const std::string wr = file + ": robot";
  s.robot.start = json_io::PoseValue(json_io::Require(robot, "start", wr), Key(wr, "start"));
  s.robot.radius_m = Number(robot, "radius", wr, s.robot.radius_m);
  RequirePositive(s.robot.radius_m, Key(wr, "radius"));
  s.robot.speed_mps = Number(robot, "speed", wr, s.robot.speed_mps);
  RequirePositive(s.robot.speed_mps, Key(wr, "speed"));

  const json* route = Find(j, "route");
  const json* goals = Find(j, "goals");
  if (!route && !goals) throw InputError(file + ": route: missing (give 'route' or 'goals')");
  if (route) s.route = Points(*route, file + ": route");
  if (goals) {
    const std::string w = file + ": goals";
    for (size_t i = 0; i < Array(*goals, w).size(); ++i) {
      s.goals.push_back(json_io::PoseValue((*goals)[i], Index(w, i)));
    }
  }
  if (s.route.empty() && s.goals.empty()) {
    throw InputError(file + ": route: must hold at least one waypoint (or give 'goals')");
  }

  if (const json* laser = Find(j, "laser")) {
    const std::string w = file + ": laser";
    LaserConfig& l = s.laser;
    l.fov_rad = Number(*laser, "fov", w, l.fov_rad);
    if (!(l.fov_rad > 0.0 && l.fov_rad <= 2.0 * M_PI)) {
      throw InputError(Key(w, "fov") + ": must lie in (0, 2 pi]");
    }
    const double beams = Number(*laser, "beams", w, l.beams);
    if (beams < 1 || beams > 100000 || beams != static_cast<int>(beams)) {
      throw InputError(Key(w, "beams") + ": must be a whole number in [1, 100000]");
    }
    l.beams = static_cast<int>(beams);
    l.max_range_m = Number(*laser, "max_range", w, l.max_range_m);
    RequirePositive(l.max_range_m, Key(w, "max_range"));
    l.sigma_m = Number(*laser, "sigma", w, l.sigma_m);
    if (l.sigma_m < 0.0) throw InputError(Key(w, "sigma") + ": must be >= 0");
    l.short_rate = Number(*laser, "short_rate", w, l.short_rate);
    RequireFraction(l.short_rate, Key(w, "short_rate"));
    l.dropout_rate = Number(*laser, "dropout_rate", w, l.dropout_rate);
    RequireFraction(l.dropout_rate, Key(w, "dropout_rate"));
    l.rate_hz = Number(*laser, "rate_hz", w, l.rate_hz);
    RequirePositive(l.rate_hz, Key(w, "rate_hz"));
    if (const json* mount = Find(*laser, "mount")) {
      l.mount = json_io::PoseValue(*mount, Key(w, "mount"));
    }
  }

  if (const json* noise = Find(j, "odometry_noise")) {
    const std::string w = file + ": odometry_noise";
    if (!noise->is_array() || noise->size() != 4) {
      throw InputError(w + ": must be [alpha1, alpha2, alpha3, alpha4]");
    }
    for (int i = 0; i < 4; ++i) {
      s.odometry_noise[i] = Number((*noise)[i], Index(w, i));
      if (s.odometry_noise[i] < 0.0) throw InputError(Index(w, i) + ": must be >= 0");
    }
  }

  if (const json* people = Find(j, "people")) {
    const std::string w = file + ": people";
    for (size_t i = 0; i < Array(*people, w).size(); ++i) {
      const std::string wp = Index(w, i);
      const json& pj = (*people)[i];
      Person p;
      p.radius_m = Number(pj, "radius", wp, p.radius_m);
      RequirePositive(p.radius_m, Key(wp, "radius"));
      p.speed_mps = Number(pj, "speed", wp, p.speed_mps);
      if (p.speed_mps < 0.0) throw InputError(Key(wp, "speed") + ": must be >= 0");
      p.path = Points(json_io::Require(pj, "path", wp), Key(wp, "path"));
      if (p.path.empty()) throw InputError(Key(wp, "path") + ": must hold at least one point");
      s.people.push_back(std::move(p));
    }
  }

  if (const json* seed = Find(j, "seed")) {
    if (!seed->is_number_integer() || seed->get<int64_t>() < 0) {
      throw InputError(file + ": seed: must be a non-negative integer");
    }
    s.seed = seed->get<uint64_t>();
  }
  return s;
}

Scenario LoadScenario(const std::string& path) { return ParseScenario(ReadFile(path), path); }

}  // namespace doornav
