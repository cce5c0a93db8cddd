#include "localization/door_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/geometry.h"
#include "localization/door_term.h"

namespace doornav::localization {

DoorParticleFilter::DoorParticleFilter(const OccupancyGrid& static_grid, std::vector<Door> doors,
                                       const MclOptions& mcl, const DoorFilterOptions& options,
                                       double range_max_m, uint64_t seed)
    : ParticleFilter(static_grid, mcl, range_max_m, seed),
      doors_(std::move(doors)),
      options_(options),
      extractor_(options.lines) {
  BuildDoorGrid();
  BuildDoorLevels();
  // The door term's constants: the end-point model's floor z_rand / z_max
  // (taken from the field itself) and z_hit.
  door_term_.floor = static_cast<float>(std::exp(field().LogLikelihoodOfDistance(1e9)));
  door_term_.z_hit = static_cast<float>(mcl.field.z_hit);
  door_term_.half_thick = static_cast<float>(0.5 * options.leaf_thickness_m);
  door_term_.inv_sigma2 =
      static_cast<float>(1.0 / (mcl.field.sigma_hit_m * mcl.field.sigma_hit_m));
  door_estimates_.resize(doors_.size());
  ref_angle_.assign(doors_.size(), 0.0);
  ref_dir_.resize(doors_.size());
  for (int k = 0; k < num_doors(); ++k) ref_dir_[k] = LeafDirection(k, 0.0);
  // Rows padded to whole 16-byte pieces (4 floats): a row copies inline.
  stride_ = (doors_.size() + 3) / 4 * 4;
  const size_t cap = static_cast<size_t>(std::max(mcl.max_particles, mcl.min_particles));
  mean_.reserve(cap * stride_);
  var_.reserve(cap * stride_);
  next_mean_.reserve(cap * stride_);
  next_var_.reserve(cap * stride_);
  observed_.reserve(cap * stride_);
}

void DoorParticleFilter::BuildDoorGrid() {
  const OccupancyGrid& g = grid();
  // Aligned with the likelihood field, 2^kDoorGridShift field cells a side,
  // so the importance loop finds a beam's door cell from its field cell.
  (void)g;
  door_grid_res_ = field().resolution() * (1 << kDoorGridShift);
  door_grid_x0_ = field().origin_x();
  door_grid_y0_ = field().origin_y();
  door_grid_w_ = (field().width() >> kDoorGridShift) + 1;
  door_grid_h_ = (field().height() >> kDoorGridShift) + 1;
  door_cell_start_.assign(static_cast<size_t>(door_grid_w_) * door_grid_h_ + 1, 0);
  const double half_diag = door_grid_res_ * std::sqrt(0.5);
  // A cell is listed for a door when it lies within the margin of the
  // sector the leaf sweeps over its opening range (not the whole disc: most
  // of the disc is wall and corridor the leaf never reaches).
  auto reaches = [&](int k, int cx, int cy) {
    const Door& d = doors_[k];
    const Vec2 c(door_grid_x0_ + (cx + 0.5) * door_grid_res_,
                 door_grid_y0_ + (cy + 0.5) * door_grid_res_);
    const Vec2 v = c - d.hinge;
    const double reach = options_.association_margin_m + half_diag;
    const double rel = AngleDiff(std::atan2(v.y(), v.x()), d.closed_heading_rad);
    double dist;
    if (rel >= d.opening_min_rad && rel <= d.opening_max_rad) {
      dist = std::max(0.0, v.norm() - d.length_m);
    } else {
      dist = std::min(PointSegmentDistance(c, d.Leaf(d.opening_min_rad)),
                      PointSegmentDistance(c, d.Leaf(d.opening_max_rad)));
    }
    return dist <= reach;
  };
  // Two passes: count, then fill (CSR).
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (size_t i = 1; i < door_cell_start_.size(); ++i) {
        door_cell_start_[i] += door_cell_start_[i - 1];
      }
      door_cell_doors_.assign(door_cell_start_.back(), 0);
      fill.assign(door_cell_start_.begin(), door_cell_start_.end() - 1);
    }
    for (int k = 0; k < num_doors(); ++k) {
      const double r = doors_[k].length_m + options_.association_margin_m + door_grid_res_;
      const int x0 = std::max(0, int(std::floor((doors_[k].hinge.x() - r - door_grid_x0_) / door_grid_res_)));
      const int x1 = std::min(door_grid_w_ - 1, int(std::floor((doors_[k].hinge.x() + r - door_grid_x0_) / door_grid_res_)));
      const int y0 = std::max(0, int(std::floor((doors_[k].hinge.y() - r - door_grid_y0_) / door_grid_res_)));
      const int y1 = std::min(door_grid_h_ - 1, int(std::floor((doors_[k].hinge.y() + r - door_grid_y0_) / door_grid_res_)));
      for (int cy = y0; cy <= y1; ++cy) {
        for (int cx = x0; cx <= x1; ++cx) {
          if (!reaches(k, cx, cy)) continue;
          const size_t cell = static_cast<size_t>(cy) * door_grid_w_ + cx;
          if (pass == 0) {
            ++door_cell_start_[cell + 1];
          } else {
            door_cell_doors_[fill[cell]++] = k;
          }
        }
      }
    }
  }
  max_cell_doors_ = 1;
  for (size_t cell = 0; cell + 1 < door_cell_start_.size(); ++cell) {
    const int count = door_cell_start_[cell + 1] - door_cell_start_[cell];
    max_cell_doors_ = std::max(max_cell_doors_, static_cast<size_t>(count));
  }
}

void DoorParticleFilter::BuildDoorLevels() {
  const LikelihoodField& f = field();
  const double near_max = f.LogLikelihoodOfDistance(0.0) - options_.skip_door_below_max;
  door_levels_.resize(f.levels().size());
  for (int iy = 0; iy < f.height(); ++iy) {
    for (int ix = 0; ix < f.width(); ++ix) {
      const size_t i = static_cast<size_t>(iy) * f.width() + ix;
      const int cell = (iy >> kDoorGridShift) * door_grid_w_ + (ix >> kDoorGridShift);
      const bool listed = door_cell_start_[cell + 1] != door_cell_start_[cell];
      const bool candidate = listed && f.LogLikelihoodAt(ix, iy) < near_max;
      door_levels_[i] = static_cast<uint16_t>(f.levels()[i] | (candidate ? 0x100 : 0));
    }
  }
}

