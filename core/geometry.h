#ifndef DOORNAV_CORE_GEOMETRY_H_
#define DOORNAV_CORE_GEOMETRY_H_

#include <optional>

#include "core/pose2.h"

namespace doornav {

struct Segment {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();

  double Length() const { return (b - a).norm(); }
  // Heading from a to b.
  double Heading() const { return std::atan2(b.y() - a.y(), b.x() - a.x()); }
};

// The z component of u x v: positive when v lies counter-clockwise of u.
inline double Cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

// Euclidean distance of p to the closed segment s.
double PointSegmentDistance(const Vec2& p, const Segment& s);

// Closest point of the closed segment s to p.
Vec2 ClosestPointOnSegment(const Vec2& p, const Segment& s);

// Perpendicular distance of p to the infinite line through s (s non-degenerate).
double PointLineDistance(const Vec2& p, const Segment& s);

// Intersection point of two closed segments; nullopt when they do not meet or
// are parallel (collinear overlaps report no single point).
std::optional<Vec2> SegmentIntersection(const Segment& s1, const Segment& s2);

// Distance t >= 0 along a ray origin + t * dir (dir a unit vector) to the first
// point of segment s; nullopt when the ray misses it.
std::optional<double> RaySegmentIntersection(const Vec2& origin, const Vec2& dir,
                                             const Segment& s);

// Distance t >= 0 along a ray (dir a unit vector) to a circle; nullopt on a miss.
// An origin inside the circle reports 0.
std::optional<double> RayCircleIntersection(const Vec2& origin, const Vec2& dir,
                                            const Vec2& center, double radius);

}  // namespace doornav

#endif  // DOORNAV_CORE_GEOMETRY_H_
