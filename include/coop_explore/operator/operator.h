#ifndef COOP_EXPLORE_OPERATOR_OPERATOR_H_
#define COOP_EXPLORE_OPERATOR_OPERATOR_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/pose2d.h"
#include "coop_explore/operator/arc_table.h"
#include "coop_explore/operator/local_map.h"
#include "coop_explore/operator/moving_obstacle_tracker.h"
#include "coop_explore/operator/teammate_tracker.h"

namespace coop_explore {
namespace op {

struct OperatorOptions {
  LocalMapOptions local_map;
  MovingObstacleTrackerOptions moving;
  TeammateTrackerOptions teammates;  // read by the node, which keeps the TeammateTracker
  // Footprint, velocity limits and the candidate arcs. arcs.obstacle_radius_m is derived (the
  // local map cell's half-diagonal plus safety_margin_m) and overwritten by the constructor.
  ArcTableOptions arcs;
  double safety_margin_m = 0.02;               // clearance kept to every obstacle cell
  double selection_margin_m = 0.03;            // extra clearance to switch to another arc
  double moving_obstacle_margin_m = 0.25;      // extra clearance to cells flagged moving (another
                                               // robot closing in at 0.75 m/s for 0.2 s)
  double moving_obstacle_prediction_s = 1.0;   // a moving obstacle's cells are extrapolated along
                                               // its velocity this far (plus the command's delay)
  double moving_obstacle_min_speed_mps = 0.1;  // slower estimates are not extrapolated (jitter)
  double moving_obstacle_assumed_speed_mps = 0.75;  // a moving obstacle ahead whose track is
                                               // too young for a velocity is extrapolated as
                                               // coming straight at the robot this fast (a
                                               // Pioneer's top speed; 0: not extrapolated)
  double teammate_margin_m = 0.05;             // a teammate known from its state (SetTeammates):
                                               // its outline grown by this (its pose in this
                                               // robot's map is two SLAM estimates apart)
  // Pioneer 3-AT firmware (ARIA) defaults, the same as the simulator's robot model.
  double max_linear_acceleration_mps2 = 0.3;
  double max_angular_acceleration_rps2 = 100.0 * M_PI / 180.0;
  double control_period_s = 0.1;               // expected time between two steps (the scan period)
  double reaction_time_s = 0.2;                // a command holds this long before a new one can brake
  double braking_distance_factor = 2.0;        // free path kept >= factor x stopping path (2: two
                                               // robots braking head-on each use half the gap)
  double slow_clearance_m = 0.8;               // below this clearance the linear speed is reduced ...
  double min_slow_fraction = 0.05;             // ... proportionally, down to this fraction of the max
  double weight_closeness = 1.0;               // score: squared distance to the request ...
  double weight_safety = 0.3;                  // ... plus unused fraction of the lookahead ...
  double weight_continuity = 0.05;             // ... plus direction change from the last command
  double weight_keep_right = 0.5;              // ... plus turning further left than asked (avoid
                                               // mode): robots meeting head-on both dodge right
                                               // (with 0.1 they split on laser noise before the
                                               // other was tracked as moving, one left, one right;
                                               // with 1.0 a robot stops at a wall on the right
                                               // half of its way instead of turning left)
  double weight_keep_right_oncoming = 1.0;     // ... with this weight while a moving obstacle
                                               // comes towards the robot from ahead (a weak rule
                                               // loses to a noisy first velocity estimate)
  double stuck_time_s = 3.0;                   // asked to move but no progress this long: stuck
  double progress_distance_m = 0.05;           // progress: moved this far ...
  double progress_angle_rad = 0.15;            // ... or turned this much
  double escape_time_s = 2.5;                  // length of the escape manoeuvre
  bool escape_over_seen_ground_only = true;    // the escape backs off only over ground the laser
                                               // has seen (off: packed start clusters lock up)
  bool reverse_over_seen_ground_only = false;  // every reverse arc, not only the escape's, keeps
                                               // off ground the laser has not seen

