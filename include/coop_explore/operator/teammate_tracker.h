#ifndef COOP_EXPLORE_OPERATOR_TEAMMATE_TRACKER_H_
#define COOP_EXPLORE_OPERATOR_TEAMMATE_TRACKER_H_

#include <deque>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/pose2d.h"

namespace coop_explore {
namespace op {

struct TeammateTrackerOptions {
  double timeout_s = 1.0;          // states older than this are ignored (the navigators publish at
                                   // 4 Hz: a silent robot is forgotten after 4 missed states)
  double velocity_window_s = 1.0;  // the velocity is the pose change over the states of this window ...
  double min_velocity_span_s = 0.4;  // ... once they span this long (the poses come from each
                                     // robot's SLAM: centimetre jitter over 0.25 s is 0.1 m/s)
  double max_speed_mps = 1.0;      // estimates are clamped to this (a Pioneer: 0.75 m/s)

  std::vector<std::string> Validate() const;
};

// A teammate where it is now, known from its shared state (RobotState), not from the laser.
struct TeammateBody {
  int robot_id = -1;
  Pose2D pose;                                         // base_link, extrapolated to now
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s, same frame
  bool has_velocity = false;
};

// The teammates' poses from their shared states (map frame), with a velocity from the pose
// change over the last velocity_window_s, extrapolated to the time asked for and handed out in
// the operator's frame (odom). The laser sees only ahead (180 deg): a robot behind, or one that
// came round a corner, is known only from its state. Times in seconds (the states' stamps); a
// stamp older than the robot's newest is dropped (reordering), a clock jump backwards is
// handled by Reset(). Not thread-safe.
class TeammateTracker {
 public:
  // Precondition: options.Validate() is empty.
  explicit TeammateTracker(const TeammateTrackerOptions& options);

  // A state of robot `robot_id`: its base_link at `pose_map` at `stamp_s`. False (and dropped)
  // when not finite or not newer than the newest state of that robot.
  bool Add(int robot_id, const Pose2D& pose_map, double stamp_s);

  // The teammates heard from within timeout_s before `now_s`, extrapolated to `now_s` (by at
  // most timeout_s), in the frame `frame_from_map` maps map into (odom: odom <- map).
  std::vector<TeammateBody> Bodies(double now_s, const Pose2D& frame_from_map) const;

  void Reset();

 private:
  struct Sample {
    Pose2D pose;
    double stamp_s;
  };
  const TeammateTrackerOptions options_;
  std::map<int, std::deque<Sample>> states_;  // per robot, oldest first, within velocity_window_s
};

}  // namespace op
}  // namespace coop_explore

#endif  // COOP_EXPLORE_OPERATOR_TEAMMATE_TRACKER_H_