void DoorParticleFilter::SetPrior(int particle) {
  for (int k = 0; k < num_doors(); ++k) {
    const Door& d = doors_[k];
    const double span = d.opening_max_rad - d.opening_min_rad;
    const double std = options_.initial_std_fraction * span;
    mean_[Row(particle) + k] = 0.5 * (d.opening_min_rad + d.opening_max_rad);
    var_[Row(particle) + k] = std * std;
  }
}

void DoorParticleFilter::OnInit(int n) {
  mean_.assign(static_cast<size_t>(n) * stride_, 0.0f);
  var_.assign(mean_.size(), 0.0f);
  observed_.assign(mean_.size(), 0);
  for (int i = 0; i < n; ++i) SetPrior(i);
  ComputeDoorEstimates();
}

void DoorParticleFilter::OnPredict(double dt_s) {
  // Step 1 (Sec. IV-1): d_t = d_{t-1} + eps, eps ~ N(0, sigma_d^2 dt). The
  // variance never grows past the initial belief's.
  const double q = options_.sigma_d_rad * options_.sigma_d_rad * std::max(0.0, dt_s);
  const int n = size();
  cos_theta_.resize(n);
  sin_theta_.resize(n);
  variance_cap_.resize(doors_.size());
  for (int k = 0; k < num_doors(); ++k) {
    const double span = doors_[k].opening_max_rad - doors_[k].opening_min_rad;
    variance_cap_[k] = std::pow(options_.initial_std_fraction * span, 2);
  }
  // Row by row (the rows are contiguous: the loop vectorises).
  const size_t nd = doors_.size();
  const double* cap = variance_cap_.data();
  for (int i = 0; i < n; ++i) {
    float* v = var_.data() + Row(i);
    for (size_t k = 0; k < nd; ++k) v[k] = static_cast<float>(std::min(v[k] + q, cap[k]));
  }
}

namespace {

// Distance from a point (v = point - hinge) to door d's leaf centre line with
// direction u, and its derivative with respect to the opening angle: zero
// nearest the hinge (rotating does not move it), minus the distance along
// the leaf beside it, the free-end term beyond it.
inline double LeafLineDistance(const Door& d, const Vec2& u, double vx, double vy, double* dd) {
  const double t = u.x() * vx + u.y() * vy;
  if (t <= 0.0) {
    *dd = 0.0;
    return std::sqrt(vx * vx + vy * vy);
  }
  if (t >= d.length_m) {
    const double fx = vx - d.length_m * u.x(), fy = vy - d.length_m * u.y();
    const double dist = std::sqrt(fx * fx + fy * fy);
    *dd = dist > 1e-12 ? -(fx * -u.y() + fy * u.x()) * d.length_m / dist : 0.0;
    return dist;
  }
  const double s = u.x() * vy - u.y() * vx;
  *dd = s >= 0 ? -t : t;
  return std::abs(s);
}

}  // namespace

double DoorParticleFilter::DoorTermLogLikelihood(double dist_m, double dd, double angle_var) const {
  float q;
  return door_term_.LogLikelihood(static_cast<float>(dist_m), static_cast<float>(dd * dd),
                                  static_cast<float>(angle_var), &q);
}

double DoorParticleFilter::LeafDistance(int k, double angle, const Vec2& p, double* deriv) const {
  const Door& d = doors_[k];
  const double phi = d.closed_heading_rad + angle;
  double dd;
  double dist = LeafLineDistance(d, Vec2(std::cos(phi), std::sin(phi)), p.x() - d.hinge.x(),
                                 p.y() - d.hinge.y(), &dd);
  const double half = 0.5 * options_.leaf_thickness_m;
  if (dist <= half) {
    dd = 0.0;
    dist = 0.0;
  } else {
    dist -= half;
  }
  if (deriv) *deriv = dd;
  return dist;
}

namespace {

// The (particle, beam, door) triples of a block of particles whose door term
// is computed, as structure-of-arrays in float so that the door term runs
// four at a time. vx, vy: the endpoint relative to the hinge in the frame of
// the door's reference leaf direction (its estimate at the last update);
// delta: the particle's mean angle less that reference; static_term: the beam's
// static log-likelihood. A particle's triples are contiguous, and so are a
// beam's (a beam near two doors has two, next to each other).
struct DoorTriples {
  std::vector<float> vx, vy, delta, length, var, static_term, gain;
  void Resize(size_t n) {
    for (std::vector<float>* v : {&vx, &vy, &delta, &length, &var, &static_term, &gain}) {
      v->resize(n);
    }
  }
};

// Compiled for baseline x86-64 (SSE2: four lanes) and for the AVX2 + FMA
// and AVX-512 levels (eight and sixteen), the best the CPU runs chosen when
// the program loads.
__attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4"))) void DoorTermGains(
    const DoorTermModel& model, DoorTriples* tr, size_t n) {
  // The gain over the static term is what maximum-likelihood association
  // adds; beyond 3 sigma (q > 4.5) the door term is no better than the
  // uniform floor, which the static term already matches, and adds nothing.
  const float* vx = tr->vx.data();
  const float* vy = tr->vy.data();
  const float* delta = tr->delta.data();
  const float* len = tr->length.data();
  const float* var = tr->var.data();
  const float* stat = tr->static_term.data();
  float* gain = tr->gain.data();
  // Two vectors per iteration: the door term is a long dependency chain, and
  // two of them side by side keep the units busier (measured: ~1.5 % of the
  // update; four did worse).
#pragma GCC unroll 2
  for (size_t j = 0; j < n; ++j) {
    float ux, uy;  // the leaf's direction at the particle's mean angle
    CosSin(delta[j], &ux, &uy);
    float dist, dd2;
    LeafGeometry(vx[j], vy[j], ux, uy, len[j], model.half_thick, &dist, &dd2);
    float q;
    const float log_p = model.LogLikelihood(dist, dd2, var[j], &q);
    // (A 0/1 factor rather than a choice, which GCC does not vectorize.)
    const float within = q <= 4.5f ? 1.0f : 0.0f;
    gain[j] = within * std::max(0.0f, log_p - stat[j]);
  }
}

}  // namespace

