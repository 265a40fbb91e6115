#ifndef COOP_EXPLORE_NAVIGATOR_PARKING_H_
#define COOP_EXPLORE_NAVIGATOR_PARKING_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/costmap.h"

namespace coop_explore {

// Where a robot with nothing to do (FINISHED, WAITING) stands out of its teammates' way. Its
// teammates plan around a finished robot as a wall (its body is marked occupied in their maps):
// one that stopped in a door or in the middle of a corridor closes it for good.
struct ParkingOptions {
  // A robot with nothing to do that stands closer than this to an obstacle (occupied or unknown
  // cell) or a teammate drives to the nearest place (by travel) at least this far from every
  // obstacle, teammate and teammate's target, and stays there. Default: more than half the width of the hospital's 2.1 m
  // corridors and less than half that of its narrowest rooms (2.4 m): a room, not a corridor or a
  // door. 0: off (the robot stays where it is).
  double clearance_m = 1.15;
  // The place is at most this far by travel (the planner's cost: metres on open ground, up to
  // 4x near walls); with none that close the robot stays where it is.
  double search_m = 20.0;

  std::vector<std::string> Validate() const;
};

// The place a robot at `position` with nothing to do should drive to, on `penalty` (the
// planner's search penalty for this robot: the costmap's with its own cell carved, one entry
// per cell of costmap.geometry, kBlocked = impassable), where it stops within
// `arrival_tolerance_m` (the follower's goal tolerance). nullopt if parking is off, if the robot
// already stands at least clearance_m from every occupied or unknown cell of `costmap` and from
// every one of `taken` (the teammates' positions and targets), or if no place is reachable
// within search_m. The place is the passable cell nearest by travel (wavefront cost; equal
// cost: the smaller index) at least clearance_m + arrival_tolerance_m + one cell from all of
// them, so that wherever the robot stops near it, it is out of the way and does not move again
// (with less, a robot stopping 0.26 m short drove on 0.1-0.3 m every 5 s). Clearances are
// Euclidean between cell centres. Precondition (asserted): penalty.size() == geometry.size().
std::optional<Eigen::Vector2d> FindParkingPlace(const Costmap& costmap, const std::vector<uint16_t>& penalty,
                                                const Eigen::Vector2d& position,
                                                const std::vector<Eigen::Vector2d>& taken,
                                                double arrival_tolerance_m, const ParkingOptions& options);

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_PARKING_H_
