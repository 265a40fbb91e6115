#ifndef COOP_EXPLORE_OPERATOR_LOCAL_MAP_H_
#define COOP_EXPLORE_OPERATOR_LOCAL_MAP_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/grid.h"
#include "coop_explore/common/pose2d.h"

namespace coop_explore {
namespace op {

struct LocalMapOptions {
  double size_m = 6.0;               // side of the square window
  double resolution_m = 0.05;        // cell side
  double recenter_distance_m = 0.25; // the window follows the robot once it is this far off-centre
  bool clear_on_no_return = true;    // +inf beams clear their whole ray (up to range_max)
  // A return in a cell that the previous scans saw free, with no occupied cell next to it (or
  // next to a moving cell), is a moving obstacle (another robot, a person); it stays "moving" for
  // this many scans after it was last seen appearing (0: no tracking).
  int moving_hold_scans = 10;

  std::vector<std::string> Validate() const;
};

// One planar scan in the form the local map needs (sensor_msgs/LaserScan without the header).
// Beam i points at angle_min_rad + i * angle_increment_rad in the sensor frame.
struct LaserScan2D {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges;  // +inf (or >= range_max) = no return; NaN, -inf, < range_min = invalid
};

struct ScanInsertResult {
  int hits = 0;        // beams that marked an obstacle
  int no_returns = 0;  // beams without a return (cleared their ray when clear_on_no_return)
  int invalid = 0;     // beams dropped: NaN, -inf, negative or below range_min
};

// A rolling obstacle map around the robot, in the odom frame: a square window of cells that are
// unknown, free or occupied, moved along with the robot (cells that leave it are forgotten, cells
// that enter it are unknown). Each scan first clears every cell its rays traverse, then marks the
// cells of its returns, so the latest scan is authoritative wherever it looked (moved obstacles
// disappear at once, its own returns always stay) and earlier observations persist where it did
// not look (beside and behind the robot). An occupied cell that rays pass only off its middle
// (the cell line strays from the ray) stays occupied: such a pass is weak evidence, and out of
// the laser's view nothing would mark the cell again. The window origin stays on a multiple of
// the resolution so that cells keep their place in odom when it moves. Cells where an obstacle
// appeared out of free space (see LocalMapOptions::moving_hold_scans) are flagged moving: the
// operator keeps a larger distance to them, since it cannot predict where they go. Not thread-safe.
class LocalMap {
 public:
  enum Cell : uint8_t { kUnknownCell = 0, kFreeCell = 1, kOccupiedCell = 2 };

  // Precondition: options.Validate() is empty. The window starts centred on the odom origin.
  explicit LocalMap(const LocalMapOptions& options);

  // Moves the window so that it is centred on `position` (odom) if `position` lies farther than
  // recenter_distance_m from the current centre (on each axis); otherwise does nothing.
  void Follow(const Eigen::Vector2d& position);

  // Integrates one scan taken by a sensor at `sensor_pose` (odom). Rays are clipped at the window;
  // returns outside it are not marked. Invalid beams are counted and skipped.
  ScanInsertResult Insert(const LaserScan2D& scan, const Pose2D& sensor_pose);

  // Forgets everything (all cells unknown), keeping the window where it is.
  void Clear();

  bool isOccupied(int cx, int cy) const {
    return cells_.at(cx, cy) == kOccupiedCell;
  }
  Cell cell(int cx, int cy) const { return static_cast<Cell>(cells_.at(cx, cy)); }
  const GridGeometry& geometry() const { return cells_.geometry; }
  // Centres (odom) of all occupied cells.
  std::vector<Eigen::Vector2d> OccupiedCentres() const;
  // The same into `centres` (cleared first; its memory is reused: the operator's step calls it
  // with every scan).
  void OccupiedCentres(std::vector<Eigen::Vector2d>* centres) const;
  // Centres (odom) of the unknown cells next to (4-neighbour) a known one: the edge of what the
  // laser has seen, within the square of half side `half_side_m` around `centre` (odom). With
  // escape_over_seen_ground_only the operator's escape does not back across it.
  std::vector<Eigen::Vector2d> UnknownEdgeCentres(const Eigen::Vector2d& centre, double half_side_m) const;
  // Centres (odom) of the occupied cells flagged moving (a subset of OccupiedCentres()).
  std::vector<Eigen::Vector2d> MovingCentres() const;
  // The cells the latest scan hit, in beam order (a cell hit by consecutive beams once): the
  // visible surfaces, with their moving flag (the flagged cells behind a moving obstacle's visible
  // side stay flagged for a while, so those alone do not show where it is).
  struct Hit {
    Eigen::Vector2d centre;  // odom
    bool moving = false;     // flagged moving (isMoving)
    bool appeared = false;   // free before this scan, no surface this scan sees next to it: it
                             // moved here, or came closer (a robot driving towards this one, its
                             // previous front hidden behind this return: not flagged moving)
  };
  std::vector<Hit> LatestHits() const;
  bool isMoving(int cx, int cy) const {
    return isOccupied(cx, cy) && moving_until_.at(cx, cy) > scans_;
  }
  // Marks the cell holding `point` (odom) occupied, if it is inside the window (for tests and for
  // obstacles known from other sources).
  void MarkOccupied(const Eigen::Vector2d& point);
  // Marks the cell holding `point` (odom) free if it is unknown and inside the window (the ground
  // the robot stands on; tests).
  void MarkFreeIfUnknown(const Eigen::Vector2d& point);

 private:
  // Flags the cell just hit moving if the previous map saw it free and no static occupied cell is
  // next to it.
  void FlagIfMoving(int index);

  const LocalMapOptions options_;
  Grid<uint8_t> cells_;
  Grid<uint32_t> moving_until_;  // scan count until which the cell counts as moving
  uint32_t scans_ = 0;           // scans inserted
  Grid<uint8_t> previous_;       // scratch: the cells before the current scan
  void ForgetLatestHits();

  enum HitMark : uint8_t { kNotHit = 0, kHit = 1, kHitAppeared = 2 };
  std::vector<int> hit_cells_;   // the latest scan's hits (repeats included)
  Grid<uint8_t> hit_now_;        // HitMark of each cell for the latest scan (kNotHit elsewhere)
};

}  // namespace op
}  // namespace coop_explore

#endif  // COOP_EXPLORE_OPERATOR_LOCAL_MAP_H_