DoorParticleFilter::CloudBound DoorParticleFilter::BoundCloud() const {
  // The centre: the middle of the positions' bounding box and of the
  // headings' range (measured from particle 0's, so a cloud straddling +-pi
  // is one range). Every pose lies within r of it and its heading within
  // dtheta, so a point q in the robot frame lands, for any particle, within
  // r + |q| dtheta of where the centre puts it (|R(a) q - R(b) q| <= |q| |a - b|).
  CloudBound b;
  const int n = size();
  if (n == 0) return b;
  double x0 = p_.x[0], x1 = x0, y0 = p_.y[0], y1 = y0, a0 = 0.0, a1 = 0.0;
  for (int i = 1; i < n; ++i) {
    x0 = std::min(x0, p_.x[i]);
    x1 = std::max(x1, p_.x[i]);
    y0 = std::min(y0, p_.y[i]);
    y1 = std::max(y1, p_.y[i]);
    const double a = AngleDiff(p_.theta[i], p_.theta[0]);
    a0 = std::min(a0, a);
    a1 = std::max(a1, a);
  }
  b.centre = Pose2(0.5 * (x0 + x1), 0.5 * (y0 + y1), NormalizeAngle(p_.theta[0] + 0.5 * (a0 + a1)));
  double r2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double dx = p_.x[i] - b.centre.x, dy = p_.y[i] - b.centre.y;
    r2 = std::max(r2, dx * dx + dy * dy);
  }
  b.r_m = std::sqrt(r2);
  b.dtheta_rad = 0.5 * (a1 - a0);
  return b;
}

void DoorParticleFilter::OnBeamsSelected() {
  // With the cloud bounded (BoundCloud), beam b's endpoint (robot frame q_b)
  // lands within r + |q_b| dtheta of where the cloud's centre puts it. A
  // beam whose disc around that point meets no door-listed cell cannot get
  // a door term from any particle. (The cells of larger discs are not
  // searched: those beams simply keep the per-particle test.)
  const std::vector<Vec2>& pts = beam_points();
  static_only_points_.clear();
  door_points_.clear();
  door_point_door_.clear();
  const int n = size();
  cloud_ = BoundCloud();  // also the candidate pre-selection's (OnWeighted)
  const CloudBound& cloud = cloud_;
  const double r = cloud.r_m, dtheta = cloud.dtheta_rad;
  const Pose2& centre = cloud.centre;
  constexpr double kMaxSearchedSlack = 1.0;  // m
  for (const Vec2& q : pts) {
    const double slack = r + q.norm() * dtheta;
    // The doors listed in the disc's cells: none, exactly one (any listed
    // cell a particle's endpoint falls in then lists that door alone), or
    // more (kMany; also for discs too large to search).
    constexpr int kNone = -2, kMany = -1;
    int door = n == 0 || slack > kMaxSearchedSlack ? kMany : kNone;
    if (door == kNone) {
      const double c = std::cos(centre.theta), s = std::sin(centre.theta);
      const double ex = centre.x + c * q.x() - s * q.y(), ey = centre.y + s * q.x() + c * q.y();
      // The door-grid cells the disc's bounding box touches (one field cell
      // of margin for the rounding of field indices).
      const double m = slack + field().resolution();
      auto cell = [&](double v, double v0, int size) {
        return std::clamp(static_cast<int>(std::floor((v - v0) / door_grid_res_)), 0, size - 1);
      };
      const int x0 = cell(ex - m, door_grid_x0_, door_grid_w_), x1 = cell(ex + m, door_grid_x0_, door_grid_w_);
      const int y0 = cell(ey - m, door_grid_y0_, door_grid_h_), y1 = cell(ey + m, door_grid_y0_, door_grid_h_);
      for (int y = y0; y <= y1 && door != kMany; ++y) {
        for (int x = x0; x <= x1 && door != kMany; ++x) {
          const size_t c = static_cast<size_t>(y) * door_grid_w_ + x;
          for (int j = door_cell_start_[c]; j < door_cell_start_[c + 1]; ++j) {
            if (door_cell_doors_[j] != door) door = door == kNone ? door_cell_doors_[j] : kMany;
          }
        }
      }
    }
    if (door == kNone) {
      static_only_points_.push_back(q);
    } else {
      door_points_.push_back(q);
      door_point_door_.push_back(door);
    }
  }
}

