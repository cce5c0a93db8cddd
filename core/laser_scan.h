#ifndef DOORNAV_CORE_LASER_SCAN_H_
#define DOORNAV_CORE_LASER_SCAN_H_

#include <cmath>
#include <vector>

#include "core/pose2.h"

namespace doornav {

// One planar laser scan in the laser frame. Beam i points along
// angle_min_rad + i * angle_increment_rad. A reading is valid when it is
// finite and inside [range_min_m, range_max_m); readings at or beyond
// range_max_m are max-range readings (no return). NaN, inf, negative and
// too-short readings are invalid and never used.
struct LaserScan {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 30.0;
  std::vector<float> ranges_m;

  int size() const { return static_cast<int>(ranges_m.size()); }
  double BeamAngle(int i) const { return angle_min_rad + i * angle_increment_rad; }

  // A usable return from an obstacle.
  // A reading that hit something: finite, positive, inside [range_min,
  // range_max), on a beam whose angle is finite (a scan with NaN angles has
  // no valid beams at all).
  bool IsValid(int i) const {
    const float r = ranges_m[i];
    return std::isfinite(r) && r >= range_min_m && r > 0.0f && r < range_max_m &&
           std::isfinite(angle_min_rad + angle_increment_rad);
  }
  // A finite reading at or past the maximum range: the beam saw nothing.
  bool IsMaxRange(int i) const {
    const float r = ranges_m[i];
    return std::isfinite(r) && r >= range_max_m;
  }

  // Endpoint of beam i, mapped by frame_T_laser into `frame`.
  Vec2 Endpoint(int i, const Pose2& frame_T_laser) const {
    const double a = BeamAngle(i);
    const double r = ranges_m[i];
    return frame_T_laser * Vec2(r * std::cos(a), r * std::sin(a));
  }

  // Endpoints of all valid beams in `frame`; `out` is reused, not reallocated
  // once it has grown, so this can run per scan without allocating.
  void ValidEndpoints(const Pose2& frame_T_laser, std::vector<Vec2>* out) const;
};

}  // namespace doornav

#endif  // DOORNAV_CORE_LASER_SCAN_H_