  // Every problem of the values, including those of the nested options (empty when valid).
  std::vector<std::string> Validate() const;
};

// The operator's two arc tables (both from options.arcs): `keep` grows the footprint by the local
// map cell's half-diagonal plus safety_margin_m, `select` by selection_margin_m more. A new arc
// must be free in `select`; the arc being driven only in `keep`. This hysteresis keeps the arc
// that was admissible admissible after the robot moved along it (its path deviates a little from
// the arc while it accelerates, and near-tangent obstacles would otherwise flip to "blocked").
struct OperatorTables {
  std::shared_ptr<const ArcTable> keep;
  std::shared_ptr<const ArcTable> select;
};
OperatorTables BuildOperatorTables(const OperatorOptions& options);
// The same tables, shared by every caller in the process whose options give the same tables
// (thread-safe): a team's operators, nodelets in one manager, then look up one copy (5 MB a robot
// otherwise, which the steps' lookups streamed through the caches).
OperatorTables SharedOperatorTables(const OperatorOptions& options);

// What the navigator asks for (coop_explore/Command): fractions of the velocity limits.
struct DesiredMotion {
  double velocity = 0.0;            // [-1, 1]
  double turn = 0.0;                // [-1, 1]
  bool stop_at_obstacles = false;   // MODE_STOP: no deviation, stop before contact
};

struct VelocityCommand {
  double linear_mps = 0.0;
  double angular_rps = 0.0;
};

struct OperatorDecision {
  VelocityCommand command;
  int arc = -1;                // the arc driven (-1: none, standing still with nothing to brake)
  double scale = 0.0;          // the fraction of the arc's full velocity commanded
  double free_time_s = 0.0;    // the chosen arc's collision-free time at scale 1
  double clearance_m = 0.0;    // distance from the footprint to the nearest obstacle cell
  bool braking = false;        // no admissible arc: braking along the previous one
  bool escaping = false;       // running the escape manoeuvre
  bool stuck = false;          // stuck since the last progress (reported to the navigator)
};

// The paper's "Operator": low-level obstacle avoidance on a rolling local map. Each step it
// evaluates every precomputed arc against the obstacles of the local map (footprint grown by the
// safety margin), keeps the scales that are reachable within the acceleration limits and from
// which the robot can still stop (braking_distance_factor times) before contact, slows down near
// obstacles, and drives the arc that best trades closeness to the request, unused lookahead and
// continuity. If no arc is admissible (a new obstacle appeared) it brakes along the previous arc,
// which by construction could stop in time. In stop mode only the requested direction is
// considered. Obstacle cells already within the grown footprint (the robot got that close) only
// forbid getting closer to them, so the robot can always move away. A robot asked to move that
// makes no progress for stuck_time_s is stuck: it runs an escape manoeuvre (backing off, only
// over ground its laser has seen with escape_over_seen_ground_only; where it cannot, the freest
// nearly straight arc ahead), and stays
// reported stuck until it makes progress again.
//
// Time is whatever clock the caller uses (seconds, non-decreasing). Not thread-safe.
class Operator {
 public:
  // Precondition: options.Validate() is empty. Builds the arc table.
  explicit Operator(const OperatorOptions& options);
  // Shares tables built by BuildOperatorTables(options) (asserted), e.g. between robots.
  Operator(const OperatorOptions& options, OperatorTables tables);
  Operator(const Operator&) = delete;
  Operator& operator=(const Operator&) = delete;

  // Integrates a scan stamped `stamp_s` from a sensor at `sensor_pose` (odom); the local map
  // first follows `robot_position` (odom). The moving obstacles are tracked from scan to scan.
  ScanInsertResult AddScan(const LaserScan2D& scan, const Pose2D& sensor_pose,
                           const Eigen::Vector2d& robot_position, double stamp_s);

  // One control step for a robot at `robot_pose` (base_link in odom, at the time of the latest
  // scan). The command will act `prediction_s` later (scan age plus transport): the robot is
  // predicted that far along the last command first, and the next command is assumed to be as
  // late (it adds to reaction_time_s). Returns the command to send.
  OperatorDecision Step(const Pose2D& robot_pose, const DesiredMotion& desired, double now_s,
                        double prediction_s);

  // A step without fresh sensor data: brakes along the current arc within the limits.
  OperatorDecision Brake(double now_s);

  // The teammates known from their shared states (odom, extrapolated to the coming steps' time;
  // the same footprint as this robot), used by the steps until replaced. Their outlines, grown by
  // teammate_margin_m, are obstacles outside the laser's field of view (behind the robot):
  // turning in place or backing off must not swing into a robot the laser cannot see. In view,
  // the scan is the better evidence (the state's pose is another robot's SLAM estimate). Those
  // with a velocity also block where they go, as moving obstacles do, seen or not: their state
  // tells it before the laser's tracker can.
  void SetTeammates(std::vector<TeammateBody> teammates) { teammates_ = std::move(teammates); }

  // Forgets the map, the motion state, the stuck state and the teammates.
  void Reset();

