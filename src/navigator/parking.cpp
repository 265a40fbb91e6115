#include "coop_explore/navigator/parking.h"

#include <cassert>
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "coop_explore/common/wavefront.h"

namespace coop_explore {

std::vector<std::string> ParkingOptions::Validate() const {
  std::vector<std::string> p;
  if (!(clearance_m >= 0.0 && clearance_m <= 10.0)) p.push_back("parking_clearance_m must be in [0, 10]");
  if (!(search_m > 0.0 && search_m <= 200.0)) p.push_back("parking_search_m must be in (0, 200]");
  return p;
}

namespace {

// Distance (m) from each cell centre to the nearest occupied or unknown cell centre, capped at
// cap_m (also where the map has no such cell).
std::vector<float> ObstacleClearance(const Costmap& costmap, double cap_m) {
  const GridGeometry& g = costmap.geometry;
  cv::Mat free_cells(g.height, g.width, CV_8UC1);
  bool any_obstacle = false;
  for (int y = 0; y < g.height; ++y) {
    uint8_t* row = free_cells.ptr<uint8_t>(y);
    for (int x = 0; x < g.width; ++x) {
      const bool obstacle = !costmap.isFree(g.index(x, y));
      row[x] = obstacle ? 0 : 255;
      any_obstacle |= obstacle;
    }
  }
  std::vector<float> clearance(static_cast<size_t>(g.size()), static_cast<float>(cap_m));
  if (!any_obstacle) return clearance;
  cv::Mat distance;
  cv::distanceTransform(free_cells, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  for (int y = 0; y < g.height; ++y) {
    const float* row = distance.ptr<float>(y);
    for (int x = 0; x < g.width; ++x)
      clearance[static_cast<size_t>(g.index(x, y))] =
          std::min(static_cast<float>(cap_m), static_cast<float>(row[x] * g.resolution_m));
  }
  return clearance;
}

bool AwayFrom(const std::vector<Eigen::Vector2d>& places, const Eigen::Vector2d& p, double distance_m) {
  for (const Eigen::Vector2d& t : places)
    if (t.allFinite() && (t - p).squaredNorm() < distance_m * distance_m) return false;
  return true;
}

}  // namespace

std::optional<Eigen::Vector2d> FindParkingPlace(const Costmap& costmap, const std::vector<uint16_t>& penalty,
                                                const Eigen::Vector2d& position,
                                                const std::vector<Eigen::Vector2d>& taken,
                                                double arrival_tolerance_m, const ParkingOptions& options) {
  assert(penalty.size() == static_cast<size_t>(costmap.geometry.size()));
  const GridGeometry& g = costmap.geometry;
  const int start = g.worldToIndex(position);
  if (options.clearance_m <= 0.0 || start < 0) return std::nullopt;
  const double wanted_m = options.clearance_m + std::max(0.0, arrival_tolerance_m) + g.resolution_m;
  const std::vector<float> clearance = ObstacleClearance(costmap, wanted_m);
  const auto clear_by = [&](int cell, double distance_m) {
    return clearance[static_cast<size_t>(cell)] >= distance_m - 1e-6 &&
           AwayFrom(taken, g.indexToWorld(cell), distance_m);
  };
  if (clear_by(start, options.clearance_m)) return std::nullopt;
  WavefrontOptions wave_options;
  wave_options.max_cost = static_cast<uint32_t>(options.search_m / g.resolution_m * kStraightStep);
  wave_options.record_parents = false;
  wave_options.record_labels = false;
  const WavefrontResult wave = ComputeWavefront(g, penalty, {{start, 0, 0}}, wave_options);
  for (const int cell : wave.order)
    if (clear_by(cell, wanted_m)) return g.indexToWorld(cell);
  return std::nullopt;
}

}  // namespace coop_explore
