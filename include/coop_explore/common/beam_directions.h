#ifndef COOP_EXPLORE_COMMON_BEAM_DIRECTIONS_H_
#define COOP_EXPLORE_COMMON_BEAM_DIRECTIONS_H_

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace coop_explore {

// The unit direction of every beam of a planar scan in the sensor's frame: (cos a_k, sin a_k)
// for a_k = angle_min_rad + k * angle_increment_rad, k < count. The table of the last layout
// asked for on the calling thread is kept: the scans of a run share one layout, and a beam's
// direction in another frame is then a rotation of its entry (Pose2D::rotation(), four
// products) instead of a sine and a cosine per beam and scan (2 % of a simulated team's CPU
// went to those).
std::shared_ptr<const std::vector<Eigen::Vector2d>> BeamDirections(double angle_min_rad,
                                                                   double angle_increment_rad,
                                                                   size_t count);

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_BEAM_DIRECTIONS_H_