void DoorParticleFilter::AccumulateLogLikelihood(int begin, int end, double* log_lik) const {
  const std::vector<Vec2>& pts = door_points_;
  const size_t nb = pts.size();
  const LikelihoodField& f = field();
  // Per beam of the current particle: its static term, and the beams that
  // may have a door term (listed without branching from door_levels_, so
  // this first pass runs as MCL's loop does). Their door triples are
  // gathered for a block of particles and evaluated together.
  thread_local std::vector<float> end_static;
  thread_local std::vector<int> door_beams;
  thread_local DoorTriples triples;
  // Per particle of the block, where its triples start; the beams with more
  // than one triple (first triple, count).
  constexpr int kBlock = 64;
  std::array<size_t, kBlock + 1> particle_start;
  thread_local std::vector<std::pair<size_t, size_t>> shared_beams;
  end_static.resize(nb);
  door_beams.resize(nb);
  // What the loops read, in locals: nothing in them allocates or calls out,
  // so the compiler keeps these in registers rather than reloading them.
  const Vec2* const points = pts.data();
  const int* const point_door = door_point_door_.data();
  const int* const cell_start = door_cell_start_.data();
  const int* const cell_doors = door_cell_doors_.data();
  const Door* const doors = doors_.data();
  const Vec2* const ref_dir = ref_dir_.data();
  const double* const ref_angle = ref_angle_.data();
  const float* const means = mean_.data();
  const float* const vars = var_.data();
  const int grid_w = door_grid_w_;
  const uint16_t* const levels = door_levels_.data();
  const size_t field_w = static_cast<size_t>(f.width());
  const float log_p_min = f.log_p_min(), log_p_step = f.log_p_step(), log_p_outside = f.log_p_outside();
  float* const beam_static = end_static.data();
  int* const listed_beams = door_beams.data();
  for (int block = begin; block < end; block += kBlock) {
    const int block_end = std::min(end, block + kBlock);
    // At most a triple per door a cell lists, for every door beam.
    const size_t most = static_cast<size_t>(block_end - block) * nb * max_cell_doors_;
    if (triples.vx.size() < most) triples.Resize(most);
    if (shared_beams.size() < most) shared_beams.resize(most);
    float* const t_vx = triples.vx.data();
    float* const t_vy = triples.vy.data();
    float* const t_delta = triples.delta.data();
    float* const t_length = triples.length.data();
    float* const t_var = triples.var.data();
    float* const t_static = triples.static_term.data();
    std::pair<size_t, size_t>* const shared = shared_beams.data();
    size_t n = 0, n_shared = 0;  // triples, beams with more than one
    for (int i = block; i < block_end; ++i) {
      particle_start[i - block] = n;
      const double c = std::cos(p_.theta[i]), s = std::sin(p_.theta[i]);
      cos_theta_[i] = c;
      sin_theta_[i] = s;
      const double px = p_.x[i], py = p_.y[i];
      const size_t row = Row(i);
      double sum = 0.0;
      for (const Vec2& q : static_only_points_) {
        sum += f.LogLikelihood(px + c * q.x() - s * q.y(), py + s * q.x() + c * q.y());
      }
      int n_door = 0;
      for (size_t b = 0; b < nb; ++b) {
        const double ex = px + c * points[b].x() - s * points[b].y();
        const double ey = py + s * points[b].x() + c * points[b].y();
        int ix = 0, iy = 0;
        const bool inside = f.Locate(ex, ey, &ix, &iy);
        // (Outside, ix = iy = 0: cell 0 is read and not used.)
        const uint32_t level = levels[static_cast<size_t>(iy) * field_w + ix];
        const float best = inside ? log_p_min + log_p_step * static_cast<float>(level & 0xff) : log_p_outside;
        sum += best;
        beam_static[b] = best;
        // A door term is at most log(z_hit + z_rand / z_max), the static
        // term's maximum: an endpoint that already lies on a wall (within
        // ~3 cm) is not explained noticeably better by a leaf, and most cells
        // have no door (door_levels_' bit 8).
        listed_beams[n_door] = static_cast<int>(b);
        n_door += inside & (level >> 8);
      }
      log_lik[i] += sum;
      for (int m = 0; m < n_door; ++m) {
        const int b = listed_beams[m];
        const double ex = px + c * points[b].x() - s * points[b].y();
        const double ey = py + s * points[b].x() + c * points[b].y();
        // The door the plan found alone near this beam, else the list of
        // the cell the endpoint lies in.
        const int* first = point_door + b;
        const int* last = first + 1;
        if (*first < 0) {
          int ix = 0, iy = 0;
          f.Locate(ex, ey, &ix, &iy);  // inside: the beam is listed
          const int cell = (iy >> kDoorGridShift) * grid_w + (ix >> kDoorGridShift);
          first = cell_doors + cell_start[cell];
          last = cell_doors + cell_start[cell + 1];
        }
        if (last - first > 1) shared[n_shared++] = {n, static_cast<size_t>(last - first)};
        const float static_term = beam_static[b];
        for (const int* it = first; it != last; ++it, ++n) {
          const int k = *it;
          const Vec2& r = ref_dir[k];
          const double vx = ex - doors[k].hinge.x(), vy = ey - doors[k].hinge.y();
          t_vx[n] = static_cast<float>(r.x() * vx + r.y() * vy);
          t_vy[n] = static_cast<float>(r.x() * vy - r.y() * vx);
          t_delta[n] = static_cast<float>(means[row + k] - ref_angle[k]);
          t_length[n] = static_cast<float>(doors[k].length_m);
          t_var[n] = vars[row + k];
          t_static[n] = static_term;
        }
      }
    }
    particle_start[block_end - block] = n;
    if (n == 0) continue;
    // Eqs. (4)-(6) for the block's triples: each endpoint's distance to the
    // leaf at the particle's mean angle, the angle marginalised to first
    // order (variance sigma_hit^2 + (d dist / d a)^2 var(a)), as a gain over
    // the static term.
    DoorTermGains(door_term_, &triples, n);
    // Maximum-likelihood association between the static map and each door
    // near the beam: the hinge is both a grid cell and a leaf end, and the
    // better of the two counts it once: a beam near several doors keeps its
    // best gain.
    float* gain = triples.gain.data();
    for (size_t j = 0; j < n_shared; ++j) {
      const auto [first, count] = shared[j];
      gain[first] = *std::max_element(gain + first, gain + first + count);
      std::fill_n(gain + first + 1, count - 1, 0.0f);
    }
    for (int i = block; i < block_end; ++i) {
      double sum = 0.0;
      for (size_t j = particle_start[i - block]; j < particle_start[i - block + 1]; ++j) sum += gain[j];
      log_lik[i] += sum;
    }
  }
}

void DoorParticleFilter::SetSegmentGeometry() {
  segment_geometry_.resize(segments_.size());
  for (size_t i = 0; i < segments_.size(); ++i) {
    const Vec2 v = segments_[i].b - segments_[i].a;
    SegmentGeometry& g = segment_geometry_[i];
    g.length = v.norm();
    g.u = g.length > 0.0 ? Vec2(v / g.length) : Vec2(1.0, 0.0);
    g.heading = std::atan2(v.y(), v.x());
  }
}

