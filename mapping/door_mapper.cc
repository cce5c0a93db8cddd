#include "mapping/door_mapper.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include "core/geometry.h"

namespace doornav::mapping {
namespace {

constexpr uint8_t kTransient = 1, kSeenOccupied = 2, kReported = 4, kCrossed = 8, kDynamicSeenOccupied = 16, kEverLow = 32;

// Visits the cells a segment passes through, from `a`'s cell to `b`'s cell
// (Amanatides & Woo 1987); `last` says whether b's own cell is visited.
// visit(index) returns whether to go on.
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
    if (cx >= 0 && cy >= 0 && cx < g.width() && cy < g.height() && !visit(cy * g.width() + cx)) return;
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

// Single-linkage clusters of points closer than eps (Eq. 1): each point's
// cluster, as the index of one of its points.
std::vector<int> ClusterLabels(const std::vector<Vec2>& points, double eps) {
  const int n = static_cast<int>(points.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const double eps2 = eps * eps;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if ((points[i] - points[j]).squaredNorm() < eps2) parent[find(i)] = find(j);
    }
  }
  for (int i = 0; i < n; ++i) parent[i] = find(i);
  return parent;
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
  grid_hits_.assign(n, 0);
  surface_hits_.assign(n, 0);
  crossings_.assign(n, 0);
  crossed_scan_.assign(n, -1);
  if (options_.grid_hit_log_odds > 0) grid_log_odds_.assign(n, 0.0f);
  if (options.dynamic_freed) {
    dyn_log_odds_.assign(n, 0.0f);
    dyn_sum_x_.assign(n, 0.0f);
    dyn_sum_y_.assign(n, 0.0f);
    dyn_hits_.assign(n, 0);
    dyn_first_scan_.assign(n, 0);
    dyn_last_scan_.assign(n, 0);
  }
  if (options.two_pass && (options.match_window_m > 0 || options.match_window_rad > 0)) {
    ref_width_ = static_cast<int>(std::ceil(grid_.width() * options.resolution_m / options.match_resolution_m));
    ref_height_ = static_cast<int>(std::ceil(grid_.height() * options.resolution_m / options.match_resolution_m));
    reference_hits_.assign(static_cast<size_t>(ref_width_) * ref_height_, 0.0f);
  }
}

void DoorMapper::UpdateCell(int i, float delta, std::vector<int>* went_low, bool finished_layer) {
  const float before = grid_.log_odds(i);
  const float clamp = static_cast<float>(options_.clamp_log_odds);
  const float after = std::clamp(before + delta, -clamp, clamp);
  grid_.set_log_odds(i, after);
  if (finished_layer) UpdateFinishedLayer(i, delta);
  if (delta < 0) {
    flags_[i] |= kCrossed;
    ++crossings_[i];
    crossed_scan_[i] = stats_.scans - 1;
  }
  // A transient cell's own log-odds over its dynamic hits (dynamic_freed):
  // once above high_probability and now below low_probability, the dynamic
  // object that held it has gone; its mean point joins the freed set if it
  // stood there for a while. (Only transient cells get dynamic hits, and a
  // cell once transient stays so: the flag in hand spares other cells a
  // load from dyn_hits_.)
  if (delta < 0 && (flags_[i] & kTransient) && !dyn_hits_.empty() && dyn_hits_[i] > 0) {
    float& d = dyn_log_odds_[i];
    d = std::max(d + delta, -clamp);
    if (Prob(d) < options_.low_probability) {
      const bool held = dyn_last_scan_[i] - dyn_first_scan_[i] >= options_.freed_min_held_scans;
      if ((flags_[i] & kDynamicSeenOccupied) && held) {
        freed_.push_back({Vec2(dyn_sum_x_[i] / dyn_hits_[i], dyn_sum_y_[i] / dyn_hits_[i]), stats_.scans - 1, true});
        ++stats_.freed_points;
      }
      flags_[i] &= ~kDynamicSeenOccupied;
      d = dyn_sum_x_[i] = dyn_sum_y_[i] = 0.0f;
      dyn_hits_[i] = 0;
    }
  }
  const double p = Prob(after);
  if (p > options_.high_probability) {
    flags_[i] |= kSeenOccupied;
    flags_[i] &= ~kReported;
  } else if (p < options_.low_probability) {
    flags_[i] |= kEverLow;
    if (Prob(before) >= options_.low_probability) went_low->push_back(i);
  }
}

void DoorMapper::UpdateFinishedLayer(int i, float delta) {
  if (grid_log_odds_.empty()) return;
  const float clamp = static_cast<float>(options_.clamp_log_odds);
  float& g = grid_log_odds_[i];
  g = std::clamp(g + (delta > 0 ? static_cast<float>(options_.grid_hit_log_odds) : delta), -clamp, clamp);
}

std::optional<Vec2> DoorMapper::SurfaceNormal(const LaserScan& scan, const std::vector<Vec2>& ends, int b,
                                              const Vec2& along) const {
  const Vec2& e = ends[b];
  for (int k = options_.mark_normal_beams; k >= std::max(1, options_.mark_normal_min_beams); --k) {
    if (b < k || b + k >= scan.size()) continue;
    if (!scan.IsValid(b - k) || scan.IsMaxRange(b - k) || !scan.IsValid(b + k) || scan.IsMaxRange(b + k)) continue;
    const Vec2& p = ends[b - k];
    const Vec2 t = ends[b + k] - p;
    const double len = t.norm();
    // The three on one surface: near each other, the middle one on the chord.
    if (len < 1e-6 || len > options_.mark_normal_span_m || std::abs(Cross(t / len, e - p)) > options_.mark_normal_off_m) {
      continue;
    }
    const Vec2 normal(-t.y() / len, t.x() / len);
    return normal.dot(along) < 0 ? Vec2(-normal) : normal;
  }
  return std::nullopt;
}

void DoorMapper::AddScan(const Pose2& map_T_laser_in, const LaserScan& scan) {
  Pose2 map_T_laser = map_T_laser_in;
  const bool add_noise = options_.pose_noise_xy_m > 0 || options_.pose_noise_theta_rad > 0;
  if (add_noise) {
    std::normal_distribution<double> n(0.0, 1.0);
    map_T_laser.x += options_.pose_noise_xy_m * n(rng_);
    map_T_laser.y += options_.pose_noise_xy_m * n(rng_);
    map_T_laser.theta = NormalizeAngle(map_T_laser.theta + options_.pose_noise_theta_rad * n(rng_));
  }
  const int scan_index = stats_.scans++;
  hit_cells_begin_.resize(scan_index + 1, hit_cells_.size());
  scan_origins_.resize(scan_index + 1);
  // Registration (second pass): the pose refined against where the first
  // pass's returns piled up.
  if (second_pass_ && !reference_hits_.empty()) {
    const Pose2 noisy = map_T_laser;
    map_T_laser = Register(map_T_laser, scan);
    if (add_noise) {
      auto sq = [&](const Pose2& p) {
        return Eigen::Vector3d(std::pow(p.x - map_T_laser_in.x, 2), std::pow(p.y - map_T_laser_in.y, 2),
                               std::pow(AngleDiff(p.theta, map_T_laser_in.theta), 2));
      };
      ++stats_.registered_scans;
      stats_.noise_sq_sum += sq(noisy);
      stats_.registered_sq_sum += sq(map_T_laser);
    }
  }
  const Vec2 origin = map_T_laser.translation();
  scan_origins_[scan_index] = origin;
  std::vector<Vec2> dynamic, returns;
  std::vector<int> dynamic_beams;
  std::vector<int> went_low;
  const float hit = static_cast<float>(options_.hit_log_odds);
  const float miss = static_cast<float>(options_.miss_log_odds);
  // Every return's end point, once (SurfaceNormal reads its neighbours').
  ends_.resize(scan.size());
  for (int b = 0; b < scan.size(); ++b) {
    if (scan.IsValid(b) && !scan.IsMaxRange(b)) ends_[b] = scan.Endpoint(b, map_T_laser);
  }
  for (int b = 0; b < scan.size(); ++b) {
    const bool too_far = scan.IsValid(b) && scan.ranges_m[b] > options_.max_mark_range_m;
    if (scan.IsMaxRange(b) || too_far) {
      const double a = map_T_laser.theta + scan.BeamAngle(b);
      const double reach = too_far ? options_.max_mark_range_m : std::min(options_.max_range_clear_m, scan.range_max_m);
      const Vec2 end = origin + reach * Vec2(std::cos(a), std::sin(a));
      // A max-range reading is weak evidence (dark or glossy surfaces return
      // nothing): it clears up to the first cell the grid holds occupied and
      // not through it. A return from too far did pass every cell.
      Traverse(grid_, origin, end, true, [&](int i) {
        if (!too_far && grid_.log_odds(i) > 0.0f) return false;
        UpdateCell(i, miss, &went_low);
        return true;
      });
      continue;
    }
    if (!scan.IsValid(b)) continue;
    const Vec2 e = ends_[b];
    returns.push_back(e);
    // A return marks the cell just beyond the surface it came from: an
    // endpoint on a wall face belongs to the wall. In the finished grid's
    // layer, beyond it along the surface's normal where the neighbouring
    // returns show the surface (MapperOptions::mark_normal_beams).
    const Vec2 along = (e - origin).normalized();
    const CellIndex c = grid_.WorldToCell(e + options_.mark_depth_m * along);
    // The free space the beam crossed is cleared either way.
    Traverse(grid_, origin, e, false, [&](int i) {
      UpdateCell(i, miss, &went_low);
      return true;
    });
    if (!grid_.InBounds(c)) continue;
    const int i = grid_.Index(c);
    hit_cells_.push_back(i);
    // The finished grid's cell, and whether it takes the return: its own
    // cell's transient flag decides, as the detector's decides for the rest.
    int j = i;
    const std::optional<Vec2> normal = SurfaceNormal(scan, ends_, b, along);
    if (normal) {
      const CellIndex m = grid_.WorldToCell(e + options_.mark_depth_m * *normal);
      if (grid_.InBounds(m)) j = grid_.Index(m);
    }
    if (!(flags_[j] & kTransient)) {
      UpdateFinishedLayer(j, hit);
      if (grid_hits_[j] < 65535) ++grid_hits_[j];
      if (normal && surface_hits_[j] < 65535) ++surface_hits_[j];
    }
    if (flags_[i] & kTransient) {
      // A measurement in a cell once seen free: a dynamic object (Fig. 2a).
      // It does not update the grid, only the cell's dynamic log-odds.
      dynamic.push_back(e);
      dynamic_beams.push_back(b);
      ++stats_.dynamic_points;
      if (options_.dynamic_freed) {
        float& d = dyn_log_odds_[i];
        d = std::min(d + hit, static_cast<float>(options_.clamp_log_odds));
        dyn_sum_x_[i] += static_cast<float>(e.x());
        dyn_sum_y_[i] += static_cast<float>(e.y());
        if (dyn_hits_[i] == 0) dyn_first_scan_[i] = scan_index;
        dyn_last_scan_[i] = scan_index;
        if (dyn_hits_[i] < 65535) ++dyn_hits_[i];
        if (Prob(d) > options_.high_probability) flags_[i] |= kDynamicSeenOccupied;
      }
      continue;
    }
    UpdateCell(i, hit, &went_low, /*finished_layer=*/false);
    if (!second_pass_ && !reference_hits_.empty()) {
      const int fx = static_cast<int>(std::floor((e.x() - grid_.origin().x) / options_.match_resolution_m));
      const int fy = static_cast<int>(std::floor((e.y() - grid_.origin().y) / options_.match_resolution_m));
      if (fx >= 0 && fy >= 0 && fx < ref_width_ && fy < ref_height_) reference_hits_[static_cast<size_t>(fy) * ref_width_ + fx] += 1.0f;
    }
    sum_x_[i] += static_cast<float>(e.x());
    sum_y_[i] += static_cast<float>(e.y());
    if (hits_[i] < 65535) ++hits_[i];
  }
  // Cells that fell low: transient if their neighbourhood is low too (and a
  // low neighbour may now have a low neighbourhood: it is checked again);
  // seen-occupied ones add their mean point to the second dynamic set.
  const double low_p = options_.low_probability;
  auto is_low = [&](const CellIndex& c) { return Prob(grid_.log_odds(c)) < low_p; };
  auto mark_if_transient = [&](const CellIndex& c) {
    const int k = grid_.Index(c);
    if ((flags_[k] & kTransient) || !is_low(c)) return;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{c.x + dx, c.y + dy};
        if (grid_.InBounds(n) && !is_low(n)) return;
      }
    }
    flags_[k] |= kTransient;
  };
  for (int i : went_low) {
    if (Prob(grid_.log_odds(i)) >= low_p) continue;
    const CellIndex c{i % grid_.width(), i / grid_.width()};
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{c.x + dx, c.y + dy};
        if (grid_.InBounds(n)) mark_if_transient(n);
      }
    }
    if ((flags_[i] & kSeenOccupied) && !(flags_[i] & kReported) && hits_[i] > 0) {
      flags_[i] |= kReported;
      freed_.push_back({Vec2(sum_x_[i] / hits_[i], sum_y_[i] / hits_[i]), scan_index, false});
      ++stats_.freed_points;
    }
  }
  const size_t first_candidate = candidates_.size();
  FindLines(dynamic, scan_index, origin, &returns);
  // The polygon's edges: leaf observations (the first pass's, or the only
  // one's), and dynamic candidates where their returns are dynamic.
  const bool keep_segments = options_.use_scan_segments && !second_pass_;
  const bool edge_candidates = options_.dynamic_edge_min_fraction > 0 &&
                               static_cast<int>(dynamic_beams.size()) >= options_.dynamic_edge_min_returns;
  if (keep_segments || edge_candidates) {
    std::vector<ScanSegment> segs;
    extractor_.Extract(scan, &segs);
    for (const ScanSegment& sg : segs) {
      const double len = sg.length();
      if (len < options_.leaf_min_m) continue;
      const bool leaf_long = len <= options_.leaf_max_m;
      if (!keep_segments && !leaf_long) continue;  // (only leaves become candidates)
      LeafCandidate c = Observed(map_T_laser * sg.a, map_T_laser * sg.b, scan_index, origin);
      const bool dynamic_edge =
          edge_candidates && leaf_long && IsDynamicEdge(sg, c, dynamic_beams, first_candidate);
      if (leaf_long && (keep_segments || dynamic_edge)) {
        c.free_past_a = SeenFreePast(c.b, c.a, scan_index);
        c.free_past_b = SeenFreePast(c.a, c.b, scan_index);
      }
      if (dynamic_edge) {
        candidates_.push_back(c);
        candidates_.back().dynamic_edge = true;
        ++stats_.leaf_candidates;
      }
      if (keep_segments) (leaf_long ? scan_segments_ : wall_segments_).push_back(c);
    }
  }
  LineFreedSet(scan_index, origin);
}

