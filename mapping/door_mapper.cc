#include "mapping/door_mapper.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/geometry.h"

namespace doornav::mapping {
namespace {

constexpr uint8_t kTransient = 1, kSeenOccupied = 2, kReported = 4;

// Visits the cells a segment passes through, from `a`'s cell to `b`'s cell
// (Amanatides & Woo 1987); `last` says whether b's own cell is visited.
template <typename Visit>
void Traverse(const OccupancyGrid& g, const Vec2& a, const Vec2& b, bool last, const Visit& visit) {
  const double res = g.resolution();
  double x = (a.x() - g.origin().x) / res, y = (a.y() - g.origin().y) / res;
  const double ex = (b.x() - g.origin().x) / res, ey = (b.y() - g.origin().y) / res;
  int cx = static_cast<int>(std::floor(x)), cy = static_cast<int>(std::floor(y));
  const int tx = static_cast<int>(std::floor(ex)), ty = static_cast<int>(std::floor(ey));
  const double dx = ex - x, dy = ey - y;
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double inv_x = std::abs(dx) > 1e-12 ? 1.0 / std::abs(dx) : 1e30;
  const double inv_y = std::abs(dy) > 1e-12 ? 1.0 / std::abs(dy) : 1e30;
  double t_x = (dx > 0 ? (cx + 1 - x) : (x - cx)) * inv_x;
  double t_y = (dy > 0 ? (cy + 1 - y) : (y - cy)) * inv_y;
  const int steps = std::abs(tx - cx) + std::abs(ty - cy);
  for (int i = 0; i <= steps; ++i) {
    const bool is_last = cx == tx && cy == ty;
    if (is_last && !last) return;
    if (cx >= 0 && cy >= 0 && cx < g.width() && cy < g.height()) visit(cy * g.width() + cx);
    if (is_last) return;
    if (t_x < t_y) {
      t_x += inv_x;
      cx += sx;
    } else {
      t_y += inv_y;
      cy += sy;
    }
  }
}

double Prob(float l) { return 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(l))); }

}  // namespace

DoorMapper::DoorMapper(const Vec2& min_corner, const Vec2& max_corner, const MapperOptions& options)
    : options_(options),
      grid_(std::max(1, static_cast<int>(std::ceil((max_corner.x() - min_corner.x()) / options.resolution_m))),
            std::max(1, static_cast<int>(std::ceil((max_corner.y() - min_corner.y()) / options.resolution_m))),
            options.resolution_m, Pose2(min_corner.x(), min_corner.y(), 0.0)),
      rng_(options.seed) {
  const size_t n = static_cast<size_t>(grid_.width()) * grid_.height();
  flags_.assign(n, 0);
  sum_x_.assign(n, 0.0f);
  sum_y_.assign(n, 0.0f);
  hits_.assign(n, 0);
}

void DoorMapper::UpdateCell(int i, float delta, std::vector<int>* went_low) {
  const float before = grid_.log_odds(i);
  const float after = std::clamp(before + delta, static_cast<float>(-options_.clamp_log_odds),
                                 static_cast<float>(options_.clamp_log_odds));
  grid_.set_log_odds(i, after);
  const double p = Prob(after);
  if (p > options_.high_probability) {
    flags_[i] |= kSeenOccupied;
    flags_[i] &= ~kReported;
  } else if (p < options_.low_probability && Prob(before) >= options_.low_probability) {
    went_low->push_back(i);
  }
}

