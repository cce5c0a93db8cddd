#ifndef DOORNAV_LOCALIZATION_DOOR_FILTER_H_
#define DOORNAV_LOCALIZATION_DOOR_FILTER_H_

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/door.h"
#include "core/line_extraction.h"
#include "localization/door_term.h"
#include "localization/particle_filter.h"

namespace doornav::localization {

// Parameters of the door-aware filter beyond MCL's (the paper leaves their
// values open; these are our choices, documented in the README).
struct DoorFilterOptions {
  // Door state transition d_t = d_{t-1} + eps, eps ~ N(0, sigma_d^2 * dt):
  // sigma_d per square root of a second of elapsed time.
  double sigma_d_rad = 0.05;
  // Initial belief: the middle of the opening range with this standard
  // deviation as a fraction of the range's span (0.5: +-1 sigma covers it).
  double initial_std_fraction = 0.5;
  // Leaf boards are this thick; beams hit their face, half of it off the
  // leaf's centre line.
  double leaf_thickness_m = 0.04;
  // A beam may be explained by a door when its endpoint lies within the leaf
  // length plus this margin of the hinge.
  double association_margin_m = 0.3;
  // Door state update (Sec. IV-3): a segment observes a door when one end lies
  // within hinge_match_m of the hinge, its length is within
  // [min_length_fraction, max_length_fraction] of the leaf's, and its heading
  // lies in the opening range (widened by range_margin_rad).
  double hinge_match_m = 0.15;
  double min_length_fraction = 0.6;
  double max_length_fraction = 1.25;
  double range_margin_rad = 0.15;
  // A leaf seen in part (hinge end hidden): a segment at least this fraction
  // of the leaf long, on the leaf's line and within its length.
  double partial_min_length_fraction = 0.3;
  // ...whose line passes this close to the hinge (looser than the flush test:
  // a short piece's line swings with a few centimetres of pose error).
  double partial_line_distance_m = 0.1;
  // The fallback for doors flush with a wall: a segment longer than the leaf
  // passing within flush_distance_m of the hinge.
  double flush_distance_m = 0.05;
  // Standard deviation of an angle observation from a segment.
  double observation_sigma_rad = 0.05;
  // Doors farther than this from a particle are not looked for in the scan.
  double observation_range_m = 8.0;
  // Beams whose static log-likelihood is within this of its maximum (an
  // endpoint within ~3 cm of a wall at sigma_hit 0.1 m) skip the door terms.
  double skip_door_below_max = 0.05;
  // Candidate pre-selection for the door state update applies while every
  // particle lies within these of one another (tracking).
  double prefilter_max_spread_m = 2.0;
  double prefilter_max_spread_rad = 0.5;
  LineExtractionOptions lines;
};

// A door's estimate over all particles.
struct DoorEstimate {
  double angle_rad = 0.0;    // weighted mean of the particles' means
  double std_rad = 0.0;      // law of total variance across particles
  DoorState state = DoorState::kClosed;
  double observed_weight = 0.0;  // weight share of particles that observed it this update
};


// The Rao-Blackwellized particle filter of Sec. IV: particles over the
// trajectory, and per particle and door a 1-D Kalman filter (mean, variance)
// over the door's opening angle (Eq. 3). Door states are flat arrays of
// float (particles x doors), copied row by row into a second buffer on
// resampling.
class DoorParticleFilter : public ParticleFilter {
 public:
  DoorParticleFilter(const OccupancyGrid& static_grid, std::vector<Door> doors,
                     const MclOptions& mcl, const DoorFilterOptions& options,
                     double range_max_m, uint64_t seed);