void DoorMapper::LineFreedSet(int scan_index, const Vec2& origin) {
  // The freed set: points of the last freed_window_scans scans. Each group
  // of them (clusters, Eq. 1) is lined once it has stopped growing for
  // freed_settle_scans (a leaf's cells turn free over several scans; a group
  // elsewhere still growing does not hold it back).
  freed_.erase(std::remove_if(freed_.begin(), freed_.end(),
                              [&](const Freed& f) { return scan_index - f.scan > options_.freed_window_scans; }),
               freed_.end());
  if (freed_.empty()) return;
  std::vector<Vec2> points;
  for (const Freed& f : freed_) points.push_back(f.point);
  const std::vector<int> label = ClusterLabels(points, options_.cluster_eps_m);
  std::vector<int> latest(points.size(), std::numeric_limits<int>::min());
  for (size_t i = 0; i < points.size(); ++i) latest[label[i]] = std::max(latest[label[i]], freed_[i].scan);
  std::vector<Vec2> leaf_points;
  std::vector<bool> was_dynamic;
  std::vector<Freed> growing;
  for (size_t i = 0; i < points.size(); ++i) {
    if (scan_index - latest[label[i]] >= options_.freed_settle_scans) {
      leaf_points.push_back(freed_[i].point);
      was_dynamic.push_back(freed_[i].dynamic);
    } else {
      growing.push_back(freed_[i]);
    }
  }
  freed_ = std::move(growing);  // the settled ones are used: not found again
  if (leaf_points.empty()) return;
  const size_t first = candidates_.size();
  FindLines(leaf_points, scan_index, origin);
  for (size_t k = first; k < candidates_.size(); ++k) {
    LeafCandidate& c = candidates_[k];
    c.freed = true;
    // Cells beside the wall or the frame, within two cells of an end, never
    // turn transient (their neighbourhood holds the wall): they may be static.
    const double len = (c.b - c.a).norm();
    const Vec2 u = (c.b - c.a) / len;
    bool free_before = true;
    for (size_t i = 0; i < leaf_points.size(); ++i) {
      if (PointSegmentDistance(leaf_points[i], {c.a, c.b}) > options_.cluster_eps_m) continue;
      const double t = (leaf_points[i] - c.a).dot(u);
      const bool at_an_end = t < 2 * grid_.resolution() || t > len - 2 * grid_.resolution();
      free_before = free_before && (at_an_end || was_dynamic[i]);
    }
    c.free_held_free = free_before;
  }
}

Pose2 DoorMapper::Register(const Pose2& guess, const LaserScan& scan) const {
  // Correlative search (Olson 2009, without the multi-resolution part) over
  // a small window, then a local refinement at finer steps: the score of a
  // pose is the sum over its end points of the reference (log(1 + the first
  // pass's hits), blurred) interpolated where they fall. With noisy poses the
  // first pass's hits pile up around each surface, most at its middle. Only
  // a clear gain over the guess moves it.
  const int n = scan.size();
  const int stride = std::max(1, n / std::max(1, options_.match_beams));
  std::vector<Vec2> pts;
  for (int b = 0; b < n; b += stride) {
    if (!scan.IsValid(b) || scan.IsMaxRange(b) || scan.ranges_m[b] > options_.max_mark_range_m) continue;
    const double r = scan.ranges_m[b], a = scan.BeamAngle(b);
    pts.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  if (pts.size() < 10) return guess;
  const int w = ref_width_, h = ref_height_;
  const double inv_res = 1.0 / options_.match_resolution_m;
  const double ox = grid_.origin().x, oy = grid_.origin().y;
  auto score = [&](const Pose2& p) {
    const double c = std::cos(p.theta), sn = std::sin(p.theta);
    double sum = 0.0;
    for (const Vec2& q : pts) {
      // Cell coordinates with cell centres at integers.
      const double fx = (p.x + c * q.x() - sn * q.y() - ox) * inv_res - 0.5;
      const double fy = (p.y + sn * q.x() + c * q.y() - oy) * inv_res - 0.5;
      const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
      if (x0 < 0 || y0 < 0 || x0 + 1 >= w || y0 + 1 >= h) continue;
      const double tx = fx - x0, ty = fy - y0;
      const float* row = &reference_hits_[static_cast<size_t>(y0) * w + x0];
      sum += (1 - ty) * ((1 - tx) * row[0] + tx * row[1]) + ty * ((1 - tx) * row[w] + tx * row[w + 1]);
    }
    return sum;
  };
  // A Gaussian prior on the position, centred on the given pose (sigma: half
  // the search window): along a corridor the walls leave the position
  // nearly unconstrained, and the search's best position there is a noise
  // peak of the reference, farther off than the given pose was. The
  // heading is constrained by every wall and has no prior.
  const double prior = 0.5 * options_.match_prior_weight * static_cast<double>(pts.size()) /
                       std::pow(0.5 * options_.match_window_m, 2);
  auto posterior = [&](const Pose2& p) {
    return score(p) - prior * (std::pow(p.x - guess.x, 2) + std::pow(p.y - guess.y, 2));
  };
  const double base = score(guess);
  double best = base;
  Pose2 best_pose = guess;
  auto search = [&](const Pose2& centre, int nxy, double step_m, int nth, double step_rad) {
    for (int it = -nth; it <= nth; ++it) {
      for (int ix = -nxy; ix <= nxy; ++ix) {
        for (int iy = -nxy; iy <= nxy; ++iy) {
          const Pose2 p(centre.x + ix * step_m, centre.y + iy * step_m,
                        NormalizeAngle(centre.theta + it * step_rad));
          const double v = posterior(p);
          if (v > best) {
            best = v;
            best_pose = p;
          }
        }
      }
    }
  };
  search(guess, static_cast<int>(std::round(options_.match_window_m / options_.match_step_m)), options_.match_step_m,
         static_cast<int>(std::round(options_.match_window_rad / options_.match_step_rad)), options_.match_step_rad);
  double step_m = options_.match_step_m, step_rad = options_.match_step_rad;
  for (int k = 0; k < options_.match_refinements; ++k) {
    step_m *= 0.5;
    step_rad *= 0.5;
    search(best_pose, 1, step_m, 1, step_rad);
  }
  return best > base + options_.match_min_gain * pts.size() ? best_pose : guess;
}

void DoorMapper::StartSecondPass() {
  // The registration reference (allocated when registration is on): the
  // counts become log(1 + count), blurred in place.
  if (!reference_hits_.empty()) {
    for (float& v : reference_hits_) v = std::log1p(v);
    cv::Mat ref(ref_height_, ref_width_, CV_32F, reference_hits_.data());  // a view, no copy
    const double blur = options_.match_blur_m / options_.match_resolution_m;
    if (blur > 0) cv::GaussianBlur(ref, ref, cv::Size(0, 0), blur);
  }
  for (uint8_t& f : flags_) f &= kTransient;  // (crossing is learnt again)
  std::fill(sum_x_.begin(), sum_x_.end(), 0.0f);
  std::fill(sum_y_.begin(), sum_y_.end(), 0.0f);
  std::fill(hits_.begin(), hits_.end(), 0);
  std::fill(grid_hits_.begin(), grid_hits_.end(), 0);
  std::fill(surface_hits_.begin(), surface_hits_.end(), 0);
  std::fill(crossings_.begin(), crossings_.end(), 0);
  std::fill(crossed_scan_.begin(), crossed_scan_.end(), -1);  // (scans count from 0 again)
  hit_cells_.clear();
  hit_cells_begin_.clear();
  scan_origins_.clear();
  std::fill(dyn_log_odds_.begin(), dyn_log_odds_.end(), 0.0f);
  std::fill(grid_log_odds_.begin(), grid_log_odds_.end(), 0.0f);
  std::fill(dyn_sum_x_.begin(), dyn_sum_x_.end(), 0.0f);
  std::fill(dyn_sum_y_.begin(), dyn_sum_y_.end(), 0.0f);
  std::fill(dyn_hits_.begin(), dyn_hits_.end(), 0);
  for (int i = 0; i < grid_.width() * grid_.height(); ++i) grid_.set_log_odds(i, 0.0f);
  candidates_.clear();
  freed_.clear();
  stats_ = {};
  rng_.seed(options_.seed);
  second_pass_ = true;
}

void DoorMapper::MapAll(const std::vector<LogRecord>& log, const std::function<void(size_t, size_t)>& progress) {
  const size_t passes = options_.two_pass ? 2 : 1, n = log.size();
  for (size_t pass = 0; pass < passes; ++pass) {
    if (pass == 1) StartSecondPass();
    for (size_t i = 0; i < n; ++i) {
      AddScan(LaserPose(log[i]), log[i].scan);
      const size_t done = pass * n + i + 1;
      if (progress && (done % 100 == 0 || done == passes * n)) progress(done, passes * n);
    }
  }
}

bool DoorMapper::IsDynamicEdge(const ScanSegment& edge, const LeafCandidate& c,
                               const std::vector<int>& dynamic_beams, size_t first_candidate) const {
  const auto first = std::lower_bound(dynamic_beams.begin(), dynamic_beams.end(), edge.first_beam);
  const auto last = std::upper_bound(first, dynamic_beams.end(), edge.last_beam);
  const int dynamic = static_cast<int>(last - first);
  if (dynamic < options_.dynamic_edge_min_returns || dynamic < options_.dynamic_edge_min_fraction * edge.points) {
    return false;
  }
  // Its end returns dynamic too: an edge that runs on over a static surface
  // (a wall's face beside a closed leaf) is no board of its own. And the
  // beams just past its ends not dynamic: an edge of a larger dynamic
  // object (a box's side: Eq. 2 rejects the whole as no line) is no board
  // of its own either.
  if (*first != edge.first_beam || *(last - 1) != edge.last_beam) return false;
  if (first != dynamic_beams.begin() && *(first - 1) == edge.first_beam - 1) return false;
  if (last != dynamic_beams.end() && *last == edge.last_beam + 1) return false;
  // One of the scan's dynamic lines on it already: the same board.
  const Vec2 u = (c.b - c.a).normalized();
  for (size_t k = first_candidate; k < candidates_.size(); ++k) {
    const LeafCandidate& d = candidates_[k];
    const Vec2 mid = 0.5 * (d.a + d.b);
    const double t = (mid - c.a).dot(u);
    if (std::abs(Cross(u, (d.b - d.a).normalized())) < std::sin(options_.max_line_angle_rad) &&
        std::abs(Cross(u, mid - c.a)) < options_.extend_line_distance_m + options_.leaf_thickness_m &&
        t > 0 && t < (c.b - c.a).norm()) {
      return false;
    }
  }
  return true;
}

LeafCandidate DoorMapper::Observed(const Vec2& a, const Vec2& b, int scan, const Vec2& origin) const {
  // The face seen is on the sensor's side of the board: its middle line lies
  // half a thickness further away.
  const Vec2 d = (b - a).normalized();
  Vec2 n(-d.y(), d.x());
  if (n.dot(0.5 * (a + b) - origin) < 0) n = -n;
  const Vec2 shift = 0.5 * options_.leaf_thickness_m * n;
  LeafCandidate c{a + shift, b + shift, scan};
  c.origin = origin;
  return c;
}

void DoorMapper::FindLines(const std::vector<Vec2>& points, int scan, const Vec2& origin,
                           const std::vector<Vec2>* returns) {
  const int n = static_cast<int>(points.size());
  if (n < options_.min_cluster_points) return;
  // Eq. (1): single-linkage clusters of points closer than eps.
  const std::vector<int> label = ClusterLabels(points, options_.cluster_eps_m);
  std::vector<std::vector<int>> clusters(n);
  for (int i = 0; i < n; ++i) clusters[label[i]].push_back(i);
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
    if (longest > options_.leaf_max_m) continue;
    // The mean line segment, with the length of the longest: through the
    // points' centroid along the mean direction, centred on their extent
    // (points crowd at the end nearer the sensor; centred on the centroid
    // the segment would run past the far end).
    const Vec2 u = dir_sum.normalized();
    Vec2 centroid = Vec2::Zero();
    for (int i : c) centroid += points[i];
    centroid /= static_cast<double>(c.size());
    double s_lo = 1e9, s_hi = -1e9;
    for (int i : c) {
      const double s = (points[i] - centroid).dot(u);
      s_lo = std::min(s_lo, s);
      s_hi = std::max(s_hi, s);
    }
    if (longest < options_.leaf_min_m) {
      // Too short as seen dynamic. The part of a leaf near its wall lies in
      // cells whose neighbourhood is not free (a nearly closed leaf's whole
      // hinge half): the scan's other returns on the line, contiguous with
      // the dynamic ones, belong to the same board.
      if (!returns || !ExtendAlong(*returns, centroid, u, &s_lo, &s_hi)) continue;
      longest = s_hi - s_lo;
      if (longest < options_.leaf_min_m || longest > options_.leaf_max_m) continue;
    }
    const Vec2 centre = centroid + 0.5 * (s_lo + s_hi) * u;
    LeafCandidate leaf = Observed(centre - 0.5 * longest * u, centre + 0.5 * longest * u, scan, origin);
    if (returns) {  // a scan's own dynamic set: its beams are the last the grid saw
      leaf.free_past_a = SeenFreePast(leaf.b, leaf.a, scan);
      leaf.free_past_b = SeenFreePast(leaf.a, leaf.b, scan);
    }
    candidates_.push_back(leaf);
    ++stats_.leaf_candidates;
  }
}

