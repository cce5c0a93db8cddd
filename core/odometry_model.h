#ifndef DOORNAV_CORE_ODOMETRY_MODEL_H_
#define DOORNAV_CORE_ODOMETRY_MODEL_H_

#include <array>
#include <random>

#include "core/pose2.h"

namespace doornav {

// The odometry motion model of Thrun, Burgard & Fox (Probabilistic Robotics,
// Table 5.6): a motion decomposed into rot1, trans, rot2, each disturbed by
// zero-mean Gaussian noise of variance
//   rot:   alpha1 * rot^2 + alpha2 * trans^2
//   trans: alpha3 * trans^2 + alpha4 * (rot1^2 + rot2^2).
// The simulator applies it to the true motion to make odometry; the particle
// filters sample it (sample_motion_model_odometry).
struct OdometryDelta {
  double rot1 = 0.0;
  double trans = 0.0;
  double rot2 = 0.0;
};

OdometryDelta DecomposeMotion(const Pose2& from, const Pose2& to);
Pose2 ApplyDelta(const Pose2& pose, const OdometryDelta& d);
OdometryDelta SampleNoisyDelta(const OdometryDelta& d, const std::array<double, 4>& alpha,
                               std::mt19937_64* rng);

}  // namespace doornav

#endif  // DOORNAV_CORE_ODOMETRY_MODEL_H_