void DoorMapper::AddScan(const Pose2& map_T_laser_in, const LaserScan& scan) {
  Pose2 map_T_laser = map_T_laser_in;
  if (options_.pose_noise_xy_m > 0 || options_.pose_noise_theta_rad > 0) {
    std::normal_distribution<double> n(0.0, 1.0);
    map_T_laser.x += options_.pose_noise_xy_m * n(rng_);
    map_T_laser.y += options_.pose_noise_xy_m * n(rng_);
    map_T_laser.theta = NormalizeAngle(map_T_laser.theta + options_.pose_noise_theta_rad * n(rng_));
  }
  const int scan_index = stats_.scans++;
  const Vec2 origin = map_T_laser.translation();
  std::vector<Vec2> dynamic;
  std::vector<int> went_low;
  const float hit = static_cast<float>(options_.hit_log_odds);
  const float miss = static_cast<float>(options_.miss_log_odds);
  for (int b = 0; b < scan.size(); ++b) {
    if (scan.IsMaxRange(b)) {
      const double a = map_T_laser.theta + scan.BeamAngle(b);
      const Vec2 end = origin + std::min(options_.max_range_clear_m, scan.range_max_m) *
                                    Vec2(std::cos(a), std::sin(a));
      Traverse(grid_, origin, end, true, [&](int i) { UpdateCell(i, miss, &went_low); });
      continue;
    }
    if (!scan.IsValid(b)) continue;
    const Vec2 e = scan.Endpoint(b, map_T_laser);
    // A return marks the cell just beyond the surface it came from (half a
    // cell along the beam): an endpoint on a wall face belongs to the wall.
    const Vec2 along = (e - origin).normalized();
    const CellIndex c = grid_.WorldToCell(e + 0.5 * grid_.resolution() * along);
    // The free space the beam crossed is cleared either way.
    Traverse(grid_, origin, e, false, [&](int i) { UpdateCell(i, miss, &went_low); });
    if (!grid_.InBounds(c)) continue;
    const int i = grid_.Index(c);
    if (flags_[i] & kTransient) {
      // A measurement in a cell once seen free: a dynamic object (Fig. 2a).
      // It does not update the grid.
      dynamic.push_back(e);
      ++stats_.dynamic_points;
      continue;
    }
    UpdateCell(i, hit, &went_low);
    sum_x_[i] += static_cast<float>(e.x());
    sum_y_[i] += static_cast<float>(e.y());
    if (hits_[i] < 65535) ++hits_[i];
  }
  // Cells that fell low: transient if their neighbourhood is low too;
  // seen-occupied ones add their mean point to the second dynamic set.
  for (int i : went_low) {
    if (Prob(grid_.log_odds(i)) >= options_.low_probability) continue;
    const int cx = i % grid_.width(), cy = i / grid_.width();
    bool low = true;
    for (int dy = -1; dy <= 1 && low; ++dy) {
      for (int dx = -1; dx <= 1 && low; ++dx) {
        const CellIndex n{cx + dx, cy + dy};
        if (grid_.InBounds(n) && Prob(grid_.log_odds(n)) >= options_.low_probability) low = false;
      }
    }
    if (low) flags_[i] |= kTransient;
    if ((flags_[i] & kSeenOccupied) && !(flags_[i] & kReported) && hits_[i] > 0) {
      flags_[i] |= kReported;
      freed_.emplace_back(Vec2(sum_x_[i] / hits_[i], sum_y_[i] / hits_[i]), scan_index);
      ++stats_.freed_points;
    }
  }
  FindLines(dynamic, scan_index);
  if (options_.use_scan_segments) {
    std::vector<ScanSegment> segs;
    extractor_.Extract(scan, &segs);
    for (const ScanSegment& sg : segs) {
      const double len = sg.length();
      if (len < options_.leaf_min_m || len > options_.leaf_max_m) continue;
      scan_segments_.push_back({map_T_laser * sg.a, map_T_laser * sg.b, scan_index});
    }
  }
  // The freed set: points of the last freed_window_scans scans.
  freed_.erase(std::remove_if(freed_.begin(), freed_.end(),
                              [&](const auto& f) { return scan_index - f.second > options_.freed_window_scans; }),
               freed_.end());
  if (!freed_.empty()) {
    std::vector<Vec2> pts;
    for (const auto& f : freed_) pts.push_back(f.first);
    const size_t before = candidates_.size();
    FindLines(pts, scan_index);
    if (candidates_.size() > before) freed_.clear();  // used: do not find it again
  }
}

void DoorMapper::FindLines(const std::vector<Vec2>& points, int scan) {
  const int n = static_cast<int>(points.size());
  if (n < options_.min_cluster_points) return;
  // Eq. (1): single-linkage clusters of points closer than eps.
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const double eps2 = options_.cluster_eps_m * options_.cluster_eps_m;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if ((points[i] - points[j]).squaredNorm() < eps2) parent[find(i)] = find(j);
    }
  }
  std::vector<std::vector<int>> clusters(n);
  for (int i = 0; i < n; ++i) clusters[find(i)].push_back(i);
  for (const std::vector<int>& c : clusters) {
    if (static_cast<int>(c.size()) < options_.min_cluster_points) continue;
    // Eq. (2): every point pair farther apart than delta is a candidate line.
    double longest = 0.0;
    Vec2 ref_dir = Vec2::Zero();
    Vec2 dir_sum = Vec2::Zero();
    double lo = 0.0, hi = 0.0;  // signed angles of the lines to the first
    int lines = 0;
    for (size_t i = 0; i < c.size(); ++i) {
      for (size_t j = i + 1; j < c.size(); ++j) {
        Vec2 d = points[c[j]] - points[c[i]];
        const double len = d.norm();
        if (len <= options_.min_line_m) continue;
        d /= len;
        if (lines == 0) ref_dir = d;
        if (d.dot(ref_dir) < 0) d = -d;  // lines have no direction
        const double a = std::atan2(ref_dir.x() * d.y() - ref_dir.y() * d.x(), ref_dir.dot(d));
        lo = std::min(lo, a);
        hi = std::max(hi, a);
        dir_sum += d;
        longest = std::max(longest, len);
        ++lines;
      }
    }
    // A non-line object: the largest angle between two of its lines exceeds
    // the threshold.
    if (lines == 0 || hi - lo > options_.max_line_angle_rad) continue;
    if (longest < options_.leaf_min_m || longest > options_.leaf_max_m) continue;
    // The mean line segment, with the length of the longest.
    const Vec2 u = dir_sum.normalized();
    Vec2 centre = Vec2::Zero();
    for (int i : c) centre += points[i];
    centre /= static_cast<double>(c.size());
    candidates_.push_back({centre - 0.5 * longest * u, centre + 0.5 * longest * u, scan});
    ++stats_.leaf_candidates;
  }
}