void DoorParticleFilter::BuildSegmentHash() {
  // A square hash around the laser of (2 hash_half_)^2 cells holding segment
  // end points (2 * segment + end).
  const int side = 2 * hash_half_;
  hash_start_.assign(static_cast<size_t>(side) * side + 1, 0);
  auto cell_of = [&](const Vec2& p) -> int {
    const int cx = static_cast<int>(std::floor(p.x() / hash_res_)) + hash_half_;
    const int cy = static_cast<int>(std::floor(p.y() / hash_res_)) + hash_half_;
    if (cx < 0 || cy < 0 || cx >= side || cy >= side) return -1;
    return cy * side + cx;
  };
  for (const ScanSegment& s : segments_) {
    for (const Vec2* e : {&s.a, &s.b}) {
      const int c = cell_of(*e);
      if (c >= 0) ++hash_start_[c + 1];
    }
  }
  for (size_t i = 1; i < hash_start_.size(); ++i) hash_start_[i] += hash_start_[i - 1];
  hash_items_.assign(hash_start_.back(), 0);
  hash_fill_.assign(hash_start_.begin(), hash_start_.end() - 1);
  for (size_t si = 0; si < segments_.size(); ++si) {
    const ScanSegment& s = segments_[si];
    for (int end = 0; end < 2; ++end) {
      const int c = cell_of(end == 0 ? s.a : s.b);
      if (c >= 0) hash_items_[hash_fill_[c]++] = static_cast<int>(2 * si + end);
    }
  }
  // The cells each segment's body passes through (sampled at a third of a
  // cell), for the flush-door fallback: a door's hinge then only meets the
  // segments that pass near it.
  body_start_.assign(static_cast<size_t>(side) * side + 1, 0);
  body_pairs_.clear();
  for (size_t si = 0; si < segments_.size(); ++si) {
    const ScanSegment& s = segments_[si];
    const int steps = static_cast<int>(std::ceil(s.length() / (hash_res_ / 3.0))) + 1;
    int last = -1;
    for (int k = 0; k <= steps; ++k) {
      const int c = cell_of(s.a + (s.b - s.a) * (double(k) / steps));
      if (c >= 0 && c != last) body_pairs_.emplace_back(c, static_cast<int>(si));
      last = c;
    }
  }
  for (const auto& [c, si] : body_pairs_) ++body_start_[c + 1];
  for (size_t i = 1; i < body_start_.size(); ++i) body_start_[i] += body_start_[i - 1];
  body_items_.assign(body_start_.back(), 0);
  hash_fill_.assign(body_start_.begin(), body_start_.end() - 1);
  for (const auto& [c, si] : body_pairs_) body_items_[hash_fill_[c]++] = si;
}

namespace {

// A laser pose with its rotation precomputed: maps map points into the laser
// frame without trigonometry.
struct LaserFrame {
  Pose2 pose;
  double c, s;
  explicit LaserFrame(const Pose2& map_T_laser)
      : pose(map_T_laser), c(std::cos(map_T_laser.theta)), s(std::sin(map_T_laser.theta)) {}
  // With the rotation's cos and sin already known.
  LaserFrame(const Pose2& map_T_laser, double cos_theta, double sin_theta)
      : pose(map_T_laser), c(cos_theta), s(sin_theta) {}
  Vec2 ToLaser(const Vec2& p) const {
    const double dx = p.x() - pose.x, dy = p.y() - pose.y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
};

}  // namespace

bool DoorParticleFilter::ObserveDoor(int k, const Pose2& map_T_laser, double prior,
                                     double* angle) const {
  // Every segment is a candidate here (the per-particle paths narrow them down
  // with the hash or the pre-selection first).
  std::vector<int> ends(2 * segments_.size()), bodies(segments_.size());
  for (size_t i = 0; i < ends.size(); ++i) ends[i] = static_cast<int>(i);
  for (size_t i = 0; i < bodies.size(); ++i) bodies[i] = static_cast<int>(i);
  return MatchDoor(k, LaserFrame(map_T_laser), prior, ends.data(), static_cast<int>(ends.size()),
                   bodies.data(), static_cast<int>(bodies.size()), bodies.data(),
                   static_cast<int>(bodies.size()), angle);
}

template <typename Frame>
bool DoorParticleFilter::ObserveDoorFrom(int k, const Frame& frame, double prior,
                                         double* angle) const {
  // Candidates from the hash cells around the hinge (1 to 4 per look-up).
  const Vec2 h = frame.ToLaser(doors_[k].hinge);
  const int side = 2 * hash_half_;
  std::array<int, 64> ends, bodies;
  int n_ends = 0, n_bodies = 0;
  auto gather = [&](double r, const std::vector<int>& start, const std::vector<int>& items,
                    std::array<int, 64>* out, int* n) {
    const int x0 = std::max(0, static_cast<int>(std::floor((h.x() - r) / hash_res_)) + hash_half_);
    const int x1 = std::min(side - 1, static_cast<int>(std::floor((h.x() + r) / hash_res_)) + hash_half_);
    const int y0 = std::max(0, static_cast<int>(std::floor((h.y() - r) / hash_res_)) + hash_half_);
    const int y1 = std::min(side - 1, static_cast<int>(std::floor((h.y() + r) / hash_res_)) + hash_half_);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        for (int j = start[y * side + x]; j < start[y * side + x + 1] && *n < 64; ++j) {
          (*out)[(*n)++] = items[j];
        }
      }
    }
  };
  gather(options_.hinge_match_m, hash_start_, hash_items_, &ends, &n_ends);
  gather(doors_[k].length_m + options_.hinge_match_m, body_start_, body_items_, &bodies, &n_bodies);
  return MatchDoor(k, frame, prior, ends.data(), n_ends, bodies.data(), n_bodies, bodies.data(),
                   n_bodies, angle);
}

double DoorParticleFilter::OpeningOf(int k, double map_heading_rad) const {
  // Wrapped to within pi of the range's middle.
  const Door& d = doors_[k];
  const double mid = 0.5 * (d.opening_min_rad + d.opening_max_rad);
  double a = map_heading_rad - d.closed_heading_rad - mid;
  // (Headings here are sums of a few normalised angles: a couple of turns at
  // most, and this is cheaper than floor, which baseline x86-64 has no
  // instruction for.)
  if (!(std::abs(a) < 8.0 * M_PI)) return mid + NormalizeAngle(a);  // (and NaN)
  while (a >= M_PI) a -= 2.0 * M_PI;
  while (a < -M_PI) a += 2.0 * M_PI;
  return mid + a;
}

