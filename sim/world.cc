#include "sim/world.h"

#include <algorithm>
#include <cmath>

namespace doornav::sim {
namespace {

double MoveToward(double from, double to, double max_step) {
  if (std::abs(to - from) <= max_step) return to;
  return from + (to > from ? max_step : -max_step);
}

}  // namespace

double DoorAngleAt(const ScenarioDoor& door, double t_s) {
  double angle = door.angle_rad;
  double target = angle;
  double t_prev = 0.0;
  for (const auto& [t_step, a_step] : door.schedule) {
    if (t_step <= 0.0) continue;  // folded into angle_rad by the loader
    if (t_step > t_s) break;
    angle = MoveToward(angle, target, (t_step - t_prev) * kSwingRateRadPerS);
    t_prev = t_step;
    target = a_step;
  }
  return MoveToward(angle, target, std::max(0.0, t_s - t_prev) * kSwingRateRadPerS);
}

Vec2 PersonPositionAt(const Person& person, double t_s) {
  const std::vector<Vec2>& path = person.path;
  if (path.size() < 2 || person.speed_mps <= 0.0) return path.front();
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  if (length <= 0.0) return path.front();
  // Out and back: a period of twice the path length.
  double s = std::fmod(person.speed_mps * std::max(0.0, t_s), 2.0 * length);
  if (s > length) s = 2.0 * length - s;
  for (size_t i = 1; i < path.size(); ++i) {
    const double seg = (path[i] - path[i - 1]).norm();
    if (s <= seg && seg > 0) return path[i - 1] + (path[i] - path[i - 1]) * (s / seg);
    s -= seg;
  }
  return path.back();
}

World::World(const Scenario& scenario) : doors_(scenario.doors), people_(scenario.people) {
  angles_.resize(doors_.size());
  obstacles_.leaves.resize(doors_.size());
  obstacles_.people.resize(people_.size());
  SetTime(0.0);
}

void World::SetTime(double t_s) {
  t_s_ = t_s;
  for (size_t i = 0; i < doors_.size(); ++i) {
    angles_[i] = DoorAngleAt(doors_[i], t_s);
    obstacles_.leaves[i] = doors_[i].door.Leaf(angles_[i]);
  }
  for (size_t i = 0; i < people_.size(); ++i) {
    obstacles_.people[i] = {PersonPositionAt(people_[i], t_s), people_[i].radius_m};
  }
}

void World::CommandDoor(int index, double angle_rad) {
  ScenarioDoor& d = doors_[index];
  const double a = std::clamp(angle_rad, d.door.opening_min_rad, d.door.opening_max_rad);
  // The command overrides the schedule: the door holds its present angle and
  // swings from "now" toward the commanded one. (Times before now are not
  // replayed after this, so the history is not kept.)
  const double now = std::max(t_s_, 1e-9);
  d.angle_rad = DoorAngleAt(d, now);
  d.schedule.assign(1, {now, a});
  SetTime(t_s_);
}

}  // namespace doornav::sim
