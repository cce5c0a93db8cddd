#include "localization/likelihood_field.h"

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace doornav::localization {

LikelihoodField::LikelihoodField(const OccupancyGrid& grid, const LikelihoodFieldOptions& options,
                                 double range_max_m)
    : options_(options), range_max_m_(range_max_m) {
  const int s = std::max(1, options.subdivision);
  width_ = grid.width() * s;
  height_ = grid.height() * s;
  origin_x_ = grid.origin().x;
  origin_y_ = grid.origin().y;
  const double res = grid.resolution() / s;
  inv_res_ = 1.0 / res;

  // distanceTransform measures the distance to the nearest zero pixel: mark
  // occupied cells 0, everything else 255.
  cv::Mat src(height_, width_, CV_8UC1, cv::Scalar(255));
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      if (grid.State(CellIndex{x, y}) == CellState::kOccupied) {
        src(cv::Rect(x * s, y * s, s, s)).setTo(cv::Scalar(0));
      }
    }
  }
  cv::Mat dist;
  cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  distance_.resize(static_cast<size_t>(width_) * height_);
  log_p_.resize(distance_.size());
  const double log_max = LogLikelihoodOfDistance(0.0);
  log_p_min_ = static_cast<float>(LogLikelihoodOfDistance(options.max_distance_m));
  log_p_step_ = static_cast<float>((log_max - log_p_min_) / 255.0);
  for (int y = 0; y < height_; ++y) {
    const float* row = dist.ptr<float>(y);
    for (int x = 0; x < width_; ++x) {
      const size_t i = static_cast<size_t>(y) * width_ + x;
      // The transform measures centre to centre; the obstacle's face is half
      // a field cell nearer.
      distance_[i] = std::min(static_cast<float>(std::max(0.0, (row[x] - 0.5) * res)),
                              static_cast<float>(options.max_distance_m));
      const double q = (LogLikelihoodOfDistance(distance_[i]) - log_p_min_) / log_p_step_;
      log_p_[i] = static_cast<uint8_t>(std::clamp(std::lround(q), 0L, 255L));
    }
  }
  log_p_outside_ = static_cast<float>(LogLikelihoodOfDistance(options.max_distance_m));
}

double LikelihoodField::LogLikelihoodOfDistance(double d, double variance) const {
  const double sigma2 = options_.sigma_hit_m * options_.sigma_hit_m;
  const double hit = options_.z_hit * std::sqrt(sigma2 / variance) * std::exp(-d * d / (2.0 * variance));
  return std::log(hit + options_.z_rand / range_max_m_);
}

}  // namespace doornav::localization
