#ifndef COOP_EXPLORE_OPERATOR_MOVING_OBSTACLE_TRACKER_H_
#define COOP_EXPLORE_OPERATOR_MOVING_OBSTACLE_TRACKER_H_

#include <deque>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/operator/local_map.h"

namespace coop_explore {
namespace op {

struct MovingObstacleTrackerOptions {
  double cluster_distance_m = 0.15;  // consecutive hits this close are one surface (a robot's
                                     // visible side has gaps of a cell or two between returns)
  double min_moving_fraction = 0.3;  // a surface with this share of moving or appeared cells is an obstacle
                                     // that moves (a side parallel to the motion is not flagged)
  double gate_distance_m = 0.4;      // a cluster continues the track whose extrapolated centroid
                                     // is this close (0.1 s of two robots closing at 1.5 m/s,
                                     // plus the centroid's jitter when the visible side changes)
  double history_s = 0.6;            // the velocity is the centroid's least-squares slope over
                                     // this window ...
  double min_history_s = 0.25;       // ... once the track is this old (younger: no velocity)
  double max_speed_mps = 1.0;        // estimates are clamped to this (a Pioneer: 0.75 m/s)

  std::vector<std::string> Validate() const;
};

// A moving obstacle's visible surface in the latest scan, with its estimated velocity.
struct MovingObstacle {
  std::vector<Eigen::Vector2d> cells;  // the surface's cell centres (odom)
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // odom, m/s
  bool has_velocity = false;  // the track is old enough for an estimate
};

// Finds the moving obstacles among the surfaces a scan hit (LocalMap::LatestHits: consecutive
// hits split where they are farther apart than cluster_distance_m) and estimates each one's
// velocity from the centroid of its visible surface over the last scans, so that the operator
// can check its arcs against where another robot is going, not only where it is. A surface is
// a moving obstacle when enough of its cells are flagged moving (a robot seen against a wall
// merges with the wall and is not one: the margin around its moving cells still applies). Tracks
// are matched from scan to scan by nearest extrapolated centroid; a track that finds no surface
// ends. The visible centroid shifts when the side in view changes: the slope over history_s
// smooths that, the clamp bounds what is left. Times are the scans' stamps (seconds); a stamp
// going backwards resets the tracks. Not thread-safe.
class MovingObstacleTracker {
 public:
  // Precondition: options.Validate() is empty.
  explicit MovingObstacleTracker(const MovingObstacleTrackerOptions& options);

  // The hits of the scan stamped `stamp_s`, in beam order. Returns the moving obstacles.
  const std::vector<MovingObstacle>& Update(const std::vector<LocalMap::Hit>& hits, double stamp_s);
  const std::vector<MovingObstacle>& obstacles() const { return obstacles_; }
  void Reset();

 private:
  struct Track {
    std::deque<std::pair<double, Eigen::Vector2d>> centroids;  // (stamp, centroid), oldest first
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
    bool has_velocity = false;
  };
  void Estimate(Track* track) const;

  const MovingObstacleTrackerOptions options_;
  std::vector<Track> tracks_;  // parallel to obstacles_
  std::vector<MovingObstacle> obstacles_;
  double last_stamp_s_ = -1e300;
};

}  // namespace op
}  // namespace coop_explore

#endif  // COOP_EXPLORE_OPERATOR_MOVING_OBSTACLE_TRACKER_H_