template <typename Frame>
bool DoorParticleFilter::MatchDoor(int k, const Frame& frame, double prior, const int* ends,
                                   int n_ends, const int* partial, int n_partial,
                                   const int* flush, int n_flush, double* angle) const {
  // Segment lengths and headings are the scan's (SetSegments): only the hinge
  // moves into each particle's laser frame, and a segment's opening angle is
  // the particle's laser heading plus the segment's.
  const Door& d = doors_[k];
  const double theta = frame.pose.theta;
  const Vec2 h = frame.ToLaser(d.hinge);  // the hinge in the laser frame
  const double lo = d.opening_min_rad - options_.range_margin_rad;
  const double hi = d.opening_max_rad + options_.range_margin_rad;
  auto in_range = [&](double a) { return a >= lo && a <= hi; };

  // A segment with an end near the hinge, of similar length, heading inside
  // the opening range (Fig. 3, segment 4).
  double best_dist2 = options_.hinge_match_m * options_.hinge_match_m;
  bool found = false;
  for (int j = 0; j < n_ends; ++j) {
    const int si = ends[j] / 2;
    const SegmentGeometry& g = segment_geometry_[si];
    const bool at_a = ends[j] % 2 == 0;
    const Vec2& near_end = at_a ? segments_[si].a : segments_[si].b;
    const double dist2 = (near_end - h).squaredNorm();
    if (dist2 >= best_dist2) continue;
    if (g.length < options_.min_length_fraction * d.length_m ||
        g.length > options_.max_length_fraction * d.length_m) {
      continue;
    }
    const double a = OpeningOf(k, theta + (at_a ? g.heading : g.heading + M_PI));
    if (!in_range(a)) continue;
    best_dist2 = dist2;
    *angle = a;
    found = true;
  }
  if (found) return true;

  // A leaf seen only in part (its hinge end hidden behind the frame when seen
  // at a glancing angle): a segment on the leaf's line, running away from
  // the hinge and lying within the leaf's length.
  const double reach2 = std::pow(d.length_m + options_.hinge_match_m, 2);
  double best_line = options_.partial_line_distance_m;
  for (int j = 0; j < n_partial; ++j) {
    const ScanSegment& s = segments_[partial[j]];
    const SegmentGeometry& g = segment_geometry_[partial[j]];
    // Cheap tests first: a piece of the leaf is no longer than the leaf, and
    // both its ends lie within the leaf's reach of the hinge.
    if (g.length < options_.partial_min_length_fraction * d.length_m ||
        g.length > d.length_m + options_.hinge_match_m) {
      continue;
    }
    const double ta2 = (s.a - h).squaredNorm(), tb2 = (s.b - h).squaredNorm();
    if (ta2 > reach2 || tb2 > reach2) continue;
    const double gap = std::abs(Cross(g.u, h - s.a));
    if (gap >= best_line) continue;
    const double a = OpeningOf(k, theta + (ta2 < tb2 ? g.heading : g.heading + M_PI));
    if (!in_range(a)) continue;
    best_line = gap;
    *angle = a;
    found = true;
  }
  if (found) return true;

  // The fallback (Fig. 3, door 2): a door parallel to the adjacent wall merges
  // with it into a longer segment that passes close to the hinge.
  const double m = options_.hinge_match_m;
  double best_gap = options_.flush_distance_m;
  for (int j = 0; j < n_flush; ++j) {
    const ScanSegment& s = segments_[flush[j]];
    const SegmentGeometry& g = segment_geometry_[flush[j]];
    const double len = g.length;
    if (len <= d.length_m) continue;
    const double t = g.u.dot(h - s.a);
    if (t < -m || t > len + m) continue;
    const double gap = std::abs(Cross(g.u, h - s.a));
    if (gap >= best_gap) continue;
    const double a1 = OpeningOf(k, theta + g.heading), a2 = OpeningOf(k, theta + g.heading + M_PI);
    // The segment must cover the whole leaf at that angle, free end included:
    // a wall that merely passes the hinge of an open door (whose doorway then
    // breaks the wall) must not read as a closed door. At a1 the leaf runs
    // from the hinge along the segment's direction (its free end at t + L on
    // the line), at a2 against it (t - L).
    auto covers = [&](double a, double t_free) {
      return in_range(a) && t_free >= -m && t_free <= len + m;
    };
    const bool ok1 = covers(a1, t + d.length_m), ok2 = covers(a2, t - d.length_m);
    if (!ok1 && !ok2) continue;
    best_gap = gap;
    *angle = ok1 && ok2 ? (std::abs(a1 - prior) < std::abs(a2 - prior) ? a1 : a2) : ok1 ? a1 : a2;
    found = true;
  }
  return found;
}

