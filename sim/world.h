#ifndef DOORNAV_SIM_WORLD_H_
#define DOORNAV_SIM_WORLD_H_

#include <vector>

#include "core/scenario.h"
#include "sim/laser_sim.h"

namespace doornav::sim {

// The true opening angle of a scenario door at time t: its starting angle,
// then each schedule step from its time on swings the leaf toward the step's
// angle at kSwingRateRadPerS and holds it there.
double DoorAngleAt(const ScenarioDoor& door, double t_s);

// Where a person walking their path to its end and back (repeatedly) is at t.
Vec2 PersonPositionAt(const Person& person, double t_s);

// The doors and people of a scenario over time. Door angles can be overridden
// at run time (the server's POST /api/doors/{id}): from that moment the door
// swings to the new angle as a scheduled step would.
class World {
 public:
  explicit World(const Scenario& scenario);

  void SetTime(double t_s);
  double time() const { return t_s_; }

  // Commands door `index` to swing to `angle_rad` from now on (clamped to its
  // opening range).
  void CommandDoor(int index, double angle_rad);

  const std::vector<ScenarioDoor>& doors() const { return doors_; }
  const std::vector<double>& door_angles() const { return angles_; }
  const DynamicObstacles& obstacles() const { return obstacles_; }

 private:
  std::vector<ScenarioDoor> doors_;
  std::vector<Person> people_;
  std::vector<double> angles_;
  DynamicObstacles obstacles_;
  double t_s_ = 0.0;
};

}  // namespace doornav::sim

#endif  // DOORNAV_SIM_WORLD_H_
