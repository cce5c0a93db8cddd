#include "core/line_extraction.h"

#include <algorithm>
#include <cmath>

#include "core/geometry.h"

namespace doornav {

void LineExtractor::Split(int first, int last) {
  // Iterative Douglas-Peucker on points_[first..last]; vertices_ collects the
  // indices that survive.
  stack_.clear();
  stack_.emplace_back(first, last);
  vertices_.push_back(first);
  while (!stack_.empty()) {
    const auto [i, j] = stack_.back();
    stack_.pop_back();
    double worst = -1.0;
    int at = -1;
    const Segment chord{points_[i], points_[j]};
    for (int k = i + 1; k < j; ++k) {
      const double d = PointLineDistance(points_[k], chord);
      if (d > worst) {
        worst = d;
        at = k;
      }
    }
    if (at >= 0 && worst > options_.split_distance_m) {
      // Right half first on the stack so the left is handled first: vertices
      // come out in order.
      stack_.emplace_back(at, j);
      stack_.emplace_back(i, at);
    } else {
      vertices_.push_back(j);
    }
  }
}

void LineExtractor::Emit(int first, int last, std::vector<ScanSegment>* out) const {
  const int n = last - first + 1;
  if (n < options_.min_points) return;
  // Total least squares line through the points.
  double mx = 0, my = 0;
  for (int k = first; k <= last; ++k) {
    mx += points_[k].x();
    my += points_[k].y();
  }
  mx /= n;
  my /= n;
  double sxx = 0, syy = 0, sxy = 0;
  for (int k = first; k <= last; ++k) {
    const double dx = points_[k].x() - mx, dy = points_[k].y() - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  const double phi = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  const Vec2 dir(std::cos(phi), std::sin(phi));
  const Vec2 c(mx, my);
  ScanSegment s;
  s.a = c + dir * dir.dot(points_[first] - c);
  s.b = c + dir * dir.dot(points_[last] - c);
  s.points = n;
  s.first_beam = beams_[first];
  s.last_beam = beams_[last];
  if (s.length() < options_.min_length_m) return;
  out->push_back(s);
}

void LineExtractor::Extract(const LaserScan& scan, std::vector<ScanSegment>* out) {
  out->clear();
  points_.clear();
  beams_.clear();
  for (int i = 0; i < scan.size(); ++i) {
    if (!scan.IsValid(i)) continue;
    points_.push_back(scan.Endpoint(i, Pose2()));
    beams_.push_back(i);
  }
  const int n = static_cast<int>(points_.size());
  int start = 0;
  for (int k = 1; k <= n; ++k) {
    bool breaks = k == n;
    if (!breaks) {
      const double r = scan.ranges_m[beams_[k]];
      const double gap =
          std::max(options_.gap_m, options_.gap_factor * r * std::abs(scan.angle_increment_rad));
      // A missing beam in between (invalid or max range) also breaks the run.
      breaks = (points_[k] - points_[k - 1]).norm() > gap || beams_[k] - beams_[k - 1] > 2;
    }
    if (!breaks) continue;
    const int last = k - 1;
    if (last - start + 1 >= 2) {
      vertices_.clear();
      Split(start, last);
      for (size_t v = 1; v < vertices_.size(); ++v) Emit(vertices_[v - 1], vertices_[v], out);
    }
    start = k;
  }
}

}  // namespace doornav