void DoorParticleFilter::PrefilterCandidates(const Pose2& robot_T_laser) {
  // Bound the whole particle cloud (BoundCloud): every particle's laser
  // lies within r_m of the centre's laser and its heading within dtheta. A
  // scan point p then lands, for any particle, within r_m + |p| dtheta of
  // where the centre puts it, so a segment that is farther than that from a
  // door's hinge cannot match the door for any particle. In tracking this
  // leaves each door a handful of candidates (or none); a spread-out cloud
  // (global localization) uses the hash instead.
  prefiltered_ = false;
  if (size() == 0) return;
  const CloudBound& cloud = cloud_;  // this update's (OnBeamsSelected, OnStationaryScan)
  const Pose2 ref = cloud.centre * robot_T_laser;
  const double c = std::cos(ref.theta), s = std::sin(ref.theta);
  const double dtheta = cloud.dtheta_rad;
  // Laser positions differ by the robot offsets plus the mount's arm turned
  // by the heading difference (at most |mount| * dtheta).
  const double r = cloud.r_m + robot_T_laser.translation().norm() * dtheta;
  if (r > options_.prefilter_max_spread_m || dtheta > options_.prefilter_max_spread_rad) return;
  prefiltered_ = true;
  auto to_map = [&](const Vec2& p) {
    return Vec2(ref.x + c * p.x() - s * p.y(), ref.y + s * p.x() + c * p.y());
  };
  cand_end_start_.assign(doors_.size() + 1, 0);
  cand_partial_start_.assign(doors_.size() + 1, 0);
  cand_flush_start_.assign(doors_.size() + 1, 0);
  cand_ends_.clear();
  cand_partial_.clear();
  cand_flush_.clear();
  const double range = options_.observation_range_m + r;
  for (int k = 0; k < num_doors(); ++k) {
    const Door& d = doors_[k];
    if ((d.hinge - ref.translation()).norm() <= range) {
      // Lengths do not depend on the pose, and a segment's opening angle
      // differs from the reference particle's by the heading difference
      // (at most dtheta): both narrow the candidates exactly.
      const double lo = d.opening_min_rad - options_.range_margin_rad - dtheta;
      const double hi = d.opening_max_rad + options_.range_margin_rad + dtheta;
      for (size_t si = 0; si < segments_.size(); ++si) {
        const ScanSegment& sg = segments_[si];
        const SegmentGeometry& g = segment_geometry_[si];
        if (g.length < options_.partial_min_length_fraction * d.length_m) continue;
        const bool leaf_length = g.length >= options_.min_length_fraction * d.length_m &&
                                 g.length <= options_.max_length_fraction * d.length_m;
        for (int end = 0; end < 2; ++end) {
          if (!leaf_length) break;
          const Vec2& p = end == 0 ? sg.a : sg.b;
          const double a = OpeningOf(k, ref.theta + (end == 0 ? g.heading : g.heading + M_PI));
          if (a < lo || a > hi) continue;
          const double slack = r + p.norm() * dtheta;
          if ((to_map(p) - d.hinge).norm() <= options_.hinge_match_m + slack) {
            cand_ends_.push_back(static_cast<int>(2 * si + end));
          }
        }
        // The part-seen leaf and the flush door take the segment either way
        // round; each needs a heading in the range, the part-seen leaf a
        // length up to the leaf's, both ends within its reach of the hinge
        // and its line within partial_line_distance_m of the hinge, the
        // flush door a longer segment whose line passes within
        // flush_distance_m of the hinge, the hinge within hinge_match_m of
        // its ends and the leaf's free end on it. The line's offset from the
        // hinge and the hinge's position along it (from end a) move by at
        // most line_slack over the cloud: the direction turns by dtheta and
        // end a moves by its slack (kEps: rounding).
        const bool in_range1 = [&] {
          const double a1 = OpeningOf(k, ref.theta + g.heading);
          return a1 >= lo && a1 <= hi;
        }();
        const bool in_range2 = [&] {
          const double a2 = OpeningOf(k, ref.theta + g.heading + M_PI);
          return a2 >= lo && a2 <= hi;
        }();
        if (!in_range1 && !in_range2) continue;
        constexpr double kEps = 1e-9;
        auto slack_of = [&](const Vec2& p) { return r + p.norm() * dtheta + kEps; };
        const double slack_a = slack_of(sg.a), slack_b = slack_of(sg.b);
        const double slack = std::max(slack_a, slack_b);
        const Vec2 ma = to_map(sg.a), mb = to_map(sg.b);
        const Vec2 u(c * g.u.x() - s * g.u.y(), s * g.u.x() + c * g.u.y());
        const Vec2 w = d.hinge - ma;
        const double line_slack = (dtheta + kEps) * (w.norm() + slack_a) + slack_a;
        const double along = u.dot(w), off_line = std::abs(Cross(u, w));
        const double reach = d.length_m + options_.hinge_match_m;
        // The part-seen leaf runs from the segment's end nearer the hinge:
        // where that end is the same for every particle, only that way
        // round counts.
        const double ta = (ma - d.hinge).norm(), tb = (mb - d.hinge).norm();
        const bool way_a = in_range1 && !(ta - slack_a >= tb + slack_b);
        const bool way_b = in_range2 && !(ta + slack_a < tb - slack_b);
        if (g.length <= reach && std::max(ta, tb) <= reach + slack && (way_a || way_b) &&
            off_line - line_slack < options_.partial_line_distance_m) {
          cand_partial_.push_back(static_cast<int>(si));
        }
        const double m = options_.hinge_match_m;
        auto on_segment = [&](double t) { return t + line_slack >= -m && t - line_slack <= g.length + m; };
        if (g.length > d.length_m && off_line - line_slack < options_.flush_distance_m && on_segment(along) &&
            ((in_range1 && on_segment(along + d.length_m)) || (in_range2 && on_segment(along - d.length_m)))) {
          cand_flush_.push_back(static_cast<int>(si));
        }
      }
    }
    cand_end_start_[k + 1] = static_cast<int>(cand_ends_.size());
    cand_partial_start_[k + 1] = static_cast<int>(cand_partial_.size());
    cand_flush_start_[k + 1] = static_cast<int>(cand_flush_.size());
  }
}

void DoorParticleFilter::OnWeighted(const LaserScan& scan, const Pose2& robot_T_laser) {
  // Step 3 (Sec. IV-3): lines are extracted once per scan; each particle
  // looks for its doors in them from its own pose and updates its Kalman
  // filters with the observed angles. A particle's update depends only on
  // its pose and door filters, which resampling copies: when this update
  // resamples, only the particles drawn are updated, once per parent
  // (OnResample), else all of them (OnUpdated).
  extractor_.Extract(scan, &segments_);
  SetSegmentGeometry();
  PrefilterCandidates(robot_T_laser);
  if (!prefiltered_) BuildSegmentHash();
  // The doors worth looking for: with the pre-selection, those with
  // candidate segments; otherwise all of them.
  looked_for_.clear();
  for (int k = 0; k < num_doors(); ++k) {
    if (!prefiltered_ || cand_end_start_[k] != cand_end_start_[k + 1] ||
        cand_partial_start_[k] != cand_partial_start_[k + 1] ||
        cand_flush_start_[k] != cand_flush_start_[k + 1]) {
      looked_for_.push_back(k);
    }
  }
  mount_ = robot_T_laser;
  mount_cos_ = std::cos(robot_T_laser.theta);
  mount_sin_ = std::sin(robot_T_laser.theta);
  update_pending_ = true;  // observed_ is cleared where the update runs
}