bool DoorMapper::ExtendAlong(const std::vector<Vec2>& returns, const Vec2& centroid, const Vec2& u,
                             double* s_lo, double* s_hi) const {
  std::vector<double> along;
  for (const Vec2& e : returns) {
    const Vec2 v = e - centroid;
    if (std::abs(Cross(u, v)) < options_.extend_line_distance_m) along.push_back(v.dot(u));
  }
  std::sort(along.begin(), along.end());
  const double gap = options_.extend_max_gap_m;
  const double lo0 = *s_lo, hi0 = *s_hi;
  // Down from the low end and up from the high end, each return within gap
  // of the last one taken.
  for (auto k = std::lower_bound(along.begin(), along.end(), lo0); k != along.begin();) {
    if (*--k < *s_lo - gap) break;
    *s_lo = *k;
  }
  for (auto k = std::upper_bound(along.begin(), along.end(), hi0); k != along.end() && *k <= *s_hi + gap; ++k) {
    *s_hi = *k;
  }
  return *s_lo < lo0 || *s_hi > hi0;
}

// Whether `holds` is true at most of the points 0.1-0.3 m past far_end, a
// cell apart, on the line from near_end.
template <typename Holds>
bool MostCellsPast(double resolution, const Vec2& near_end, const Vec2& far_end, const Holds& holds) {
  const Vec2 u = (far_end - near_end).normalized();
  int yes = 0, cells = 0;
  for (double s = 0.1; s <= 0.3; s += resolution, ++cells) yes += holds(Vec2(far_end + s * u));
  return yes * 2 >= cells;
}

bool DoorMapper::EndsInFree(const Vec2& near_end, const Vec2& far_end) const {
  // Most cells 0.1-0.3 m past the far end seen free: the leaf was seen to
  // its end (not hidden behind its frame, nor cut off by the view).
  return MostCellsPast(grid_.resolution(), near_end, far_end,
                       [&](const Vec2& p) { return grid_.StateAt(p) == CellState::kFree; });
}

std::vector<int> DoorMapper::CellsAlong(const Vec2& hinge, double heading) const {
  const Vec2 u(std::cos(heading), std::sin(heading));
  std::vector<int> cells;
  for (double s = kAlongFromHingeM; s <= AlongToM() + 1e-9; s += grid_.resolution()) {
    const CellIndex c = grid_.WorldToCell(hinge + s * u);
    if (grid_.InBounds(c)) cells.push_back(grid_.Index(c));
  }
  return cells;
}

int DoorMapper::EverFreeCellsAlong(const Vec2& hinge, double heading) const {
  const std::vector<int> cells = CellsAlong(hinge, heading);
  return static_cast<int>(std::count_if(cells.begin(), cells.end(), [&](int i) { return flags_[i] & kEverLow; }));
}

Vec2 DoorMapper::CellCentre(int i) const { return grid_.CellToWorld({i % grid_.width(), i / grid_.width()}); }

DoorMapper::ScanHits DoorMapper::HitsOf(int scan) const {
  const size_t next = static_cast<size_t>(scan) + 1;
  const auto begin = hit_cells_.begin() + hit_cells_begin_[scan];
  const auto end = next < hit_cells_begin_.size() ? hit_cells_.begin() + hit_cells_begin_[next] : hit_cells_.end();
  return {begin, end};
}

int DoorMapper::ScansHeldAlong(const Vec2& hinge, double heading, const std::vector<int>& scans) const {
  std::vector<int> held;
  for (const int i : CellsAlong(hinge, heading)) {
    held.push_back(static_cast<int>(std::count_if(scans.begin(), scans.end(), [&](int scan) {
      const ScanHits hits = HitsOf(scan);
      return std::find(hits.begin, hits.end, i) != hits.end;
    })));
  }
  if (held.empty()) return 0;
  std::nth_element(held.begin(), held.begin() + held.size() / 2, held.end());
  return held[held.size() / 2];
}

int DoorMapper::ScansWithReturnsAlong(const Vec2& hinge, double heading, const std::vector<int>& scans) const {
  const Vec2 u(std::cos(heading), std::sin(heading));
  const double to = AlongToM();
  return static_cast<int>(std::count_if(scans.begin(), scans.end(), [&](int scan) {
    const ScanHits hits = HitsOf(scan);
    return std::any_of(hits.begin, hits.end, [&](int i) {
      const Vec2 e = CellCentre(i) - hinge;
      const double t = e.dot(u);
      return t >= kAlongFromHingeM && t <= to && std::abs(Cross(u, e)) <= options_.wall_edge_return_distance_m;
    });
  }));
}

int DoorMapper::ScansSeenThrough(const Vec2& hinge, double heading, double to, const std::vector<int>& scans) const {
  const Vec2 u(std::cos(heading), std::sin(heading));
  int seen = 0;
  for (const int scan : scans) {
    const Vec2& o = scan_origins_[scan];
    const double side = Cross(u, o - hinge);
    const ScanHits hits = HitsOf(scan);
    for (auto k = hits.begin; k != hits.end; ++k) {
      const int i = *k;
      const Vec2 e = CellCentre(i);
      const double past = Cross(u, e - hinge);
      // The return lies beyond the line, on the far side from the laser,
      // and its beam crossed the line between from and to.
      if (side * past >= 0 || std::abs(past) < options_.moved_seen_past_m) continue;
      const double t = (o + (e - o) * (side / (side - past)) - hinge).dot(u);
      if (t >= kAlongFromHingeM && t <= to) {
        ++seen;
        break;
      }
    }
  }
  return seen;
}

bool DoorMapper::EndsInView(const LeafCandidate& o, bool dynamic, const Vec2& near_end, const Vec2& far_end) const {
  // A polygon edge: the cells past its far end seen free, and by its own
  // scan. A dynamic line (the leaf seen moving) ends at its far end unless
  // those cells were seen free, but not by its own scan: then the leaf's
  // hidden rest may stand there. (A line of the freed set has no scan of its
  // own: free_past_* stay true.)
  const bool own_scan = far_end == o.a ? o.free_past_a : o.free_past_b;
  if (dynamic) return own_scan || !EndsInFree(near_end, far_end);
  return own_scan && EndsInFree(near_end, far_end);
}

bool DoorMapper::SeenFreePast(const Vec2& near_end, const Vec2& far_end, int scan) const {
  return MostCellsPast(grid_.resolution(), near_end, far_end, [&](const Vec2& p) {
    const CellIndex c = grid_.WorldToCell(p);
    return grid_.InBounds(c) && crossed_scan_[grid_.Index(c)] == scan;
  });
}

bool DoorMapper::IsWallPiece(const Vec2& near_end, const Vec2& far_end) const {
  // A polygon edge that is a piece of a wall: the wall goes on past its far
  // end, along the edge's line. A leaf ends in free space (the leaf's own
  // cells may be mapped), or, half hidden behind its frame, in its own
  // hidden rest (MapperOptions::hidden_leaf_rest).
  const Vec2 u = (far_end - near_end).normalized();
  int occupied = 0, seen = 0;
  for (double s = 0.1; s <= 0.3; s += grid_.resolution()) {
    const CellState st = grid_.StateAt(far_end + s * u);
    occupied += st == CellState::kOccupied;
    seen += st != CellState::kUnknown;
  }
  if (seen == 0 || occupied * 2 < seen) return false;
  if (!options_.hidden_leaf_rest) return true;
  // How far it runs on (one cell that is not occupied is bridged).
  double run = 0.0;
  int misses = 0;
  for (double s = 0.0; s <= options_.leaf_max_m && misses < 2; s += grid_.resolution()) {
    const bool occupied_here = grid_.StateAt(far_end + s * u) == CellState::kOccupied;
    misses = occupied_here ? 0 : misses + 1;
    if (occupied_here) run = s;
  }
  if ((far_end - near_end).norm() + run > options_.leaf_max_m) return true;  // longer than a leaf
  // A wall that ends at a corner: the corner's wall crosses the line there.
  const Vec2 across(-u.y(), u.x());
  const Vec2 end = far_end + run * u;
  for (const double side : {-1.0, 1.0}) {
    if (grid_.StateAt(end + side * 0.15 * across) == CellState::kOccupied &&
        grid_.StateAt(end + side * 0.2 * across) == CellState::kOccupied) {
      return true;
    }
  }
  return false;
}