bool DoorMapper::IsWallPiece(const Vec2& hinge_end, const Vec2& far_end) const {
  // A polygon edge that is a piece of a wall: the wall goes on past its far
  // end. A leaf ends in free space (the leaf's own cells may be mapped).
  const Vec2 u = (far_end - hinge_end).normalized();
  int occupied = 0, seen = 0;
  for (double s = 0.1; s <= 0.3; s += grid_.resolution()) {
    const CellState st = grid_.StateAt(far_end + s * u);
    occupied += st == CellState::kOccupied;
    seen += st != CellState::kUnknown;
  }
  return seen > 0 && occupied * 2 >= seen;
}

double DoorMapper::ClosedScore(const Vec2& hinge, double heading, double length) const {
  // A closed leaf lines up with its wall: the wall continues behind the hinge
  // and the frame stands just past the free end. Count occupied cells there.
  const Vec2 u(std::cos(heading), std::sin(heading));
  int score = 0;
  for (double s = 0.1; s <= 0.4; s += grid_.resolution()) {
    score += grid_.StateAt(hinge - s * u) == CellState::kOccupied;
    score += grid_.StateAt(hinge + (length + s) * u) == CellState::kOccupied;
  }
  return score;
}

std::vector<Door> DoorMapper::ExtractDoors() const {
  // Hinges: end points of two candidates that meet, the candidates at
  // distinguishable angles (Fig. 2c).
  struct Hinge {
    Vec2 p;
    std::vector<double> headings;
    std::vector<double> lengths;
  };
  std::vector<Hinge> hinges;
  const size_t n = candidates_.size();
  const double m = options_.hinge_match_m;
  // Pairs: two dynamic candidates, or (when enabled) a dynamic candidate and
  // a scan segment. Every door has at least one dynamic candidate: walls,
  // which never move, never become doors.
  std::vector<LeafCandidate> others = candidates_;
  if (options_.use_scan_segments) others.insert(others.end(), scan_segments_.begin(), scan_segments_.end());
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < others.size(); ++j) {
      const LeafCandidate& ci = candidates_[i];
      const LeafCandidate& cj = others[j];
      for (const Vec2* ei : {&ci.a, &ci.b}) {
        for (const Vec2* ej : {&cj.a, &cj.b}) {
          if ((*ei - *ej).norm() > m) continue;
          const Vec2 hi = ei == &ci.a ? ci.b : ci.a;
          const Vec2 hj = ej == &cj.a ? cj.b : cj.a;
          if (j >= n && IsWallPiece(*ej, hj)) continue;
          const double ai = std::atan2(hi.y() - ei->y(), hi.x() - ei->x());
          const double aj = std::atan2(hj.y() - ej->y(), hj.x() - ej->x());
          const double diff = std::abs(AngleDiff(ai, aj));
          if (diff < options_.min_angle_diff_rad || diff > options_.max_rotation_rad) continue;
          const Vec2 h = 0.5 * (*ei + *ej);
          bool merged = false;
          for (Hinge& k : hinges) {
            if ((k.p - h).norm() < m) {
              merged = true;
              break;
            }
          }
          if (!merged) hinges.push_back({h, {}, {}});
        }
      }
    }
  }
  std::vector<Door> doors;
  for (Hinge& h : hinges) {
    // Every candidate with an end at this hinge: its angle and length (scan
    // segments too, when enabled: they may add the angle no dynamic set saw).
    Vec2 sum = Vec2::Zero();
    int count = 0;
    std::vector<LeafCandidate> all = candidates_;
    if (options_.use_scan_segments) all.insert(all.end(), scan_segments_.begin(), scan_segments_.end());
    for (size_t ci = 0; ci < all.size(); ++ci) {
      const LeafCandidate& c = all[ci];
      const bool from_scan = ci >= candidates_.size();
      for (const Vec2* e : {&c.a, &c.b}) {
        if ((*e - h.p).norm() > m) continue;
        const Vec2 other = e == &c.a ? c.b : c.a;
        if (from_scan && IsWallPiece(*e, other)) continue;
        h.headings.push_back(std::atan2(other.y() - e->y(), other.x() - e->x()));
        h.lengths.push_back((other - *e).norm());
        sum += *e;
        ++count;
      }
    }
    if (count < 2) continue;
    const Vec2 hinge = sum / count;
    // The observed range: unwrap the headings around their circular mean.
    double cs = 0, sn = 0;
    for (double a : h.headings) {
      cs += std::cos(a);
      sn += std::sin(a);
    }
    const double mean = std::atan2(sn, cs);
    double lo = 1e9, hi = -1e9;
    for (double a : h.headings) {
      const double d = AngleDiff(a, mean);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double span = hi - lo;
    if (span < options_.min_angle_diff_rad || span > options_.max_rotation_rad) continue;
    std::vector<double> lengths = h.lengths;
    std::sort(lengths.begin(), lengths.end());
    // The leaf: the longest views are the least occluded; take the upper
    // quartile of the lengths.
    const double length = lengths[std::min(lengths.size() - 1, lengths.size() * 3 / 4)];
    // Which extreme is closed: the one that lines up with the wall.
    const double h_lo = NormalizeAngle(mean + lo), h_hi = NormalizeAngle(mean + hi);
    Door d;
    d.hinge = hinge;
    d.length_m = length;
    if (ClosedScore(hinge, h_lo, length) >= ClosedScore(hinge, h_hi, length)) {
      d.closed_heading_rad = h_lo;  // opens counter-clockwise
      d.opening_min_rad = 0.0;
      d.opening_max_rad = span;
    } else {
      d.closed_heading_rad = h_hi;  // opens clockwise
      d.opening_min_rad = -span;
      d.opening_max_rad = 0.0;
    }
    doors.push_back(d);
  }
  // Ids in order along x, then y.
  std::sort(doors.begin(), doors.end(), [](const Door& a, const Door& b) {
    return a.hinge.x() != b.hinge.x() ? a.hinge.x() < b.hinge.x() : a.hinge.y() < b.hinge.y();
  });
  for (size_t i = 0; i < doors.size(); ++i) doors[i].id = "d" + std::to_string(i + 1);
  return doors;
}