void DoorParticleFilter::UpdateDoors(int i, int trig) {
  // Particle i's door filters from its pose; trig: the particle whose
  // heading's cos and sin the importance loop left (the same heading).
  if (looked_for_.empty()) return;
  const double r = options_.observation_sigma_rad * options_.observation_sigma_rad;
  const double range2 = options_.observation_range_m * options_.observation_range_m;
  const Pose2& mount = mount_;
  const double c = cos_theta_[trig], s = sin_theta_[trig];
  const double mc = mount_cos_, ms = mount_sin_;
  const LaserFrame frame(Pose2(p_.x[i] + c * mount.x - s * mount.y,
                               p_.y[i] + s * mount.x + c * mount.y, p_.theta[i] + mount.theta),
                         c * mc - s * ms, s * mc + c * ms);
  const size_t row = Row(i);
  for (const int k : looked_for_) {
    const Vec2 dv = doors_[k].hinge - frame.pose.translation();
    if (dv.squaredNorm() > range2) continue;
    double z;
    if (prefiltered_) {
      const int e0 = cand_end_start_[k], e1 = cand_end_start_[k + 1];
      const int p0 = cand_partial_start_[k], p1 = cand_partial_start_[k + 1];
      const int f0 = cand_flush_start_[k], f1 = cand_flush_start_[k + 1];
      if (!MatchDoor(k, frame, mean_[row + k], cand_ends_.data() + e0, e1 - e0,
                     cand_partial_.data() + p0, p1 - p0, cand_flush_.data() + f0, f1 - f0, &z)) {
        continue;
      }
    } else if (!ObserveDoorFrom(k, frame, mean_[row + k], &z)) {
      continue;
    }
    // The linear Kalman update of the door's opening angle.
    const double m = mean_[row + k], v = var_[row + k];
    const double gain = v / (v + r);
    mean_[row + k] = static_cast<float>(
        std::clamp(m + gain * (z - m), doors_[k].opening_min_rad, doors_[k].opening_max_rad));
    var_[row + k] = static_cast<float>((1.0 - gain) * v);
    observed_[row + k] = 1;
  }
}

void DoorParticleFilter::OnUpdated() {
  if (update_pending_) {
    observed_.assign(static_cast<size_t>(size()) * stride_, 0);
    pool().ParallelFor(size(), [&](int begin, int end) {
      for (int i = begin; i < end; ++i) UpdateDoors(i, i);
    });
    update_pending_ = false;
  }
  ComputeDoorEstimates();
}

void DoorParticleFilter::OnStationaryScan(const LaserScan& scan, const Pose2& robot_T_laser,
                                          double dt_s) {
  OnPredict(dt_s);
  ComputeHeadingTrig();
  cloud_ = BoundCloud();  // no importance step, hence no beam plan, computed it
  OnWeighted(scan, robot_T_laser);
  OnUpdated();
}

void DoorParticleFilter::ComputeHeadingTrig() {
  for (int i = 0; i < size(); ++i) {
    cos_theta_[i] = std::cos(p_.theta[i]);
    sin_theta_[i] = std::sin(p_.theta[i]);
  }
}

void DoorParticleFilter::ComputeDoorEstimates() {
  const int n = size();
  if (n == 0) return;
  const std::vector<double>& w = weights();
  // One pass over the rows: per door the weighted sums of the means, of
  // var + mean^2 (law of total variance: E[var] + Var[mean] = E[var + m^2] -
  // E[m]^2) and of the observed flags.
  // (Over the whole padded row, whose padding is zero: whole vectors.)
  std::vector<double> sums(3 * stride_, 0.0);
  double* const sum_m = sums.data();
  double* const sum_m2 = sum_m + stride_;
  double* const sum_obs = sum_m2 + stride_;
  const bool have_observed = !observed_.empty();
  for (int i = 0; i < n; ++i) {
    const float* m = mean_.data() + Row(i);
    const float* v = var_.data() + Row(i);
    const double wi = w[i];
    for (size_t k = 0; k < stride_; ++k) {
      sum_m[k] += wi * m[k];
      sum_m2[k] += wi * (v[k] + m[k] * m[k]);
    }
    if (have_observed) {
      const uint8_t* o = observed_.data() + Row(i);
      for (size_t k = 0; k < stride_; ++k) sum_obs[k] += wi * o[k];
    }
  }
  for (int k = 0; k < num_doors(); ++k) {
    const double mean = sum_m[k];
    const double var = std::max(0.0, sum_m2[k] - mean * mean);
    DoorEstimate& e = door_estimates_[k];
    ref_angle_[k] = mean;
    ref_dir_[k] = LeafDirection(k, mean);
    e.angle_rad = mean;
    e.std_rad = std::sqrt(var);
    e.state = doors_[k].Classify(mean);
    e.observed_weight = sum_obs[k];
  }
}

void DoorParticleFilter::OnResample(const std::vector<int>& parents) {
  // Step 4: each new particle carries its parent's door filters (a row copy
  // into the second buffer); injected particles start from the prior. With
  // this scan's door update pending (OnWeighted), only the first child of
  // each parent copies the parent's row and is updated; its siblings then
  // copy its row (low-variance resampling lists a parent's children
  // together).
  const int n = static_cast<int>(parents.size());
  next_mean_.resize(static_cast<size_t>(n) * stride_);
  next_var_.resize(next_mean_.size());
  auto first_child = [&](int m) { return m == 0 || parents[m] != parents[m - 1]; };
  first_children_.resize(n);
  int n_first = 0;
  for (int m = 0; m < n; ++m) {
    const int i = parents[m];
    if (i < 0 || (update_pending_ && !first_child(m))) continue;
    CopyRow(mean_.data() + Row(i), next_mean_.data() + Row(m));
    CopyRow(var_.data() + Row(i), next_var_.data() + Row(m));
    first_children_[n_first++] = m;
  }
  first_children_.resize(n_first);
  std::swap(mean_, next_mean_);
  std::swap(var_, next_var_);
  for (int m = 0; m < n; ++m) {
    if (parents[m] < 0) SetPrior(m);
  }
  if (!update_pending_) return;
  observed_.assign(static_cast<size_t>(n) * stride_, 0);
  pool().ParallelFor(static_cast<int>(first_children_.size()), [&](int begin, int end) {
    for (int j = begin; j < end; ++j) UpdateDoors(first_children_[j], parents[first_children_[j]]);
  });
  for (int m = 1; m < n; ++m) {
    if (parents[m] < 0 || first_child(m)) continue;
    CopyRow(mean_.data() + Row(m - 1), mean_.data() + Row(m));
    CopyRow(var_.data() + Row(m - 1), var_.data() + Row(m));
    CopyRow(observed_.data() + Row(m - 1), observed_.data() + Row(m));
  }
  update_pending_ = false;
}

}  // namespace doornav::localization
