#include "core/geometry.h"

#include <algorithm>
#include <cmath>

namespace doornav {

Vec2 ClosestPointOnSegment(const Vec2& p, const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return s.a;
  const double t = std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0);
  return s.a + t * d;
}

double PointSegmentDistance(const Vec2& p, const Segment& s) {
  return (p - ClosestPointOnSegment(p, s)).norm();
}

double PointLineDistance(const Vec2& p, const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double len = d.norm();
  if (len <= 0.0) return (p - s.a).norm();
  return std::abs(Cross(d, p - s.a)) / len;
}

std::optional<Vec2> SegmentIntersection(const Segment& s1, const Segment& s2) {
  const Vec2 r = s1.b - s1.a;
  const Vec2 q = s2.b - s2.a;
  const double denom = Cross(r, q);
  if (std::abs(denom) < 1e-15) return std::nullopt;
  const Vec2 w = s2.a - s1.a;
  const double t = Cross(w, q) / denom;
  const double u = Cross(w, r) / denom;
  constexpr double kEps = 1e-12;
  if (t < -kEps || t > 1.0 + kEps || u < -kEps || u > 1.0 + kEps) return std::nullopt;
  return s1.a + t * r;
}

std::optional<double> RaySegmentIntersection(const Vec2& origin, const Vec2& dir,
                                             const Segment& s) {
  const Vec2 q = s.b - s.a;
  const double denom = Cross(dir, q);
  const Vec2 w = s.a - origin;
  if (std::abs(denom) < 1e-15) {
    // Parallel: a hit only if collinear, then at the nearer end in front.
    if (std::abs(Cross(w, dir)) > 1e-12) return std::nullopt;
    const double ta = w.dot(dir);
    const double tb = (s.b - origin).dot(dir);
    if (ta < 0.0 && tb < 0.0) return std::nullopt;
    if (ta < 0.0 || tb < 0.0) return 0.0;
    return std::min(ta, tb);
  }
  const double t = Cross(w, q) / denom;
  const double u = Cross(w, dir) / denom;
  if (t < 0.0 || u < -1e-12 || u > 1.0 + 1e-12) return std::nullopt;
  return t;
}

std::optional<double> RayCircleIntersection(const Vec2& origin, const Vec2& dir,
                                            const Vec2& center, double radius) {
  const Vec2 oc = origin - center;
  const double c = oc.squaredNorm() - radius * radius;
  if (c <= 0.0) return 0.0;
  const double b = oc.dot(dir);
  if (b > 0.0) return std::nullopt;  // Moving away from a circle we are outside of.
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  return -b - std::sqrt(disc);
}

}  // namespace doornav
