#ifndef DOORNAV_CORE_POSE2_H_
#define DOORNAV_CORE_POSE2_H_

#include <cmath>

#include <Eigen/Core>

namespace doornav {

using Vec2 = Eigen::Vector2d;

// Normalises an angle to (-pi, pi].
inline double NormalizeAngle(double angle_rad) {
  if (angle_rad > -M_PI && angle_rad <= M_PI) return angle_rad;
  double a = std::fmod(angle_rad + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// Signed smallest difference a - b, in (-pi, pi].
inline double AngleDiff(double a_rad, double b_rad) { return NormalizeAngle(a_rad - b_rad); }

// A rigid transform in the plane. As a pose it is `frame_T_body`: it maps points
// from the body frame into `frame`. Composition reads like the maths:
// map_T_laser = map_T_robot * robot_T_laser.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Pose2() = default;
  Pose2(double x_m, double y_m, double theta_rad) : x(x_m), y(y_m), theta(theta_rad) {}

  Vec2 translation() const { return {x, y}; }

  Pose2 operator*(const Pose2& b) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * b.x - s * b.y, y + s * b.x + c * b.y, NormalizeAngle(theta + b.theta)};
  }

  Vec2 operator*(const Vec2& p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }

  Pose2 Inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, NormalizeAngle(-theta)};
  }
};

}  // namespace doornav

#endif  // DOORNAV_CORE_POSE2_H_