  const LocalMap& localMap() const { return local_map_; }
  const std::vector<MovingObstacle>& movingObstacles() const { return tracker_.obstacles(); }
  LocalMap* mutableLocalMap() { return &local_map_; }
  const ArcTable& arcTable() const { return *table_; }
  const ArcTable& selectionTable() const { return *select_table_; }
  const OperatorOptions& options() const { return options_; }
  const VelocityCommand& lastCommand() const { return last_command_; }

 private:
  // The scale interval [lo, hi] of arc `a` reachable from the last command within dt_s (false
  // when the arc cannot be reached).
  bool ReachableScales(const Arc& arc, double dt_s, double* lo, double* hi) const;
  // The largest scale of `arc` from which the robot stops within `free_time_s` (at scale 1).
  double SafeScale(const Arc& arc, double free_time_s) const;
  double ElapsedSinceLastStep(double now_s) const;
  // For obstacle cells (base_link) already within the keep growth, with their distance to the
  // footprint: per arc, how long it can be driven without getting closer to any of them (its
  // horizon if it moves away from all of them within a short brute-force check).
  void NoCloserTimes(const std::vector<std::pair<Eigen::Vector2d, double>>& points,
                     std::vector<double>* free_time_s) const;
  // NoCloserTimes' footprint placements along each arc: the same every step, so made once (the
  // sines and cosines were most of its time).
  void BuildNoCloserSweeps();
  OperatorDecision BrakeAlongLastArc(double dt_s) const;
  void UpdateStuck(const Pose2D& robot_pose, const DesiredMotion& desired, double now_s);
  void Commit(const OperatorDecision& decision, double now_s);
  // The laser looks ahead only (escape_over_seen_ground_only): the escape backs off only over
  // ground it has seen (or stood on). Collects the edge of the unseen ground behind the robot (base_link at `to_robot`'s inverse)
  // within `reach` into unseen_points_ / unseen_touching_, which bound the reverse arcs.
  void LimitReversingToSeenGround(const Pose2D& robot_pose, const Pose2D& to_robot, double reach);
  // Whether `point` (odom) lies outside the latest scan's field of view (or its beam is invalid).
  bool OutOfLaserView(const Eigen::Vector2d& point) const;
  // Appends the outline of a teammate's footprint at `pose` (odom), grown by `grow_m`, sampled
  // every `spacing_m`; only the points out of the laser's view when `hidden_only`.
  void AppendTeammateOutline(const Pose2D& pose, double grow_m, double spacing_m, bool hidden_only,
                             std::vector<Eigen::Vector2d>* points) const;

  const OperatorOptions options_;
  std::shared_ptr<const ArcTable> table_;         // "keep"
  std::shared_ptr<const ArcTable> select_table_;  // "select"
  LocalMap local_map_;
  MovingObstacleTracker tracker_;
  std::vector<TeammateBody> teammates_;
  LaserScan2D latest_scan_;  // the latest scan and its sensor pose (odom), for OutOfLaserView
  Pose2D latest_sensor_pose_;
  bool have_scan_ = false;

  VelocityCommand last_command_;
  int last_arc_ = -1;
  double last_scale_ = 0.0;
  double last_step_s_ = -1.0;
  double latency_s_ = 0.0;  // prediction_s of the current step
  bool stuck_ = false;
  double escape_until_s_ = -1.0;
  Pose2D progress_anchor_;
  double progress_anchor_s_ = -1.0;

  // Scratch: obstacle points in odom (cells, rings around moving cells, then the moving cells'
  // extrapolations from index predicted_begin_ on); in base_link (those in the selection band,
  // those beyond it), free times per arc.
  std::vector<Eigen::Vector2d> obstacles_, band_points_, far_points_;
  std::vector<std::pair<Eigen::Vector2d, double>> touching_;
  std::vector<double> free_time_s_, select_free_s_, band_free_s_;
  std::vector<Eigen::Vector2d> unseen_points_;  // base_link: the unseen ground's edge behind
  std::vector<std::pair<Eigen::Vector2d, double>> unseen_touching_;
  std::vector<double> unseen_free_s_;

  struct NoCloserSweep {
    struct Sample {
      double t;  // seconds along the arc at scale 1
      PlacedFootprint placed;
    };
    double dt = 0.0;
    std::vector<Sample> samples;
  };
  std::vector<NoCloserSweep> no_closer_sweeps_;  // per arc of table_
};

}  // namespace op
}  // namespace coop_explore

#endif  // COOP_EXPLORE_OPERATOR_OPERATOR_H_
