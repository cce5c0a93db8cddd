#include "core/laser_scan.h"

namespace doornav {

void LaserScan::ValidEndpoints(const Pose2& frame_T_laser, std::vector<Vec2>* out) const {
  out->clear();
  for (int i = 0; i < size(); ++i) {
    if (IsValid(i)) out->push_back(Endpoint(i, frame_T_laser));
  }
}

}  // namespace doornav