DoorMap DoorMapper::Finish() const {
  DoorMap dm;
  dm.doors = ExtractDoors();
  dm.grid = grid_;
  // Cut the leaves out: cells in each door's swept sector (the leaf at any
  // angle of its range, a board's width around it) become free, except
  // within a cell and a half of the hinge.
  const double res = grid_.resolution();
  for (const Door& d : dm.doors) {
    const double reach = d.length_m + 2 * res;
    const CellIndex lo = grid_.WorldToCell(d.hinge - Vec2(reach, reach));
    const CellIndex hi = grid_.WorldToCell(d.hinge + Vec2(reach, reach));
    for (int y = std::max(0, lo.y); y <= std::min(grid_.height() - 1, hi.y); ++y) {
      for (int x = std::max(0, lo.x); x <= std::min(grid_.width() - 1, hi.x); ++x) {
        const CellIndex c{x, y};
        if (dm.grid.State(c) != CellState::kOccupied) continue;
        const Vec2 p = grid_.CellToWorld(c);
        const Vec2 v = p - d.hinge;
        if (v.norm() < 1.5 * res) continue;  // the hinge stays
        const double rel = AngleDiff(std::atan2(v.y(), v.x()), d.closed_heading_rad);
        const bool in_sector = rel >= d.opening_min_rad - 0.05 && rel <= d.opening_max_rad + 0.05 &&
                               v.norm() <= d.length_m + res;
        const bool near_leaf = std::min(PointSegmentDistance(p, d.Leaf(d.opening_min_rad)),
                                        PointSegmentDistance(p, d.Leaf(d.opening_max_rad))) < res;
        if (in_sector || near_leaf) dm.grid.SetState(c, CellState::kFree);
      }
    }
  }
  return dm;
}

}  // namespace doornav::mapping
