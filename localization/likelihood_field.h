#ifndef DOORNAV_LOCALIZATION_LIKELIHOOD_FIELD_H_
#define DOORNAV_LOCALIZATION_LIKELIHOOD_FIELD_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/occupancy_grid.h"

namespace doornav::localization {

// The end-point (likelihood field) model (Thrun et al., Sec. 6.4), as in ROS
// amcl: a beam endpoint at distance d from the nearest occupied cell has
//   p = z_hit * exp(-d^2 / (2 sigma_hit^2)) + z_rand / range_max.
// The Gaussian is left unnormalised (as amcl does), so p <= z_hit + z_rand/z_max.
struct LikelihoodFieldOptions {
  double sigma_hit_m = 0.1;
  double z_hit = 0.9;
  double z_rand = 0.1;
  // Distances are capped here (amcl's laser_likelihood_max_dist); endpoints
  // outside the map count as this far from any obstacle, as in amcl.
  double max_distance_m = 2.0;
  // Field cells per map cell and axis: 2 gives a 2.5 cm field on a 5 cm map,
  // which halves the quantisation of endpoint distances.
  int subdivision = 2;
};

class LikelihoodField {
 public:
  LikelihoodField(const OccupancyGrid& grid, const LikelihoodFieldOptions& options,
                  double range_max_m);

  // log p for an endpoint at (x, y) in the map frame. The table holds log p
  // quantised to 8 bits (steps of ~0.02 over [log p_min, log p_max]): a 0.6 MB
  // table for the corridor stays in cache, which is what makes the particle
  // loop fast.
  float LogLikelihood(double x, double y) const {
    const double fx = (x - origin_x_) * inv_res_;
    const double fy = (y - origin_y_) * inv_res_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return log_p_outside_;
    const size_t i = static_cast<size_t>(static_cast<int>(fy)) * width_ + static_cast<int>(fx);
    return log_p_min_ + log_p_step_ * log_p_[i];
  }
  // The field cell holding (x, y); false outside the field.
  bool Locate(double x, double y, int* ix, int* iy) const {
    const double fx = (x - origin_x_) * inv_res_;
    const double fy = (y - origin_y_) * inv_res_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return false;
    *ix = static_cast<int>(fx);
    *iy = static_cast<int>(fy);
    return true;
  }
  float LogLikelihoodAt(int ix, int iy) const {
    return log_p_min_ + log_p_step_ * log_p_[static_cast<size_t>(iy) * width_ + ix];
  }
  float log_p_outside() const { return log_p_outside_; }
  // The quantised table itself: log p at cell index iy * width + ix is
  // log_p_min() + log_p_step() * levels()[index] (LogLikelihoodAt).
  const std::vector<uint8_t>& levels() const { return log_p_; }
  float log_p_min() const { return log_p_min_; }
  float log_p_step() const { return log_p_step_; }

  // Distance (m, capped) to the nearest occupied cell.
  float Distance(double x, double y) const {
    const int ix = static_cast<int>(std::floor((x - origin_x_) * inv_res_));
    const int iy = static_cast<int>(std::floor((y - origin_y_) * inv_res_));
    if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return options_.max_distance_m;
    return distance_[static_cast<size_t>(iy) * width_ + ix];
  }
  // The same model for a distance measured otherwise (e.g. to a door leaf),
  // with the Gaussian's variance replaced by `variance_m2` and normalised
  // relative to sigma_hit so that variance_m2 = sigma_hit^2 gives the static
  // model exactly.
  double LogLikelihoodOfDistance(double d_m, double variance_m2) const;
  double LogLikelihoodOfDistance(double d_m) const {
    return LogLikelihoodOfDistance(d_m, options_.sigma_hit_m * options_.sigma_hit_m);
  }

  const LikelihoodFieldOptions& options() const { return options_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return 1.0 / inv_res_; }
  double origin_x() const { return origin_x_; }
  double origin_y() const { return origin_y_; }
  const std::vector<float>& distances() const { return distance_; }

 private:
  LikelihoodFieldOptions options_;
  double range_max_m_;
  int width_ = 0, height_ = 0;
  double origin_x_ = 0, origin_y_ = 0, inv_res_ = 1;
  std::vector<float> distance_;
  std::vector<uint8_t> log_p_;
  float log_p_min_ = 0, log_p_step_ = 0;
  float log_p_outside_ = 0;
};

}  // namespace doornav::localization

#endif  // DOORNAV_LOCALIZATION_LIKELIHOOD_FIELD_H_
