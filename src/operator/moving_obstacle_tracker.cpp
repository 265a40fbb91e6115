#include "coop_explore/operator/moving_obstacle_tracker.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace coop_explore {
namespace op {
namespace {

}  // namespace

std::vector<std::string> MovingObstacleTrackerOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(cluster_distance_m > 0.0 && cluster_distance_m <= 2.0))
    problems.push_back("moving_cluster_distance_m must be in (0, 2]");
  if (!(min_moving_fraction > 0.0 && min_moving_fraction <= 1.0))
    problems.push_back("moving_min_fraction must be in (0, 1]");
  if (!(gate_distance_m > 0.0 && gate_distance_m <= 5.0))
    problems.push_back("moving_gate_distance_m must be in (0, 5]");
  if (!(history_s > 0.0 && history_s <= 10.0)) problems.push_back("moving_history_s must be in (0, 10]");
  if (!(min_history_s > 0.0 && min_history_s <= history_s))
    problems.push_back("moving_min_history_s must be in (0, moving_history_s]");
  if (!(max_speed_mps > 0.0 && max_speed_mps <= 20.0))
    problems.push_back("moving_max_speed_mps must be in (0, 20]");
  return problems;
}

MovingObstacleTracker::MovingObstacleTracker(const MovingObstacleTrackerOptions& options)
    : options_(options) {}

void MovingObstacleTracker::Reset() {
  tracks_.clear();
  obstacles_.clear();
  last_stamp_s_ = -1e300;
}

const std::vector<MovingObstacle>& MovingObstacleTracker::Update(
    const std::vector<LocalMap::Hit>& hits, double stamp_s) {
  if (stamp_s < last_stamp_s_) Reset();
  const double dt = tracks_.empty() ? 0.0 : stamp_s - last_stamp_s_;
  last_stamp_s_ = stamp_s;

  // Surfaces: runs of consecutive hits; those with enough moving cells are obstacles.
  std::vector<MovingObstacle> clusters;
  const auto close_surface = [&](size_t begin, size_t end) {
    size_t moving = 0;
    for (size_t i = begin; i < end; ++i) moving += hits[i].moving || hits[i].appeared ? 1 : 0;
    if (moving == 0 || moving < options_.min_moving_fraction * static_cast<double>(end - begin)) return;
    MovingObstacle obstacle;
    for (size_t i = begin; i < end; ++i) {
      obstacle.cells.push_back(hits[i].centre);
      obstacle.centroid += hits[i].centre;
    }
    obstacle.centroid /= static_cast<double>(end - begin);
    clusters.push_back(std::move(obstacle));
  };
  size_t begin = 0;
  for (size_t i = 1; i <= hits.size(); ++i)
    if (i == hits.size() || (hits[i].centre - hits[i - 1].centre).norm() > options_.cluster_distance_m) {
      if (i > begin) close_surface(begin, i);
      begin = i;
    }

  // Matching: closest (cluster, extrapolated track) pairs first, one to one, within the gate.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t c = 0; c < clusters.size(); ++c)
    for (size_t t = 0; t < tracks_.size(); ++t) {
      const Track& track = tracks_[t];
      Eigen::Vector2d expected = track.centroids.back().second;
      if (track.has_velocity) expected += track.velocity * dt;
      const double distance = (clusters[c].centroid - expected).norm();
      if (distance <= options_.gate_distance_m) pairs.emplace_back(distance, c, t);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(clusters.size(), -1);
  std::vector<bool> taken(tracks_.size(), false);
  for (const auto& [distance, c, t] : pairs) {
    if (track_of[c] >= 0 || taken[t]) continue;
    track_of[c] = static_cast<int>(t);
    taken[t] = true;
  }
  std::vector<Track> tracks;
  tracks.reserve(clusters.size());
  for (size_t c = 0; c < clusters.size(); ++c) {
    Track track = track_of[c] >= 0 ? std::move(tracks_[static_cast<size_t>(track_of[c])]) : Track();
    track.centroids.emplace_back(stamp_s, clusters[c].centroid);
    while (stamp_s - track.centroids.front().first > options_.history_s + 1e-9) track.centroids.pop_front();
    Estimate(&track);
    clusters[c].velocity = track.velocity;
    clusters[c].has_velocity = track.has_velocity;
    tracks.push_back(std::move(track));
  }
  tracks_ = std::move(tracks);
  obstacles_ = std::move(clusters);
  return obstacles_;
}

void MovingObstacleTracker::Estimate(Track* track) const {
  const auto& samples = track->centroids;
  track->has_velocity = false;
  track->velocity.setZero();
  if (samples.size() < 3 || samples.back().first - samples.front().first < options_.min_history_s - 1e-9)
    return;
  // Least-squares line through (t, x) and (t, y).
  double mean_t = 0.0;
  Eigen::Vector2d mean_p = Eigen::Vector2d::Zero();
  for (const auto& [t, p] : samples) {
    mean_t += t;
    mean_p += p;
  }
  mean_t /= static_cast<double>(samples.size());
  mean_p /= static_cast<double>(samples.size());
  double stt = 0.0;
  Eigen::Vector2d stp = Eigen::Vector2d::Zero();
  for (const auto& [t, p] : samples) {
    stt += (t - mean_t) * (t - mean_t);
    stp += (t - mean_t) * (p - mean_p);
  }
  if (stt <= 0.0) return;
  Eigen::Vector2d v = stp / stt;
  const double speed = v.norm();
  if (speed > options_.max_speed_mps) v *= options_.max_speed_mps / speed;
  track->velocity = v;
  track->has_velocity = true;
}

}  // namespace op
}  // namespace coop_explore
