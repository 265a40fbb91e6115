#include "coop_explore/common/beam_directions.h"

#include <cmath>

namespace coop_explore {

std::shared_ptr<const std::vector<Eigen::Vector2d>> BeamDirections(double angle_min_rad,
                                                                   double angle_increment_rad,
                                                                   size_t count) {
  struct Cached {
    double angle_min_rad = 0.0, angle_increment_rad = 0.0;
    std::shared_ptr<const std::vector<Eigen::Vector2d>> directions;
  };
  thread_local Cached cached;
  if (cached.directions != nullptr && cached.directions->size() == count &&
      cached.angle_min_rad == angle_min_rad && cached.angle_increment_rad == angle_increment_rad)
    return cached.directions;
  auto directions = std::make_shared<std::vector<Eigen::Vector2d>>(count);
  for (size_t k = 0; k < count; ++k) {
    const double a = angle_min_rad + static_cast<double>(k) * angle_increment_rad;
    (*directions)[k] = Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  cached = {angle_min_rad, angle_increment_rad, directions};
  return directions;
}

}  // namespace coop_explore