double DoorMapper::ClosedScore(const Vec2& hinge, double heading, double length) const {
  // A closed leaf lines up with its wall: the wall continues behind the hinge
  // and the frame stands just past the free end. Count the points there with
  // an occupied cell within closed_band_m across the line, looked for at
  // most every half cell (MapperOptions::closed_band_m says why the band is
  // as wide).
  const Vec2 u(std::cos(heading), std::sin(heading));
  const double half_cell = 0.5 * grid_.resolution();
  const int steps = std::max(1, static_cast<int>(std::ceil(options_.closed_band_m / half_cell - 1e-9)));
  const Vec2 n = options_.closed_band_m / steps * Vec2(-u.y(), u.x());
  auto occupied = [&](const Vec2& p) {
    for (int k = 0; k <= steps; ++k) {
      if (grid_.StateAt(p + k * n) == CellState::kOccupied || grid_.StateAt(p - k * n) == CellState::kOccupied) {
        return true;
      }
    }
    return false;
  };
  int score = 0;
  for (double s = 0.1; s <= 0.4; s += grid_.resolution()) {
    score += occupied(hinge - s * u);
    score += occupied(hinge + (length + s) * u);
  }
  return score;
}

DoorMapper::ClosedFit DoorMapper::FitClosed(const Vec2& hinge, double ref, double lo, double hi,
                                             double length) const {
  const double span = hi - lo;
  const double h_lo = NormalizeAngle(ref + lo), h_hi = NormalizeAngle(ref + hi);
  const double s_lo = ClosedScore(hinge, h_lo, length), s_hi = ClosedScore(hinge, h_hi, length);
  ClosedFit c;
  if (s_lo >= s_hi) {
    c = {h_lo, 0.0, span};  // opens counter-clockwise
  } else {
    c = {h_hi, -span, 0.0};  // opens clockwise
  }
  c.best_score = std::max(s_lo, s_hi);
  // A door never seen closed: neither extreme lines up with the wall, a
  // heading beyond one of them does (within the rotation bound). That is
  // the closed heading, and the observed range starts past it.
  double best = c.best_score + options_.closed_score_margin;
  for (double a = options_.min_angle_diff_rad / 2; a + span <= options_.max_rotation_rad; a += 0.02) {
    const double beyond_lo = NormalizeAngle(ref + lo - a), beyond_hi = NormalizeAngle(ref + hi + a);
    const double score_lo = ClosedScore(hinge, beyond_lo, length);
    const double score_hi = ClosedScore(hinge, beyond_hi, length);
    c.best_score = std::max({c.best_score, score_lo, score_hi});
    if (score_lo > best) {
      best = score_lo;
      c.heading = beyond_lo;
      c.opening_min = a;
      c.opening_max = a + span;
    }
    if (score_hi > best) {
      best = score_hi;
      c.heading = beyond_hi;
      c.opening_min = -(a + span);
      c.opening_max = -a;
    }
  }
  return c;
}

double DoorMapper::FrameDistance(const Vec2& hinge, double heading, double from_m) const {
  // Along the closed leaf's line from where its views end: the cells there
  // were seen free while the door was open (the cell beside a transient one
  // was low when that one turned transient), the frame's never were.
  const Vec2 u(std::cos(heading), std::sin(heading));
  const double step = 0.2 * grid_.resolution();
  auto ever_low = [&](double s) {
    const CellIndex c = grid_.WorldToCell(hinge + s * u);
    return grid_.InBounds(c) && (flags_[grid_.Index(c)] & kEverLow);
  };
  if (!ever_low(from_m)) return -1.0;
  for (double s = from_m + step; s <= from_m + options_.closed_frame_search_m; s += step) {
    if (!ever_low(s)) return s - 0.5 * step;
  }
  return -1.0;  // no frame within reach
}

double DoorMapper::WallHeading(const Vec2& hinge, double heading, double length) const {
  const double near = 0.1, window = options_.wall_fit_window_m;
  const double reach = length + near + window + grid_.resolution();
  const CellIndex lo = grid_.WorldToCell(hinge - Vec2(reach, reach));
  const CellIndex hi = grid_.WorldToCell(hinge + Vec2(reach, reach));
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  // The occupied cells within reach, from the hinge.
  std::vector<Vec2> occupied;
  for (int y = std::max(0, lo.y); y <= std::min(grid_.height() - 1, hi.y); ++y) {
    for (int x = std::max(0, lo.x); x <= std::min(grid_.width() - 1, hi.x); ++x) {
      const CellIndex c{x, y};
      if (grid_.State(c) == CellState::kOccupied) occupied.push_back(grid_.CellToWorld(c) - hinge);
    }
  }
  // Offsets across the line (o) and along it (t) of each side's cells,
  // within `band` of `centre` across it.
  double centre = 0.0, band = 0.15;
  std::vector<double> t_behind, o_behind, t_past, o_past;
  for (int iteration = 0; iteration < 4; ++iteration) {
    const Vec2 u(std::cos(heading), std::sin(heading)), n(-u.y(), u.x());
    t_behind.clear();
    o_behind.clear();
    t_past.clear();
    o_past.clear();
    for (const Vec2& v : occupied) {
      const double t = v.dot(u), o = v.dot(n);
      if (std::abs(o - centre) > band) continue;
      if (t <= -near && t >= -near - window) {
        t_behind.push_back(t);
        o_behind.push_back(o);
      } else if (t >= length + near && t <= length + near + window) {
        t_past.push_back(t);
        o_past.push_back(o);
      }
    }
    const size_t least = static_cast<size_t>(std::max(1, options_.wall_fit_min_cells));
    if (t_behind.size() < least || t_past.size() < least) return std::numeric_limits<double>::quiet_NaN();
    // The first fit is robust to a stray cell or a crossing wall; the later
    // ones, within two cells of the wall, average a wall's rows of cells (a
    // median jumps from row to row: 0.03 rad over a door's width).
    const bool robust = iteration == 0;
    const double ob = robust ? median(o_behind) : mean(o_behind), op = robust ? median(o_past) : mean(o_past);
    const double tb = robust ? median(t_behind) : mean(t_behind), tp = robust ? median(t_past) : mean(t_past);
    const double turn = std::atan2(op - ob, tp - tb);
    heading = NormalizeAngle(heading + turn);
    // Across the turned line the wall lies at its offset from the hinge.
    centre = ob * std::cos(turn) - tb * std::sin(turn);
    band = 2 * grid_.resolution();
  }
  return heading;
}

void DoorMapper::AlignClosedWithWall(const Vec2& hinge, double ref, double lo, double hi, double length,
                                     ClosedFit* fit) const {
  if (options_.wall_heading_max_turn_rad <= 0) return;
  const double wall = WallHeading(hinge, fit->heading, length);
  if (std::isnan(wall) || std::abs(AngleDiff(wall, fit->heading)) > options_.wall_heading_max_turn_rad) return;
  const bool opens_positive = fit->opening_max > 0.0;
  const double near_extreme = NormalizeAngle(ref + (opens_positive ? lo : hi));
  const double span = hi - lo;
  // The extreme stays closed when the wall agrees with it. The observed range
  // about the closed heading, as it is: its near extreme may lie a little
  // past closed (the caller clamps the door's).
  fit->heading =
      std::abs(AngleDiff(wall, near_extreme)) <= options_.wall_heading_tolerance_rad ? near_extreme : wall;
  const double near = AngleDiff(near_extreme, fit->heading);
  fit->opening_min = opens_positive ? near : near - span;
  fit->opening_max = opens_positive ? near + span : near;
}

bool DoorMapper::NearOccupied(const Vec2& p) const {
  const CellIndex c = grid_.WorldToCell(p);
  const int r = options_.wall_search_cells;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const CellIndex n{c.x + dx, c.y + dy};
      if (grid_.InBounds(n) && grid_.State(n) == CellState::kOccupied) return true;
    }
  }
  return false;
}

bool DoorMapper::LiesOnWall(const LeafCandidate& c) const {
  int on = 0, samples = 0;
  for (double t = 0.2; t <= 0.8 + 1e-9; t += 0.05, ++samples) on += NearOccupied(c.a + t * (c.b - c.a));
  return on > options_.max_candidate_on_wall * samples;
}

bool DoorMapper::EndsOnWall(const Vec2& near_end, const Vec2& far_end) const {
  if (options_.wall_end_m <= 0) return false;
  const Vec2 u = (near_end - far_end).normalized();
  int on = 0, samples = 0;
  for (double s = 0.5 * grid_.resolution(); s <= options_.wall_end_m + 1e-9; s += grid_.resolution(), ++samples) {
    on += NearOccupied(far_end + s * u);
  }
  return samples > 0 && on > options_.max_candidate_on_wall * samples;
}

namespace {

// An observation of a leaf at a hinge: the heading from the hinge to its far end.
struct AtHinge {
  double heading;
  double far_m;
  int scan;
  bool dynamic;
  int observation;
  bool freed = false;
  bool free_held_free = false;
  bool ends_in_free = true;  // free cells past its far end (a polygon edge: EndsInFree)
  bool seen_to_end = true;   // and seen free in its own scan (DoorMapper::EndsInView)
  bool ends_on_wall = false;  // a dynamic view whose far end lies on the wall (DoorMapper::EndsOnWall)
  bool dynamic_edge = false;  // a dynamic view from a polygon edge (MapperOptions::dynamic_edge_min_fraction)
};

// Observations at one hinge whose headings lie close together: one angle.
struct Mode {
  std::vector<const AtHinge*> members;
  std::vector<int> scans;  // sorted, unique
  double heading = 0.0;
  int dynamic = 0;
  int free_held_free = 0;
  int dynamic_edges = 0;  // of the dynamic views, polygon edges (not lines of Eq. 2)
  int leaf_views = 0;  // members that are leaf lines (not wall edges through the hinge)
  int free_ended = 0;  // leaf views that end in free space
  int seen_to_end = 0;  // of them, seen free there in their own scan
  bool ever_free = false;  // cells along it were once seen free (DoorMapper::EverFreeCellsAlong)
  // Wall edges only, few of whose scans had a return on the leaf's line: a
  // polygon edge across an open doorway (MapperOptions::
  // wall_edge_min_return_fraction; set for the angles taken). An angle, but
  // it places no hinge.
  bool across_doorway = false;
  int ever_free_cells = 0;  // how many of those counted
  // The leaf seen swinging there (MapperOptions::swing_min_views): its views
  // are mid-swing, each at its own heading, and give no length.
  bool swing = false;
};

// The upper quartile of sorted, non-empty values.
double UpperQuartile(const std::vector<double>& sorted) {
  return sorted[std::min(sorted.size() - 1, sorted.size() * 3 / 4)];
}

// Where the line through a along u crosses the line through b along v (unit
// directions); false when they are nearer parallel than min_sin.
bool Crossing(const Vec2& a, const Vec2& u, const Vec2& b, const Vec2& v, double min_sin, Vec2* p) {
  const double denom = Cross(u, v);
  if (std::abs(denom) < min_sin) return false;
  *p = a + u * (Cross(b - a, v) / denom);
  return true;
}

size_t SharedScans(const Mode& a, const Mode& b) {
  size_t shared = 0;
  for (size_t i = 0, j = 0; i < a.scans.size() && j < b.scans.size();) {
    if (a.scans[i] < b.scans[j]) {
      ++i;
    } else if (b.scans[j] < a.scans[i]) {
      ++j;
    } else {
      ++shared, ++i, ++j;
    }
  }
  return shared;
}

// The leaf seen swinging away from the first angle, or onto it
// (MapperOptions::swing_min_views): from a scan of the first angle, views
// in scans at most swing_max_gap_scans apart, one way in time, each farther
// from the first angle by swing_min_step_rad to swing_max_step_rad. Of the
// runs of at least swing_min_views views, the one that reaches farthest; its
// heading is its farthest view's. No members: none.
Mode FindSwing(const Mode& first, const std::vector<AtHinge>& at, const MapperOptions& o) {
  std::vector<const AtHinge*> views;
  for (const AtHinge& a : at) {
    if (a.far_m >= 0 && !a.freed) views.push_back(&a);
  }
  Mode best;
  double best_rel = 0.0;
  for (const int from : first.scans) {
    for (const int dir : {-1, 1}) {
      Mode run;
      int scan = from;
      double rel = 0.0;  // of the run's last view, from the first angle
      while (true) {
        // The next view: in the nearest scan, then the smallest step.
        const AtHinge* next = nullptr;
        int next_ds = 0;
        double next_step = 0.0;
        for (const AtHinge* v : views) {
          const int ds = (v->scan - scan) * dir;
          if (ds < 1 || ds > o.swing_max_gap_scans) continue;
          const double r = AngleDiff(v->heading, first.heading);
          if (rel != 0.0 && r * rel <= 0.0) continue;  // one way only
          const double step = std::abs(r - rel);
          if (std::abs(r) - std::abs(rel) < o.swing_min_step_rad || step > o.swing_max_step_rad) continue;
          if (!next || ds < next_ds || (ds == next_ds && step < next_step)) {
            next = v;
            next_ds = ds;
            next_step = step;
          }
        }
        if (!next) break;
        run.members.push_back(next);
        scan = next->scan;
        rel = AngleDiff(next->heading, first.heading);
      }
      if (static_cast<int>(run.members.size()) >= o.swing_min_views && std::abs(rel) > std::abs(best_rel)) {
        best = std::move(run);
        best_rel = rel;
      }
    }
  }
  if (best.members.empty()) return best;
  best.swing = true;
  best.heading = NormalizeAngle(first.heading + best_rel);
  best.leaf_views = static_cast<int>(best.members.size());
  for (const AtHinge* a : best.members) best.scans.push_back(a->scan);
  std::sort(best.scans.begin(), best.scans.end());
  return best;
}

}  // namespace