  const std::vector<Door>& doors() const { return doors_; }
  int num_doors() const { return static_cast<int>(doors_.size()); }
  // Per-door estimates of the last update.
  const std::vector<DoorEstimate>& door_estimates() const { return door_estimates_; }
  // One particle's Kalman filter for a door.
  double door_mean(int particle, int door) const { return mean_[Row(particle) + door]; }
  double door_var(int particle, int door) const { return var_[Row(particle) + door]; }
  void SetDoorState(int particle, int door, double mean_rad, double var_rad2) {
    mean_[Row(particle) + door] = mean_rad;
    var_[Row(particle) + door] = var_rad2;
  }
  const std::vector<ScanSegment>& segments() const { return segments_; }
  // Whether the last door state update matched doors against candidates
  // pre-selected for the whole cloud (tracking) rather than per particle.
  bool preselected() const { return prefiltered_; }

  // The distance from `p` to door k's leaf face at angle `a`, and its
  // derivative with respect to a (for Eq. 6's first-order marginalisation).
  double LeafDistance(int door, double angle_rad, const Vec2& p, double* d_dist_d_angle) const;

  // The door term of Eqs. (5)-(6), log p, for an endpoint dist_m from the
  // leaf face where d dist / d angle is d_dist_d_angle and the angle's
  // variance angle_var_rad2: computed as the importance loop computes it
  // (DoorTermModel), for tests against LikelihoodField's.
  double DoorTermLogLikelihood(double dist_m, double d_dist_d_angle, double angle_var_rad2) const;

  // The angle observation the scan's segments give of door k from laser pose
  // map_T_laser, near `prior_angle_rad` (for the flush-with-wall fallback's
  // orientation); false when no segment observes it.
  bool ObserveDoor(int door, const Pose2& map_T_laser, double prior_angle_rad,
                   double* angle_rad) const;

 protected:
  void OnInit(int n) override;
  void OnPredict(double dt_s) override;
  void OnBeamsSelected() override;
  void AccumulateLogLikelihood(int begin, int end, double* log_lik) const override;
  void OnWeighted(const LaserScan& scan, const Pose2& robot_T_laser) override;
  void OnResample(const std::vector<int>& parents) override;
  void OnUpdated() override;
  // While the robot stands, doors are still predicted and observed (their
  // Kalman filters updated per particle); poses and weights stay as they are.
  void OnStationaryScan(const LaserScan& scan, const Pose2& robot_T_laser, double dt_s) override;

 private:
  template <typename Frame>
  bool ObserveDoorFrom(int door, const Frame& frame, double prior_angle_rad, double* angle) const;
  // Matches door k against candidate segment end points (2 * segment + end),
  // candidate pieces of a part-seen leaf and candidate long segments (flush
  // fallback).
  template <typename Frame>
  bool MatchDoor(int door, const Frame& frame, double prior_angle_rad, const int* ends,
                 int n_ends, const int* partial, int n_partial, const int* flush, int n_flush,
                 double* angle) const;
  void PrefilterCandidates(const Pose2& robot_T_laser);
  // A pose every particle lies within r_m and dtheta_rad of.
  struct CloudBound {
    Pose2 centre;
    double r_m = 0.0, dtheta_rad = 0.0;
  };
  CloudBound BoundCloud() const;
  CloudBound cloud_;  // this update's, for the beam plan and the pre-selection
  // The opening angle of door k for a leaf with this map heading, wrapped to
  // within pi of the middle of its range.
  double OpeningOf(int k, double map_heading_rad) const;
  void SetSegmentGeometry();
  // Rows are stride_ entries apart: the door count rounded up to whole
  // pieces of four, which CopyRow copies without a library call.
  size_t Row(int particle) const { return static_cast<size_t>(particle) * stride_; }
  template <typename T>
  void CopyRow(const T* from, T* to) const {
    for (size_t k = 0; k < stride_; k += 4) std::memcpy(to + k, from + k, 4 * sizeof(T));
  }
  size_t stride_ = 0;
  void SetPrior(int particle);
  void BuildDoorGrid();
  void BuildSegmentHash();
  void ComputeDoorEstimates();
  // This scan's door state update (Step 3) for particle i, whose heading's
  // cos and sin are those the importance loop left at index trig.
  void UpdateDoors(int i, int trig);
  // The update's door look-up: the doors with candidate segments, the laser
  // mount (and its rotation's cos and sin), and whether the particles' door
  // filters still await the scan.
  std::vector<int> looked_for_, first_children_;
  Pose2 mount_;
  double mount_cos_ = 1.0, mount_sin_ = 0.0;
  bool update_pending_ = false;

