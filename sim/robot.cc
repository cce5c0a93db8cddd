#include "sim/robot.h"

#include <algorithm>
#include <cmath>

namespace doornav::sim {

Pose2 IntegrateUnicycle(const Pose2& pose, double v, double w, double dt) {
  if (std::abs(w) < 1e-9) {
    return {pose.x + v * dt * std::cos(pose.theta), pose.y + v * dt * std::sin(pose.theta),
            pose.theta};
  }
  const double th1 = pose.theta + w * dt;
  const double r = v / w;
  return {pose.x + r * (std::sin(th1) - std::sin(pose.theta)),
          pose.y - r * (std::cos(th1) - std::cos(pose.theta)), NormalizeAngle(th1)};
}

CollisionChecker::CollisionChecker(const OccupancyGrid& grid)
    : grid_(grid), occupied_(OccupiedMask(grid)) {}

bool CollisionChecker::CollidesWithGrid(const Vec2& c, double radius) const {
  const double res = grid_.resolution();
  const CellIndex lo = grid_.WorldToCell(c - Vec2(radius, radius));
  const CellIndex hi = grid_.WorldToCell(c + Vec2(radius, radius));
  for (int y = std::max(lo.y, 0); y <= std::min(hi.y, grid_.height() - 1); ++y) {
    for (int x = std::max(lo.x, 0); x <= std::min(hi.x, grid_.width() - 1); ++x) {
      if (!occupied_[static_cast<size_t>(y) * grid_.width() + x]) continue;
      // Distance from the disc centre to the cell square.
      const Vec2 cmin = grid_.origin().translation() + Vec2(x * res, y * res);
      const double dx = std::max({cmin.x() - c.x(), 0.0, c.x() - (cmin.x() + res)});
      const double dy = std::max({cmin.y() - c.y(), 0.0, c.y() - (cmin.y() + res)});
      if (dx * dx + dy * dy < radius * radius) return true;
    }
  }
  return false;
}

bool CollisionChecker::Collides(const Vec2& c, double radius,
                                const DynamicObstacles& obstacles) const {
  if (CollidesWithGrid(c, radius)) return true;
  for (const Segment& leaf : obstacles.leaves) {
    if (PointSegmentDistance(c, leaf) < radius + kLeafThicknessM / 2) return true;
  }
  for (const Circle& p : obstacles.people) {
    if ((p.center - c).norm() < radius + p.radius_m) return true;
  }
  return false;
}

RouteFollower::RouteFollower(std::vector<Vec2> waypoints, double speed_mps,
                             const RouteFollowerOptions& options)
    : waypoints_(std::move(waypoints)), speed_mps_(speed_mps), options_(options) {
  done_ = waypoints_.empty();
}

void RouteFollower::Reset(std::vector<Vec2> waypoints) {
  waypoints_ = std::move(waypoints);
  segment_ = 0;
  done_ = waypoints_.empty();
}

std::pair<double, double> RouteFollower::Command(const Pose2& pose) {
  if (done_) return {0.0, 0.0};
  const Vec2 p = pose.translation();
  const Vec2& goal = waypoints_.back();
  // Advance along the path: the segment whose end is still ahead.
  if (waypoints_.size() > 1) {
    while (segment_ + 1 < waypoints_.size() - 1) {
      const Vec2& a = waypoints_[segment_];
      const Vec2& b = waypoints_[segment_ + 1];
      const Vec2 ab = b - a;
      const double t = ab.squaredNorm() > 0 ? (p - a).dot(ab) / ab.squaredNorm() : 1.0;
      if (t < 1.0 && (b - p).norm() > options_.lookahead_m) break;
      ++segment_;
    }
  }
  // The goal counts as reached only on the last segment: a route may pass
  // its own end point earlier (there and back).
  const bool last_segment = waypoints_.size() == 1 || segment_ + 2 >= waypoints_.size();
  if (last_segment && (goal - p).norm() < options_.goal_tolerance_m) {
    done_ = true;
    return {0.0, 0.0};
  }
  // The lookahead point: walk the path from the projection of p.
  Vec2 target = goal;
  if (waypoints_.size() > 1) {
    double remaining = options_.lookahead_m;
    Vec2 from = ClosestPointOnSegment(p, {waypoints_[segment_], waypoints_[segment_ + 1]});
    target = from;
    for (size_t i = segment_ + 1; i < waypoints_.size(); ++i) {
      const double seg = (waypoints_[i] - from).norm();
      if (seg >= remaining) {
        target = from + (waypoints_[i] - from) * (remaining / seg);
        remaining = 0;
        break;
      }
      remaining -= seg;
      from = waypoints_[i];
      target = from;
    }
  }
  const Vec2 to = target - p;
  const double dist = to.norm();
  const double alpha = AngleDiff(std::atan2(to.y(), to.x()), pose.theta);
  const double to_goal = (goal - p).norm();
  if (std::abs(alpha) > options_.turn_in_place_rad) {
    const double w = std::clamp(2.0 * alpha, -options_.max_angular_radps, options_.max_angular_radps);
    return {0.0, w};
  }
  // Slow down on the last half metre and in sharp curves.
  double v = speed_mps_ * std::min(1.0, to_goal / 0.5 + 0.2) * std::cos(alpha);
  v = std::max(v, 0.05);
  double w = dist > 1e-6 ? 2.0 * v * std::sin(alpha) / std::max(dist, 0.2) : 0.0;
  if (std::abs(w) > options_.max_angular_radps) {
    v *= options_.max_angular_radps / std::abs(w);
    w = std::clamp(w, -options_.max_angular_radps, options_.max_angular_radps);
  }
  return {v, w};
}

}  // namespace doornav::sim
