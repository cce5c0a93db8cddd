#include "core/odometry_model.h"

#include <cmath>

namespace doornav {

OdometryDelta DecomposeMotion(const Pose2& from, const Pose2& to) {
  OdometryDelta d;
  const double dx = to.x - from.x, dy = to.y - from.y;
  d.trans = std::hypot(dx, dy);
  // As amcl: for (almost) pure rotations the first rotation is meaningless.
  d.rot1 = d.trans < 0.01 ? 0.0 : AngleDiff(std::atan2(dy, dx), from.theta);
  d.rot2 = AngleDiff(AngleDiff(to.theta, from.theta), d.rot1);
  return d;
}

Pose2 ApplyDelta(const Pose2& pose, const OdometryDelta& d) {
  const double h = pose.theta + d.rot1;
  return {pose.x + d.trans * std::cos(h), pose.y + d.trans * std::sin(h),
          NormalizeAngle(h + d.rot2)};
}

OdometryDelta SampleNoisyDelta(const OdometryDelta& d, const std::array<double, 4>& a,
                               std::mt19937_64* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double r1 = d.rot1 * d.rot1, t2 = d.trans * d.trans, r2 = d.rot2 * d.rot2;
  OdometryDelta out;
  out.rot1 = d.rot1 - std::sqrt(a[0] * r1 + a[1] * t2) * n01(*rng);
  out.trans = d.trans - std::sqrt(a[2] * t2 + a[3] * (r1 + r2)) * n01(*rng);
  out.rot2 = d.rot2 - std::sqrt(a[0] * r2 + a[1] * t2) * n01(*rng);
  return out;
}

}  // namespace doornav