  std::vector<Door> doors_;
  DoorFilterOptions options_;
  std::vector<float> mean_, var_, next_mean_, next_var_;  // float: a row copies in half the time
  std::vector<double> variance_cap_;  // per door: the initial belief's variance
  Vec2 LeafDirection(int door, double angle_rad) const {
    const double phi = doors_[door].closed_heading_rad + angle_rad;
    return {std::cos(phi), std::sin(phi)};
  }
  // Per particle x door, whether this update observed it (not carried
  // through resampling: the estimate that reads it comes before).
  std::vector<uint8_t> observed_;
  // cos and sin of each particle's heading, from the importance loop for the
  // door state update that follows it (sized in OnPredict).
  mutable std::vector<double> cos_theta_, sin_theta_;
  void ComputeHeadingTrig();

  // Which doors may explain an endpoint: a coarse grid over the map holding,
  // per cell, the doors whose swept disc (plus margin) reaches it (CSR).
  static constexpr int kDoorGridShift = 2;
  // Each door's estimate at the last update and its leaf direction: the
  // importance loop turns endpoints into this frame and each particle's
  // leaf by its mean's difference from it.
  std::vector<double> ref_angle_;
  std::vector<Vec2> ref_dir_;
  double door_grid_res_ = 0.1;
  int door_grid_w_ = 0, door_grid_h_ = 0;
  double door_grid_x0_ = 0, door_grid_y0_ = 0;
  std::vector<int> door_cell_start_, door_cell_doors_;
  size_t max_cell_doors_ = 1;  // the most doors one cell lists
  // Per likelihood-field cell: its level in the field's table (low byte) and
  // whether an endpoint there may get a door term (bit 8: its door-grid cell
  // lists a door and its static term is below skip_door_below_max of the
  // maximum). One load gives the importance loop both.
  std::vector<uint16_t> door_levels_;
  void BuildDoorLevels();

  // The update's beams split (OnBeamsSelected) into those whose endpoint no
  // particle can put in a cell listing a door (the static term alone, as
  // MCL's loop) and the rest; with a spread-out cloud all are in the rest.
  std::vector<Vec2> static_only_points_, door_points_;
  // Per door point: the one door that may explain it for every particle,
  // or -1 (look it up in the door grid per particle).
  std::vector<int> door_point_door_;

  // Segments of the current scan, in the laser frame, and a hash of their end
  // points for the hinge look-up.
  LineExtractor extractor_;
  std::vector<ScanSegment> segments_;
  // Per segment, in the laser frame: length, unit direction a -> b, heading.
  struct SegmentGeometry {
    double length = 0.0;
    Vec2 u = Vec2::UnitX();
    double heading = 0.0;
  };
  std::vector<SegmentGeometry> segment_geometry_;
  std::vector<int> body_start_, body_items_;
  std::vector<std::pair<int, int>> body_pairs_;  // (cell, segment)
  double hash_res_ = 0.5;
  int hash_half_ = 64;  // cells from the laser to the hash's edge
  std::vector<int> hash_start_, hash_items_, hash_fill_;
  // Per-door candidate segments valid for every particle (see
  // PrefilterCandidates); unused when the cloud is too spread out.
  bool prefiltered_ = false;
  std::vector<int> cand_end_start_, cand_ends_, cand_partial_start_, cand_partial_,
      cand_flush_start_, cand_flush_;
  std::vector<DoorEstimate> door_estimates_;

  DoorTermModel door_term_;
};

}  // namespace doornav::localization

#endif  // DOORNAV_LOCALIZATION_DOOR_FILTER_H_