std::vector<Door> DoorMapper::ExtractDoors(std::vector<std::pair<double, double>>* swept) const {
  if (swept) swept->clear();
  // Leaf observations: the dynamic candidates that do not lie on walls,
  // then (when enabled) the scans' leaf-length polygon edges.
  std::vector<LeafCandidate> obs;
  for (const LeafCandidate& c : candidates_) {
    if (!LiesOnWall(c)) obs.push_back(c);
  }
  const size_t n_dynamic = obs.size();
  if (options_.use_scan_segments) obs.insert(obs.end(), scan_segments_.begin(), scan_segments_.end());
  const double search = options_.hinge_search_m;
  // Whether p lies on o's line at (or just beyond) one of its ends; *far is
  // the other end. The hinge may be up to 10 cm inside the segment (a leaf's
  // hinge end merges with its frame in the polygon).
  auto at_end = [&](const LeafCandidate& o, const Vec2& p, Vec2* far) {
    const Vec2 d = o.b - o.a;
    const double len = d.norm();
    const Vec2 u = d / len;
    const Vec2 v = p - o.a;
    if (std::abs(Cross(u, v)) > options_.line_tolerance_m) return false;
    const double t = v.dot(u);
    constexpr double kInside = 0.1;
    if (t >= -search && t <= kInside) {
      *far = o.b;
      return true;
    }
    if (t >= len - kInside && t <= len + search) {
      *far = o.a;
      return true;
    }
    return false;
  };
  // (Along the observation's own line: a hinge lies on the wall's centre
  // line, a few centimetres behind the face a polygon edge runs along, and
  // the line from the hinge to the edge's far end leaves the wall within
  // the test's reach; 3 of 80 random worlds took such a piece of the wall
  // behind the hinge for a leaf angle, which moved the hinge 5-9 cm.)
  auto is_leaf = [&](size_t k, const Vec2& far) {
    const Vec2& near_end = far == obs[k].a ? obs[k].b : obs[k].a;
    return k < n_dynamic || !IsWallPiece(near_end, far);
  };
  // Where the lines of observations i and j cross at an end of each (*p),
  // their far ends from there and the angle between them; false when the
  // lines are nearer parallel than min_sin or cross at neither end.
  auto meet = [&](size_t i, size_t j, double min_sin, Vec2* p, Vec2* fi, Vec2* fj, double* diff) {
    const LeafCandidate& ci = obs[i];
    const LeafCandidate& cj = obs[j];
    if (!Crossing(ci.a, (ci.b - ci.a).normalized(), cj.a, (cj.b - cj.a).normalized(), min_sin, p) ||
        !at_end(ci, *p, fi) || !at_end(cj, *p, fj)) {
      return false;
    }
    *diff = std::abs(AngleDiff(std::atan2(fi->y() - p->y(), fi->x() - p->x()),
                               std::atan2(fj->y() - p->y(), fj->x() - p->x())));
    return true;
  };
  // Hinge hypotheses: intersections of a dynamic candidate's line with
  // another observation's line at a distinguishable angle, near an end of
  // each. Every door has a dynamic candidate (walls never move), or is seen
  // swinging (below).
  const double min_sin = std::sin(options_.min_angle_diff_rad);
  struct Cluster {
    Vec2 sum = Vec2::Zero();
    int count = 0;
    // In the order weighed: a dynamic candidate with another leaf line, with
    // a wall edge (flush), with a wall piece (flush: MapperOptions::
    // wall_piece_flush_hypotheses), or two polygon edges of a swing. (Pieces
    // apart from wall edges: joined, they moved random-389's r2's flush
    // hypothesis 7 cm, where its open angle, seen in 3 scans, was not
    // gathered, with draw 2.)
    enum Kind { kLeaves, kFlush, kPiece, kSwing } kind = kLeaves;
    Vec2 centre() const { return sum / count; }
  };
  std::vector<Cluster> clusters;
  auto add_hypothesis = [&](const Vec2& p, Cluster::Kind kind) {
    for (Cluster& k : clusters) {
      if (k.kind == kind && (k.centre() - p).norm() < options_.hinge_match_m) {
        k.sum += p;
        ++k.count;
        return;
      }
    }
    clusters.push_back({p, 1, kind});
  };
  for (size_t i = 0; i < n_dynamic; ++i) {
    const LeafCandidate& ci = obs[i];
    const Vec2 mi = 0.5 * (ci.a + ci.b);
    const double li = (ci.b - ci.a).norm();
    for (size_t j = 0; j < obs.size(); ++j) {
      if (j == i) continue;
      const LeafCandidate& cj = obs[j];
      const double lj = (cj.b - cj.a).norm();
      if ((0.5 * (cj.a + cj.b) - mi).norm() > 0.5 * (li + lj) + 2 * search) continue;
      Vec2 p, fi, fj;
      double diff;
      if (!meet(i, j, min_sin, &p, &fi, &fj, &diff)) continue;
      if (diff < options_.min_angle_diff_rad || diff > options_.max_rotation_rad) continue;
      if (is_leaf(j, fj)) {
        add_hypothesis(p, Cluster::kLeaves);
      } else if (options_.wall_piece_flush_hypotheses && diff <= options_.wall_piece_max_turn_rad) {
        add_hypothesis(p, Cluster::kPiece);
      }
    }
  }
  // A leaf seen swinging in leaf-length polygon edges only (no cell of it
  // transient: random-314's r1 stood at 0.52 rad, then at 1.06 in cells
  // never seen before): two such edges of scans at most swing_max_gap_scans
  // apart that meet at an end of each, swing_min_step_rad to
  // swing_max_step_rad apart (ExtractDoors then needs the swing, FindSwing).
  if (options_.swing_hypotheses && options_.swing_min_views > 0) {
    std::vector<size_t> by_scan;
    for (size_t k = n_dynamic; k < obs.size(); ++k) by_scan.push_back(k);
    std::stable_sort(by_scan.begin(), by_scan.end(), [&](size_t a, size_t b) { return obs[a].scan < obs[b].scan; });
    const double min_sin_step = std::sin(options_.swing_min_step_rad);
    for (size_t x = 0; x < by_scan.size(); ++x) {
      const int scan = obs[by_scan[x]].scan;
      for (size_t y = x + 1; y < by_scan.size() && obs[by_scan[y]].scan - scan <= options_.swing_max_gap_scans; ++y) {
        if (obs[by_scan[y]].scan == scan) continue;
        Vec2 p, fi, fj;
        double diff;
        if (!meet(by_scan[x], by_scan[y], min_sin_step, &p, &fi, &fj, &diff) || !is_leaf(by_scan[x], fi) ||
            !is_leaf(by_scan[y], fj)) {
          continue;
        }
        if (diff < options_.swing_min_step_rad || diff > options_.swing_max_step_rad) continue;
        add_hypothesis(p, Cluster::kSwing);
      }
    }
  }
  // A door flush with its wall, closed, is one polygon edge with the wall
  // (Fig. 3, door 2): the hinge is then where a dynamic candidate's line
  // crosses a wall edge, near the candidate's end.
  for (size_t i = 0; i < n_dynamic && options_.use_scan_segments; ++i) {
    const LeafCandidate& ci = obs[i];
    const Vec2 ui = (ci.b - ci.a).normalized();
    const Vec2 mi = 0.5 * (ci.a + ci.b);
    const double li = (ci.b - ci.a).norm();
    for (const LeafCandidate& w : wall_segments_) {
      const double lw = (w.b - w.a).norm();
      if ((0.5 * (w.a + w.b) - mi).norm() > 0.5 * (li + lw) + search) continue;
      const Vec2 uw = (w.b - w.a) / lw;
      Vec2 p, fi;
      if (!Crossing(ci.a, ui, w.a, uw, min_sin, &p)) continue;
      const double t = (p - w.a).dot(uw);
      if (t < 0 || t > lw || !at_end(ci, p, &fi)) continue;
      const double hi = std::atan2(fi.y() - p.y(), fi.x() - p.x());
      bool distinguishable = false;
      for (const Vec2& side : {uw, Vec2(-uw)}) {
        const double diff = std::abs(AngleDiff(hi, std::atan2(side.y(), side.x())));
        distinguishable |= diff >= options_.min_angle_diff_rad && diff <= options_.max_rotation_rad &&
                           (side.dot(uw) > 0 ? lw - t : t) >= options_.leaf_min_m;
      }
      if (distinguishable) add_hypothesis(p, Cluster::kFlush);
    }
  }
  // Leaf-and-leaf hinges first (a recessed door's leaf also crosses the wall
  // face, a little off its hinge), swings last (their edges, a view each,
  // are the least sure), each kind the best supported first.
  std::sort(clusters.begin(), clusters.end(), [](const Cluster& a, const Cluster& b) {
    return a.kind != b.kind ? a.kind < b.kind : a.count > b.count;
  });
  auto line_of = [&](const AtHinge& a) -> const LeafCandidate& {
    return a.observation >= 0 ? obs[a.observation] : wall_segments_[-1 - a.observation];
  };
  std::vector<Door> doors;
  std::vector<int> dynamic_views;  // per door, its angles' dynamic observations
  // Each observation explains one door at most: a door takes the
  // observations of its angles, and later (weaker) hinges do not see them.
  std::vector<bool> explained(obs.size(), false);
  auto near_door = [&](const Vec2& p) {
    return std::any_of(doors.begin(), doors.end(),
                       [&](const Door& d) { return (d.hinge - p).norm() < options_.min_door_separation_m; });
  };
  for (const Cluster& cluster : clusters) {
    const Vec2 h0 = cluster.centre();
    if (near_door(h0)) continue;
    // Observations at the hinge, their angles, the angles taken and the
    // hinge fitted to them; false when they make no door.
    std::vector<AtHinge> at;
    std::vector<Mode> modes;
    std::vector<const Mode*> taken_modes;
    Mode swing;  // the leaf seen swinging (FindSwing), one of taken_modes when it widens the range
    std::vector<double> rare_headings;
    double ref = 0.0, lo = 0.0, hi = 0.0, span = 0.0;  // lo, hi: relative to ref
    Vec2 hinge = h0;
    auto gather = [&](const Vec2& centre) {
      // Every observation at this hinge, grouped into angles.
      at.clear();
      for (size_t k = 0; k < obs.size(); ++k) {
        Vec2 far;
        if (explained[k] || !at_end(obs[k], centre, &far)) continue;
        if (!is_leaf(k, far)) {
          // A piece of wall through the hinge: a wall edge there (no length).
          if (options_.wall_pieces_as_wall_edges) {
            at.push_back({std::atan2(far.y() - centre.y(), far.x() - centre.x()), -1.0, obs[k].scan, false,
                          static_cast<int>(k)});
          }
          continue;
        }
        const bool dynamic = k < n_dynamic;
        const Vec2& near_end = far == obs[k].a ? obs[k].b : obs[k].a;
        at.push_back({std::atan2(far.y() - centre.y(), far.x() - centre.x()), (far - centre).norm(), obs[k].scan, dynamic,
                      static_cast<int>(k), dynamic && obs[k].freed, dynamic && obs[k].free_held_free,
                      dynamic || EndsInFree(near_end, far), EndsInView(obs[k], dynamic, near_end, far),
                      dynamic && EndsOnWall(near_end, far), dynamic && obs[k].dynamic_edge});
      }
      // Wall edges through the hinge: the wall on either side of it, as an
      // angle of the leaf when the edge runs on for a leaf's length (a closed
      // flush door, or the wall behind the hinge: that one is there whatever
      // the door does, so it is never an angle apart from the others).
      for (size_t k = 0; k < wall_segments_.size() && options_.use_scan_segments; ++k) {
        const LeafCandidate& w = wall_segments_[k];
        const double lw = (w.b - w.a).norm();
        const Vec2 uw = (w.b - w.a) / lw;
        const double t = (centre - w.a).dot(uw);
        if (t < 0 || t > lw || std::abs(Cross(uw, centre - w.a)) > options_.flush_tolerance_m) continue;
        if (lw - t >= options_.leaf_min_m) at.push_back({std::atan2(uw.y(), uw.x()), -1.0, w.scan, false, -1 - int(k)});
        if (t >= options_.leaf_min_m) at.push_back({std::atan2(-uw.y(), -uw.x()), -1.0, w.scan, false, -1 - int(k)});
      }
      if (at.size() < 2) return false;
      std::sort(at.begin(), at.end(), [](const AtHinge& a, const AtHinge& b) { return a.heading < b.heading; });
      modes.clear();
      for (size_t k = 0; k < at.size(); ++k) {
        if (k == 0 || at[k].heading - at[k - 1].heading > options_.mode_tolerance_rad) modes.emplace_back();
        modes.back().members.push_back(&at[k]);
      }
      if (modes.size() > 1 && at.front().heading + 2 * M_PI - at.back().heading <= options_.mode_tolerance_rad) {
        modes.front().members.insert(modes.front().members.end(), modes.back().members.begin(),
                                     modes.back().members.end());
        modes.pop_back();
      }
      for (Mode& m : modes) {
        double cs = 0, sn = 0;
        for (const AtHinge* a : m.members) {
          cs += std::cos(a->heading);
          sn += std::sin(a->heading);
          m.dynamic += a->dynamic;
          m.free_held_free += a->free_held_free;
          m.dynamic_edges += a->dynamic_edge;
          m.leaf_views += a->far_m >= 0;
          m.free_ended += a->far_m >= 0 && a->ends_in_free;
          m.seen_to_end += a->far_m >= 0 && a->seen_to_end;
          // (A line of the freed set is not seen in the scan that lined it:
          // the leaf stood there before.)
          if (!a->freed) m.scans.push_back(a->scan);
        }
        m.heading = std::atan2(sn, cs);
        m.ever_free_cells = options_.rank_ever_free_first ? EverFreeCellsAlong(centre, m.heading) : 0;
        std::sort(m.scans.begin(), m.scans.end());
        m.scans.erase(std::unique(m.scans.begin(), m.scans.end()), m.scans.end());
      }
      // Once seen free: min_ever_free_cells, and ever_free_fraction of the
      // most of any angle here (MapperOptions::ever_free_fraction).
      int most_ever_free = 0;
      for (const Mode& m : modes) most_ever_free = std::max(most_ever_free, m.ever_free_cells);
      for (Mode& m : modes) {
        m.ever_free = options_.rank_ever_free_first && m.ever_free_cells >= options_.min_ever_free_cells &&
                      m.ever_free_cells >= options_.ever_free_fraction * most_ever_free;
      }
      // The modes dropped next for too few observations may still be the leaf
      // (a door that stood at one angle until it swung, seen as a leaf line
      // once): they widen the swept range the leaf is cut out over.
      std::vector<Mode> rare;
      // (An angle of wall edges seen in few scans, never together with an
      // angle of many dynamic views: MapperOptions::few_wall_edges_min_dynamic.)
      Mode most_moved;
      for (const Mode& m : modes) {
        if (m.dynamic > most_moved.dynamic) most_moved = m;
      }
      const bool moved_much =
          options_.few_wall_edges_min_dynamic > 0 && most_moved.dynamic >= options_.few_wall_edges_min_dynamic;
      auto min_scans = [&](const Mode& m) {
        if (m.leaf_views > 0) return options_.min_mode_observations;
        const double rarer = static_cast<double>(std::min(m.scans.size(), most_moved.scans.size()));
        const bool apart = moved_much && SharedScans(m, most_moved) <= options_.max_shared_scans * rarer;
        const bool held = m.ever_free_cells < options_.min_ever_free_cells;
        return apart && held ? options_.min_mode_observations : options_.min_wall_edge_scans;
      };
      modes.erase(std::remove_if(modes.begin(), modes.end(),
                                 [&](const Mode& m) {
                                   if (m.dynamic > 0) return false;
                                   const bool walls_only = m.leaf_views == 0;
                                   const bool drop = static_cast<int>(m.scans.size()) < min_scans(m);
                                   if (drop && !walls_only) rare.push_back(m);
                                   return drop;
                                 }),
                  modes.end());
      if (modes.empty()) return false;
      // The angle with the most dynamic observations first (a door moved
      // there), then the most often seen. An angle joins when it is never seen
      // together with one already taken and the range stays within the
      // rotation bound.
      // (Most often seen: in leaf views, wall edges through the hinge only
      // after them; see MapperOptions::rank_by_leaf_views.)
      const bool by_leaf = options_.rank_by_leaf_views;
      std::sort(modes.begin(), modes.end(), [&](const Mode& a, const Mode& b) {
        if (a.ever_free != b.ever_free) return a.ever_free;
        if (by_leaf && a.leaf_views != b.leaf_views) return a.leaf_views > b.leaf_views;
        return a.members.size() > b.members.size();
      });
      int most_dynamic = 0;
      for (const Mode& m : modes) most_dynamic = std::max(most_dynamic, m.dynamic);
      std::stable_partition(modes.begin(), modes.end(), [&](const Mode& m) { return m.dynamic == most_dynamic; });
      // (Or a line of the freed set whose cells were free, held the leaf and
      // were free again: a door seen standing at an angle and then gone.)
      // (Or the leaf seen swinging from it or onto it.)
      swing = options_.swing_min_views > 0 ? FindSwing(modes.front(), at, options_) : Mode{};
      const bool swung = !swing.members.empty();
      const bool few_dynamic =
          modes.front().dynamic < options_.min_dynamic_observations && modes.front().free_held_free == 0;
      // (Dynamic polygon edges do not count for that: MapperOptions::dynamic_edge_min_fraction.)
      const int lined = modes.front().dynamic - modes.front().dynamic_edges;
      // (Or the leaf seen at one angle, then at another, the place of one
      // seen through while it stood at the other: MapperOptions::
      // moved_min_views.)
      auto moved = [&]() {
        if (options_.moved_min_views <= 0) return false;
        const Mode& f = modes.front();
        return std::any_of(modes.begin() + 1, modes.end(), [&](const Mode& o) {
          if (f.scans.empty() || o.scans.empty()) return false;
          const Mode& a = f.scans.back() < o.scans.front() ? f : o;  // the earlier
          const Mode& b = &a == &f ? o : f;
          const double diff = std::abs(AngleDiff(a.heading, b.heading));
          auto seen_through = [&](const Mode& place, const Mode& at) {
            double reach = 0;  // the place's longest view
            for (const AtHinge* v : place.members) reach = std::max(reach, v->far_m);
            return ScansSeenThrough(centre, place.heading, reach - 0.1, at.scans) >=
                   options_.moved_seen_through_fraction * static_cast<double>(at.scans.size());
          };
          return a.scans.back() < b.scans.front() && diff >= options_.min_angle_diff_rad &&
                 diff <= options_.max_rotation_rad && std::min(a.leaf_views, b.leaf_views) >= options_.moved_min_views &&
                 (seen_through(a, b) || seen_through(b, a));
        });
      };
      if (few_dynamic && !swung && lined < options_.min_dynamic_observations_after_long && !moved()) return false;
      ref = modes.front().heading;
      taken_modes.clear();
      // Seen together: in more than max_shared_scans of the rarer one's scans.
      // (Or a static angle whose cells held returns while a dynamic one's
      // views were taken: MapperOptions::held_cells_min_fraction.)
      auto shares = [&](const Mode& m, const Mode& t) {
        const double rarer = static_cast<double>(std::min(m.scans.size(), t.scans.size()));
        if (SharedScans(m, t) > options_.max_shared_scans * rarer) return true;
        const double seen = static_cast<double>(t.scans.size());
        const bool wall_seen = static_cast<int>(m.members.size()) > m.leaf_views;  // a wall edge through the hinge
        return options_.held_cells_min_fraction > 0 && m.dynamic == 0 && (t.dynamic >= 0.5 * seen || wall_seen) &&
               ScansHeldAlong(centre, m.heading, t.scans) >= options_.held_cells_min_fraction * seen;
      };
      // Never seen together with an angle taken so far.
      auto exclusive = [&](const Mode& m) {
        return std::none_of(taken_modes.begin(), taken_modes.end(), [&](const Mode* t) { return shares(m, *t); });
      };
      lo = hi = 0.0;
      for (const Mode& m : modes) {
        const double rel = AngleDiff(m.heading, ref);
        if (!exclusive(m) || std::max(hi, rel) - std::min(lo, rel) > options_.max_rotation_rad) continue;
        lo = std::min(lo, rel);
        hi = std::max(hi, rel);
        taken_modes.push_back(&m);
      }
      // The range of a set of angles, relative to ref.
      auto range_of = [&](const std::vector<const Mode*>& set, double* l, double* h) {
        *l = *h = 0.0;
        for (const Mode* t : set) {
          const double rel = AngleDiff(t->heading, ref);
          *l = std::min(*l, rel);
          *h = std::max(*h, rel);
        }
      };
      // (Less MapperOptions::angle_span_tolerance_rad when every angle of the
      // set is a mean of views: a swing's farthest view is one view.)
      auto min_span = [&](const std::vector<const Mode*>& set) {
        const bool swing_in = std::find(set.begin(), set.end(), &swing) != set.end();
        return options_.min_angle_diff_rad - (swing_in ? 0.0 : options_.angle_span_tolerance_rad);
      };
      // Whether a set of angles is min_angle_diff_rad wide over the first and
      // those seen in more than one view (MapperOptions::min_angle_views; or
      // a freed line that was free, held the leaf and was free again).
      auto reaches_apart = [&](const std::vector<const Mode*>& set) {
        std::vector<const Mode*> counted;
        for (const Mode* t : set) {
          if (t == set.front() || static_cast<int>(t->members.size()) >= options_.min_angle_views ||
              t->free_held_free > 0) {
            counted.push_back(t);
          }
        }
        double l, h;
        range_of(counted, &l, &h);
        return h - l >= min_span(counted);
      };
      // Seen together with an angle taken before it, a static angle is left
      // out; but the taken one may be the structure and it the leaf. Of the
      // two, the one with which the door lines up with its wall the better
      // stays (MapperOptions::swap_by_closed_score).
      if (options_.swap_by_closed_score || options_.drop_by_closed_score) {
        // The leaf's length for the score: the first angle's upper quartile.
        std::vector<double> far;
        for (const AtHinge* a : modes.front().members) {
          if (a->far_m >= 0) far.push_back(a->far_m);
        }
        std::sort(far.begin(), far.end());
        const double length = std::clamp(far.empty() ? options_.leaf_min_m : UpperQuartile(far),
                                         options_.leaf_min_m, options_.leaf_max_m);
        // The best closed score at the set's extremes or beyond them.
        auto closed_fit = [&](const std::vector<const Mode*>& set) {
          double l, h;
          range_of(set, &l, &h);
          return FitClosed(centre, ref, l, h, length).best_score;
        };
        double current = -1.0;  // the taken set's closed_fit, once needed
        for (const Mode& m : modes) {
          if (!options_.swap_by_closed_score || (m.dynamic > 0 && !options_.swap_dynamic_by_closed_score) ||
              std::find(taken_modes.begin(), taken_modes.end(), &m) != taken_modes.end()) {
            continue;
          }
          std::vector<const Mode*> conflicts;
          for (const Mode* t : taken_modes) {
            if (shares(m, *t)) conflicts.push_back(t);
          }
          if (conflicts.size() != 1 || conflicts[0] == taken_modes.front() || conflicts[0]->dynamic > 0) continue;
          std::vector<const Mode*> alt;
          for (const Mode* t : taken_modes) {
            if (t != conflicts[0]) alt.push_back(t);
          }
          alt.push_back(&m);
          double l, h;
          range_of(alt, &l, &h);
          if (h - l > options_.max_rotation_rad || h - l < options_.min_angle_diff_rad) continue;
          if (current < 0) current = closed_fit(taken_modes);
          const double score = closed_fit(alt);
          if (score >= current + options_.closed_score_margin) {
            taken_modes = alt;
            current = score;
          }
        }
        // A static angle taken may be the wall behind the hinge of a door
        // never seen closed (MapperOptions::drop_by_closed_score): the door
        // closed opposite it, beyond the other angles, lines up with its
        // wall the better.
        for (size_t k = 1; options_.drop_by_closed_score && k < taken_modes.size();) {
          const Mode* m = taken_modes[k];
          std::vector<const Mode*> alt = taken_modes;
          alt.erase(alt.begin() + static_cast<std::ptrdiff_t>(k));
          double l, h;
          range_of(alt, &l, &h);
          const double rel = AngleDiff(m->heading, ref);
          const double closed = rel > 0 ? rel - M_PI : rel + M_PI;  // relative to ref
          const bool opposite = rel > h ? closed < l && h - closed <= options_.max_rotation_rad
                                        : rel < l && closed > h && closed - l <= options_.max_rotation_rad;
          if (m->dynamic > 0 || !reaches_apart(alt) || !opposite) {
            ++k;
            continue;
          }
          double score = 0.0;
          for (double d = -options_.mode_tolerance_rad; d <= options_.mode_tolerance_rad + 1e-9; d += 0.02) {
            score = std::max(score, ClosedScore(centre, NormalizeAngle(ref + closed + d), length));
          }
          if (current < 0) current = closed_fit(taken_modes);
          if (score >= current + options_.closed_score_margin) {
            taken_modes = alt;
            current = closed_fit(alt);
          } else {
            ++k;
          }
        }
        range_of(taken_modes, &lo, &hi);
      }
      // The leaf seen swinging past the angles taken (FindSwing): its
      // farthest view is an angle of the door.
      if (swung) {
        const double rel = AngleDiff(swing.heading, ref);
        const bool widens = rel < lo - options_.mode_tolerance_rad || rel > hi + options_.mode_tolerance_rad;
        if (widens && std::max(hi, rel) - std::min(lo, rel) <= options_.max_rotation_rad) {
          taken_modes.push_back(&swing);
          lo = std::min(lo, rel);
          hi = std::max(hi, rel);
        }
      }
      span = hi - lo;
      if (span < min_span(taken_modes)) return false;
      // The two angles apart: seen in more than one view each (or a freed
      // line that was free, held the leaf and was free again).
      if (!reaches_apart(taken_modes)) return false;
      const bool swing_taken = taken_modes.back() == &swing;
      if (few_dynamic && !swing_taken && std::none_of(taken_modes.begin() + 1, taken_modes.end(), [&](const Mode* m) {
            return static_cast<int>(m->scans.size()) >= options_.long_seen_scans;
          })) {
        return false;
      }
      // Rare leaf angles never seen together with the door's (placed on its
      // opening side below).
      rare_headings.clear();
      for (const Mode& m : rare) {
        if (exclusive(m)) rare_headings.push_back(m.heading);
      }
      // The hinge: the point nearest to every taken observation's line, in
      // least squares, each angle weighing as its line count to the power
      // angle_weight_exponent.
      // (A wall edge through the hinge runs along a face of the wall. Seen
      // from the side the leaf opens to, the face is the closed leaf's: its
      // line, half a board behind the face, is the hinge's. Seen from the
      // other side, it is the wall's far face, a wall's thickness less half a
      // board from the hinge: random-414's r3, a recessed door seen open in
      // the room and the corridor's face through its hinge, had its hinge 8
      // cm off. Such edges place the hinge only when the rest cannot, see
      // MapperOptions::fit_far_faces.)
      auto direction = [&](const AtHinge* a) {
        const LeafCandidate& o = line_of(*a);
        const bool a_far = (o.a - centre).norm() > (o.b - centre).norm();
        const Vec2 d = a_far ? Vec2(o.a - o.b) : Vec2(o.b - o.a);
        return d.normalized();
      };
      const Vec2 u_ref(std::cos(ref), std::sin(ref));
      auto far_face = [&](const AtHinge* a) {
        if (a->far_m >= 0) return false;
        const Vec2 u(std::cos(a->heading), std::sin(a->heading));
        const double leaf_side = Cross(u, u_ref);
        if (std::abs(leaf_side) < std::sin(0.5 * options_.min_angle_diff_rad)) return false;
        return leaf_side * Cross(u, line_of(*a).origin - centre) < 0;
      };
      auto fit_hinge = [&](bool with_far_faces, Vec2* fit) {
        Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
        Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
        for (const Mode* m : taken_modes) {
          // (A mode's static lines may be polygon edges that bridge the leaf
          // and the wall face beside it; when their direction disagrees with
          // the mode's dynamic lines, only the dynamic ones are the leaf:
          // random-120's r5, 0.13 rad apart, moved the hinge 6 cm.)
          // (Dynamic views that run on into the wall past the frame are
          // no such evidence: MapperOptions::wall_end_m.)
          bool dynamic_only = false;
          const int leaf_dynamic = static_cast<int>(std::count_if(
              m->members.begin(), m->members.end(), [](const AtHinge* a) { return a->dynamic && !a->ends_on_wall; }));
          if (leaf_dynamic >= options_.min_dynamic_for_fit && m->dynamic < static_cast<int>(m->members.size())) {
            Vec2 dyn = Vec2::Zero(), stat = Vec2::Zero();
            for (const AtHinge* a : m->members) {
              if (!a->dynamic) {
                stat += direction(a);
              } else if (!a->ends_on_wall) {
                dyn += direction(a);
              }
            }
            dynamic_only = std::abs(AngleDiff(std::atan2(dyn.y(), dyn.x()), std::atan2(stat.y(), stat.x()))) >
                           options_.max_static_dynamic_angle_rad;
          }
          // (A swing's views nearer the first angle than min_angle_diff_rad
          // hardly place the hinge along the first angle's lines, and one
          // view a few centimetres off moves it far: random-87's r4, draw 1,
          // 9.5 cm.)
          auto used = [&](const AtHinge* a) {
            if (m->across_doorway) return false;
            if (dynamic_only && (!a->dynamic || a->ends_on_wall)) return false;
            if (!with_far_faces && far_face(a)) return false;
            return !m->swing || std::abs(AngleDiff(a->heading, ref)) >= options_.min_angle_diff_rad;
          };
          const double n_used = static_cast<double>(std::count_if(m->members.begin(), m->members.end(), used));
          const double w = std::pow(n_used, options_.angle_weight_exponent - 1.0);
          for (const AtHinge* a : m->members) {
            if (!used(a)) continue;
            const LeafCandidate& o = line_of(*a);
            const Vec2 u = (o.b - o.a).normalized();
            const Eigen::Vector2d nrm(-u.y(), u.x());
            A += w * nrm * nrm.transpose();
            rhs += w * nrm * nrm.dot(o.a);
          }
        }
        if (std::abs(A.determinant()) <= 1e-9) return false;
        *fit = A.inverse() * rhs;
        return true;
      };
      // Which angles taken are wall edges across a doorway (read by the fit
      // only, so worked out for the angles taken only).
      for (Mode& m : modes) {
        const bool taken = std::find(taken_modes.begin(), taken_modes.end(), &m) != taken_modes.end();
        m.across_doorway = taken && m.leaf_views == 0 && options_.wall_edge_min_return_fraction > 0 &&
                           ScansWithReturnsAlong(centre, m.heading, m.scans) <
                               options_.wall_edge_min_return_fraction * static_cast<double>(m.scans.size());
      }
      hinge = centre;
      Vec2 fit;
      const bool near_faces_fit =
          !options_.fit_far_faces && fit_hinge(false, &fit) && (fit - h0).norm() < options_.hinge_match_m;
      if (near_faces_fit || fit_hinge(true, &fit)) {
        if ((fit - h0).norm() < options_.hinge_match_m) {
          hinge = fit;
        } else if (options_.drop_far_fits) {
          return false;
        }
      } else if (std::any_of(taken_modes.begin(), taken_modes.end(), [](const Mode* m) { return m->across_doorway; })) {
        // (The hypothesis there stood on such edges' line.)
        return false;
      }
      return true;
    };
    if (!gather(h0)) continue;
    // Gathered again at the fitted hinge (the hypothesis is only a seed:
    // which observations pass near it decides the fit), until it settles.
    // When the door there is not the same (no door, or other angles taken),
    // the last fit stands.
    auto angles = [&] {
      std::vector<double> headings;
      for (const Mode* m : taken_modes) headings.push_back(m->heading);
      return headings;
    };
    auto same_angles = [&](const std::vector<double>& a, const std::vector<double>& b) {
      return a.size() == b.size() && std::all_of(a.begin(), a.end(), [&](double h) {
               return std::any_of(b.begin(), b.end(), [&](double g) {
                 return std::abs(AngleDiff(h, g)) <= options_.mode_tolerance_rad;
               });
             });
    };
    Vec2 centre = h0;
    for (int k = 0; k < options_.hinge_refits && (hinge - centre).norm() > options_.hinge_settled_m; ++k) {
      const Vec2 previous = centre;
      const std::vector<double> door_angles = angles();
      centre = hinge;
      if (!gather(centre) || !same_angles(angles(), door_angles)) {
        gather(previous);
        break;
      }
    }
    // The leaf: per angle, the upper quartile of the far ends' distances
    // (the longest views are the least occluded).
    // (Of every view, or of those that end in free space.)
    enum Views { kEvery, kFreeEnded };
    auto length_at = [&](const Mode& m, Views views) {
      // The far ends' distances of the views counted, and of the dynamic
      // views and the static ones that end in free space (for the rule
      // after the group's).
      std::vector<double> far, dynamic, free_static;
      for (const AtHinge* a : m.members) {
        if (a->far_m < 0) continue;  // a wall edge: no length
        const LeafCandidate& o = obs[a->observation];
        const double d = std::max((o.a - hinge).norm(), (o.b - hinge).norm());
        if (a->dynamic) {
          dynamic.push_back(d);
        } else if (a->ends_in_free) {
          free_static.push_back(d);
        }
        if (views == kFreeEnded && !a->ends_in_free) continue;
        far.push_back(d);
      }
      if (far.empty()) return 0.0;
      std::sort(far.begin(), far.end());
      // The longest views as a group: those within length_group_window_m of
      // the min_length_observations-th longest (a few longer stray views
      // do not count); when they are at least length_group_fraction of
      // all, their median, if longer. A leaf half hidden in most views
      // gives two groups of far ends, and the upper quartile can fall
      // between them.
      const size_t k = std::min<size_t>(far.size(), std::max(1, options_.min_length_observations));
      const double top = far[far.size() - k];
      const auto first = std::lower_bound(far.begin(), far.end(), top - options_.length_group_window_m);
      const size_t group = static_cast<size_t>(far.end() - first);
      double length = UpperQuartile(far);
      if (options_.length_group_fraction > 0 && group >= options_.length_group_fraction * far.size()) {
        length = std::max(length, *(first + group / 2));
      }
      // The leaf's far cells never turned transient (its hits there went
      // into the grid): its dynamic views stop short where its static views
      // that end in free space go on. Then those static views' upper
      // quartile, if longer: when the longest of them agree (a few stray
      // long views do not).
      if (options_.static_past_dynamic_m > 0 && dynamic.size() >= k && free_static.size() >= k) {
        std::sort(dynamic.begin(), dynamic.end());
        std::sort(free_static.begin(), free_static.end());
        const auto past = std::upper_bound(free_static.begin(), free_static.end(),
                                           UpperQuartile(dynamic) + options_.static_past_dynamic_m);
        if (static_cast<size_t>(free_static.end() - past) >= k &&
            free_static.back() - free_static[free_static.size() - k] <= options_.static_past_spread_m) {
          length = std::max(length, UpperQuartile(free_static));
        }
      }
      return length;
    };
    double longest = 0.0;
    for (const Mode* m : taken_modes) {
      if (!m->swing) longest = std::max(longest, length_at(*m, kEvery));
    }
    longest = std::clamp(longest, options_.leaf_min_m, options_.leaf_max_m);
    if (near_door(hinge)) continue;
    Door d;
    d.hinge = hinge;
    // Which extreme is closed: the one that lines up with the wall (or one
    // beyond the range).
    const ClosedFit closed_fit = FitClosed(hinge, ref, lo, hi, longest);
    // The length: per angle, the upper quartile of its views' far ends
    // (length_at); the longest angle's. Open, the free end stands in free
    // space; closed, a recessed leaf hides its ends behind the frame and a
    // flush one runs on into the wall. In turn, until one gives a length (an
    // angle seen in min_length_observations such views):
    // 0. the open angles' views that end in free space (MapperOptions::
    //    length_from_free_ends; else every view), of angles one view of
    //    which at least was seen to its end in its own scan
    //    (free_past_in_own_scan);
    // 1. the closed angle, seen as a leaf there (min_length_observations
    //    dynamic views; a flush one's polygon edges run on into the wall);
    //    also, the longer taken, after tier 0 gave a length from an angle
    //    seen to its end in few views (MapperOptions::closed_check_seen_to_end);
    // 2. the open angles' views that end in free space;
    // 3. the closed angle.
    double length = 0.0;
    const bool own_scan = options_.free_past_in_own_scan;
    bool few_seen_to_end = false;  // a length of tier 0 from such an angle
    for (int tier = own_scan ? 0 : 2; tier < 4 && (length == 0.0 || (tier == 1 && few_seen_to_end)); ++tier) {
      const bool closed_tier = tier == 1 || tier == 3;
      const bool checking = length > 0;  // tier 1 read after tier 0's length
      for (const Mode* m : taken_modes) {
        const bool closed = std::abs(AngleDiff(m->heading, closed_fit.heading)) < options_.mode_tolerance_rad;
        if (closed != closed_tier || m->swing) continue;
        Views which = kEvery;
        int views = m->leaf_views;
        if (tier == 1) {
          views = m->dynamic;
        } else if ((tier == 0 || tier == 2) && options_.length_from_free_ends) {
          which = kFreeEnded;
          views = m->free_ended;
        }
        if (tier == 0 && m->seen_to_end == 0) continue;
        if (views < options_.min_length_observations) continue;
        double l = length_at(*m, which);
        // Closed, the leaf's last cells before the frame never turn
        // transient (their neighbourhood holds the frame), so its dynamic
        // views stop short: it reaches on to the frame. (Not when it only
        // checks an open angle's length: the search can run past a frame
        // pose noise once saw free.)
        if (closed && options_.closed_frame_search_m > 0 && l > 0 && !checking) {
          const double frame = FrameDistance(hinge, closed_fit.heading, l - 0.5 * grid_.resolution());
          if (frame > l) l = frame;
        }
        if (tier == 0 && l > 0 && m->seen_to_end < options_.closed_check_seen_to_end) few_seen_to_end = true;
        length = std::max(length, l);
      }
    }
    d.length_m = length > 0 ? std::clamp(length, options_.leaf_min_m, options_.leaf_max_m) : longest;
    // The closed heading along the wall (the length's tiers above keep the
    // fit's: which angle is closed, where its frame is), the door's range
    // never past it; the swept one as observed.
    ClosedFit aligned = closed_fit;
    AlignClosedWithWall(hinge, ref, lo, hi, d.length_m, &aligned);
    d.closed_heading_rad = aligned.heading;
    const bool opens_positive = closed_fit.opening_max > 0.0;
    d.opening_min_rad = opens_positive ? std::max(0.0, aligned.opening_min) : aligned.opening_min;
    d.opening_max_rad = opens_positive ? aligned.opening_max : std::min(0.0, aligned.opening_max);
    doors.push_back(d);
    dynamic_views.push_back(0);
    for (const Mode* m : taken_modes) dynamic_views.back() += m->dynamic;
    if (swept) {
      // A rare angle widens the range only on the door's opening side of
      // its closed heading and within the rotation bound (a line along the
      // wall beyond the closed leaf is not the leaf).
      double a_min = aligned.opening_min, a_max = aligned.opening_max;
      for (const double h : rare_headings) {
        const double a = AngleDiff(h, d.closed_heading_rad);
        if (opens_positive ? a < 0.0 : a > 0.0) continue;
        if (std::max(a_max, a) - std::min(a_min, a) > options_.max_rotation_rad) continue;
        a_min = std::min(a_min, a);
        a_max = std::max(a_max, a);
      }
      swept->emplace_back(a_min, a_max);
    }
    for (const Mode* m : taken_modes) {
      for (const AtHinge* a : m->members) {
        if (a->observation >= 0) explained[a->observation] = true;
      }
    }
  }
  // A hinge where another door's leaf swung is no hinge: the leaf passed
  // through that point (MapperOptions::swept_hinge_margin_m). Of two such
  // doors, the one with fewer dynamic observations goes (the one whose hinge
  // lies in the other's sweep, on a tie): random-455's person walked through
  // r4's open leaf, and lines from its free end made a door there.
  std::vector<bool> drop(doors.size(), false);
  if (options_.swept_hinge_margin_m > 0) {
    auto in_sweep = [&](const Door& d, const Vec2& p) {
      const double r = (p - d.hinge).norm();
      if (r < options_.min_door_separation_m || r > d.length_m - options_.swept_hinge_inner_m) return false;
      const double margin = std::asin(std::min(1.0, options_.swept_hinge_margin_m / r));
      const double a = AngleDiff(std::atan2(p.y() - d.hinge.y(), p.x() - d.hinge.x()), d.closed_heading_rad);
      return a >= d.opening_min_rad - margin && a <= d.opening_max_rad + margin;
    };
    for (size_t i = 0; i < doors.size(); ++i) {
      for (size_t j = 0; j < doors.size(); ++j) {
        if (i == j || drop[i] || drop[j] || !in_sweep(doors[i], doors[j].hinge)) continue;
        drop[dynamic_views[i] >= dynamic_views[j] ? j : i] = true;
      }
    }
  }
  // The doors kept, ids in order along x, then y.
  std::vector<size_t> order;
  for (size_t i = 0; i < doors.size(); ++i) {
    if (!drop[i]) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    const Vec2& a = doors[i].hinge;
    const Vec2& b = doors[j].hinge;
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  std::vector<Door> sorted;
  std::vector<std::pair<double, double>> sorted_swept;
  for (const size_t i : order) {
    sorted.push_back(doors[i]);
    if (swept) sorted_swept.push_back((*swept)[i]);
  }
  if (swept) *swept = std::move(sorted_swept);
  for (size_t i = 0; i < sorted.size(); ++i) sorted[i].id = "d" + std::to_string(i + 1);
  return sorted;
}

DoorMap DoorMapper::Finish() const {
  DoorMap dm;
  std::vector<std::pair<double, double>> swept;
  dm.doors = ExtractDoors(&swept);
  dm.grid = grid_;
  // The finished grid's own layer (MapperOptions::grid_hit_log_odds).
  if (!grid_log_odds_.empty()) {
    const float up = static_cast<float>(options_.hit_log_odds / options_.grid_hit_log_odds);
    const float clamp = static_cast<float>(options_.clamp_log_odds);
    for (size_t i = 0; i < grid_log_odds_.size(); ++i) {
      const float g = grid_log_odds_[i];
      dm.grid.set_log_odds(static_cast<int>(i), g > 0 ? std::min(g * up, clamp) : g);
    }
  }
  // Behind a surface: cells no beam ever crossed that hold a few stray hits
  // beside a neighbour with many (the tail of the registration error pushes
  // end points through thin walls) are not known to be occupied.
  if (options_.stray_hit_ratio > 0) {
    for (int y = 1; y + 1 < grid_.height(); ++y) {
      for (int x = 1; x + 1 < grid_.width(); ++x) {
        const int i = y * grid_.width() + x;
        if ((flags_[i] & kCrossed) || dm.grid.State(i) != CellState::kOccupied) continue;
        int most = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) most = std::max<int>(most, grid_hits_[i + dy * grid_.width() + dx]);
        }
        if (grid_hits_[i] < options_.stray_hit_ratio * most) dm.grid.set_log_odds(i, 0.0f);
      }
    }
  }
  // In front of a surface: cells that beams crossed far more often than they
  // ended in are free, whatever the last few observations left (a count at
  // its cap is a surface's).
  if (options_.min_hit_fraction > 0) {
    for (int i = 0; i < grid_.width() * grid_.height(); ++i) {
      if (dm.grid.State(i) != CellState::kOccupied || grid_hits_[i] == 65535) continue;
      if (grid_hits_[i] < options_.min_hit_fraction * (grid_hits_[i] + static_cast<double>(crossings_[i]))) {
        dm.grid.set_log_odds(i, static_cast<float>(-options_.clamp_log_odds));
      }
    }
  }
  // Off any surface: cells only returns without a surface's normal marked,
  // too few of them to tell a wall from a glimpse of one.
  if (options_.min_surfaceless_hits > 1 && options_.mark_normal_beams > 0) {
    for (int i = 0; i < grid_.width() * grid_.height(); ++i) {
      if (dm.grid.State(i) != CellState::kOccupied || surface_hits_[i] > 0) continue;
      if (grid_hits_[i] < options_.min_surfaceless_hits) dm.grid.set_log_odds(i, 0.0f);
    }
  }
  // Cut the leaves out: cells in each door's swept sector (the leaf at any
  // angle it was seen at, ExtractDoors' swept range, a board's width around
  // it) become free, except within a cell and a half of the hinge. The
  // extreme farther from closed gets the wider margins (MapperOptions::
  // open_cut_*); the nearer one may lie in the wall's line.
  const double res = grid_.resolution();
  for (size_t k = 0; k < dm.doors.size(); ++k) {
    const Door& d = dm.doors[k];
    const auto [swept_min, swept_max] = swept[k];
    const bool min_open = std::abs(swept_min) > std::abs(swept_max);
    const double margin_min = min_open ? options_.open_cut_margin_rad : options_.cut_margin_rad;
    const double margin_max = min_open ? options_.cut_margin_rad : options_.open_cut_margin_rad;
    const double distance_min = min_open ? options_.open_cut_distance_m : options_.cut_distance_m;
    const double distance_max = min_open ? options_.cut_distance_m : options_.open_cut_distance_m;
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
        const bool in_sector = rel >= swept_min - margin_min && rel <= swept_max + margin_max &&
                               v.norm() <= d.length_m + res;
        const bool near_leaf = PointSegmentDistance(p, d.Leaf(swept_min)) < distance_min ||
                               PointSegmentDistance(p, d.Leaf(swept_max)) < distance_max;
        if (in_sector || near_leaf) dm.grid.SetState(c, CellState::kFree);
      }
    }
  }
  return dm;
}

}  // namespace doornav::mapping
