#include "core/occupancy_grid.h"

#include <stdexcept>

namespace doornav {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, const Pose2& origin)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_(origin) {
  if (width <= 0 || height <= 0 || !(resolution_m > 0.0)) {
    throw std::invalid_argument("OccupancyGrid: width, height and resolution must be positive");
  }
  log_odds_.assign(static_cast<size_t>(width) * height, 0.0f);
}

bool OccupancyGrid::operator==(const OccupancyGrid& o) const {
  return width_ == o.width_ && height_ == o.height_ && resolution_m_ == o.resolution_m_ &&
         origin_.x == o.origin_.x && origin_.y == o.origin_.y &&
         origin_.theta == o.origin_.theta && occupied_thresh_ == o.occupied_thresh_ &&
         free_thresh_ == o.free_thresh_ && log_odds_ == o.log_odds_;
}

}  // namespace doornav
