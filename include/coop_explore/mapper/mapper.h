#ifndef COOP_EXPLORE_MAPPER_MAPPER_H_
#define COOP_EXPLORE_MAPPER_MAPPER_H_

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/grid.h"
#include "coop_explore/common/pose2d.h"
#include "coop_explore/mapper/grid_builder.h"
#include "coop_explore/mapper/keyframe.h"
#include "coop_explore/mapper/keyframe_policy.h"
#include "coop_explore/mapper/pose_graph.h"
#include "coop_explore/mapper/scan_matcher.h"

namespace coop_explore {
namespace mapper {

struct MapperOptions {
  KeyframePolicyOptions keyframes;
  ScanMatcherOptions matcher;
  PoseGraphOptions graph;
  GridBuilderOptions grid;

  // Front end: a new keyframe is matched against this many neighbouring keyframes (by seq) of
  // its robot, within `search_window` of its odometry / sender estimate.
  int local_map_keyframes = 8;
  // ... and against up to this many keyframes of the other robots (nearest first, at most
  // local_team_keyframes_per_robot of each) whose estimates are within local_team_radius_m of its
  // own: a robot whose view is blocked by teammates (robots start packed together and often
  // travel in a queue) sees too little on its own, while the robots ahead see the same walls.
  int local_team_keyframes = 8;
  int local_team_keyframes_per_robot = 2;
  double local_team_radius_m = 3.0;
  double local_search_window_m = 0.3;
  double local_search_window_rad = 0.2;
  // Matching uses only the map points whose surface faces the scan's sensor (each point's normal
  // points to the side it was seen from): the far face of a thin wall, seen from the other side,
  // is 10 cm from the near face and would pull the match through the wall.
  bool match_seen_side_only = true;
  // Points used for matching: returns closer than this, thinned to this spacing.
  double match_max_range_m = 20.0;
  double match_point_spacing_m = 0.1;
  // Teammates in the scans: a return within teammate_body_radius_m of where another robot was
  // when the scan was taken is left out of matching (scan points and map points alike): robots
  // move, and matching their bodies biases the match, most in corridors, where teammates are the
  // only features along the way. Where a robot was at a time comes from its keyframes (current
  // estimates): between the two that bracket the time it was on the segment joining them; past
  // its newest keyframe it is at most teammate_max_speed_mps x the time since (and at most
  // min_travel_distance_m) ahead along that keyframe's heading; before its first keyframe, at its
  // start pose. The radius covers the body seen from any side (the Pioneer 3-AT's half diagonal,
  // 0.40 m) and the estimates' error. 0 = off.
  double teammate_body_radius_m = 0.45;
  double teammate_max_speed_mps = 0.75;
  // A front-end match below this score keeps the odometry estimate.
  double min_match_score = 0.35;
  // A front-end match that moves the keyframe further than this from where its robot's previous
  // keyframe and the odometry put it also keeps the odometry estimate: a keyframe's odometry
  // error is a few cm, and larger jumps are wrong matches (the far face of a thin wall matched to
  // the near face seen before passing a door).
  double front_end_max_correction_m = 0.15;
  double front_end_max_correction_rad = 0.15;
  // Another robot's keyframe starts from its sender's estimate, unless that is further than this
  // from where this graph's estimate of the sender's previous keyframe and the odometry put it.
  double team_prior_max_disagreement_m = 0.5;
  double team_prior_max_disagreement_rad = 0.3;
  // Odometry edge noise: sigma_xy = a + b * distance, sigma_theta = c + d * |turn| + e * distance.
  double odom_sigma_xy_m = 0.02;
  double odom_sigma_xy_per_m = 0.1;
  double odom_sigma_theta_rad = 0.01;
  double odom_sigma_theta_per_rad = 0.1;
  double odom_sigma_theta_per_m = 0.05;
  // Match edge noise at full information.
  double match_sigma_xy_m = 0.02;
  double match_sigma_theta_rad = 0.01;
  // Prior on the first received keyframe of a robot whose seq 0 is missing (sender's estimate).
  double gap_prior_sigma_xy_m = 0.5;
  double gap_prior_sigma_theta_rad = 0.2;

  // Loop closures: candidates are keyframes within this radius (current estimates), of another
  // robot or of the same robot at least loop_min_seq_gap keyframes back.
  double loop_search_radius_m = 3.0;
  int loop_min_seq_gap = 15;
  int loop_max_candidates = 2;  // per new keyframe, nearest first, one per robot
  int loop_local_map_keyframes = 7;
  double loop_search_window_m = 0.6;
  double loop_search_window_rad = 0.25;
  double loop_min_score = 0.55;
  // After a closure between robots a and b, a's next closures with b wait this many keyframes.
  int loop_closure_spacing_keyframes = 5;
  // Consistency check: a closure that moves the keyframe by at most this is accepted alone;
  // larger ones need a second closure (within loop_pending_keyframes of it) implying the same
  // correction within loop_agreement_m / loop_agreement_rad.
  double loop_direct_accept_m = 0.3;
  double loop_direct_accept_rad = 0.1;
  double loop_agreement_m = 0.2;
  double loop_agreement_rad = 0.05;
  int loop_pending_keyframes = 10;
  // Optimise after a closure once this many keyframes were added since the last optimisation
  // (a closure moving a keyframe by more than loop_direct_accept_m optimises at once).
  int optimize_min_keyframes = 5;
  // The optimisation after closures first frees only the keyframes added since the last
  // optimisation and those within this radius (current estimates) of the closures' ends, the rest
  // held; if an odometry or match edge between that region and the rest is then left with a
  // chi2 above region_max_boundary_chi2 (the correction wants to spread further), the whole graph
  // is optimised from there. 0 = always the whole graph. Graphs smaller than region_min_keyframes
  // are always optimised whole (cheap, and the intermediate estimates the front end and the loop
  // search build on stay globally consistent: regions alone cost hospital's ATE 0.13 -> 0.17 m).
  double region_radius_m = 6.0;
  int region_min_keyframes = 1500;
  double region_max_boundary_chi2 = 9.0;
  // Keyframes an optimisation moved by less than this (translation + turn x longest drawn beam)
  // keep their cells; the others are redrawn, batched, at the next Map() / FlushGrid().
  double regrid_tolerance_m = 0.05;  // one cell
  // When more than this fraction of the drawn keyframes moved, FlushGrid renders the whole grid
  // again instead (a redraw renders a keyframe twice, to remove and to add it; a rebuild once per
  // keyframe): after a large closure this halves the time of the next Map(). 1 = never.
  double regrid_rebuild_fraction = 0.5;
  // A scan with more invalid (NaN, negative) beams than this fraction is dropped.
  double max_invalid_beam_fraction = 0.5;

  std::vector<std::string> Validate() const;
};

// What happened to a keyframe offered to the mapper.
enum class KeyframeOutcome {
  kAdded,
  kDuplicate,      // this robot's seq is already in the graph (dropped)
  kUnknownRobot,   // robot id outside the team (dropped)
  kBadScan,        // layout or beams refused by CleanScan, or a layout other than the robot's
  kBadPose,        // non-finite poses
};
const char* ToString(KeyframeOutcome outcome);

struct AddResult {
  KeyframeOutcome outcome = KeyframeOutcome::kAdded;
  std::string detail;
};

struct GraphNodeView {
  int robot_id;
  uint32_t seq;
  Pose2D pose;
};
struct GraphEdgeView {
  Pose2D from;
  Pose2D to;
  EdgeType type;
  int from_robot;
  int to_robot;
};

struct MapperStats {
  std::vector<uint32_t> keyframes_per_robot;
  uint32_t total_keyframes = 0;
  uint32_t loop_closures = 0;
  uint32_t rejected_loop_closures = 0;
  uint32_t optimizations = 0;
  uint32_t full_optimizations = 0;  // of the whole graph (the others: of a region, see region_radius_m)
  // Matching points left out as returns from teammates' bodies (teammate_body_radius_m), counted
  // over the scans' own points at their front-end match.
  uint64_t teammate_points = 0;
  // Front-end matches refused as implausible (front_end_max_correction_*).
  uint32_t implausible_matches = 0;
  // Gaps in the senders' seq: (robot, first missing seq of a gap), ascending.
  std::vector<std::pair<int, uint32_t>> gaps;
};

// The mapper of one robot: a pose graph of the whole team's keyframes (own and received), with a
// correlative front end, loop closures (consistency check + robust loss), sparse pose adjustment,
// and an occupancy grid kept up to date incrementally. Robot ids are 0 .. team size - 1; the
// start poses of all robots in `map` are known and fix each robot's keyframe 0. Keyframes of one
// robot may arrive in any order, duplicated or with gaps; the graph then holds each (robot, seq)
// once, chained to its nearest present neighbours. ROS-free, not thread-safe.
class Mapper {
 public:
  Mapper(const MapperOptions& options, int robot_id, const std::vector<Pose2D>& start_poses);
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  // Offers an own scan (base_link at `odom_pose` in this robot's odom frame). If the keyframe
  // policy makes it a keyframe, it is added and returned (to share with the team); otherwise
  // nothing happens (cheap). A refused scan returns nullopt and sets *problem.
  std::optional<Keyframe> AddOwnScan(Scan scan, double stamp_s, const Pose2D& odom_pose,
                                     const Pose2D& sensor_offset, std::string* problem);
  // True if an own scan at `odom_pose` would become a keyframe: lets a caller skip converting
  // the scans that would be ignored anyway.
  bool WantsScan(const Pose2D& odom_pose) const { return policy_.IsKeyframe(odom_pose); }
  // Adds another robot's keyframe (its own id too: then it is a duplicate of an own keyframe).
  AddResult AddTeamKeyframe(Keyframe keyframe);

  // map -> this robot's odom: the start pose until the first keyframe.
  Pose2D MapToOdom() const;
  // This robot's latest estimate of base_link in map at the given odometry pose.
  Pose2D EstimateInMap(const Pose2D& odom_pose) const { return MapToOdom() * odom_pose; }

  // The map at the current estimates: first redraws the keyframes an optimisation moved (see
  // FlushGrid), then renders the grid.
  OccupancyGrid Map() {
    FlushGrid();
    return grid_.ToOccupancyGrid();
  }
  // Changes whenever the map changed: a keyframe drawn, an optimisation (whose redraw may still be
  // pending), a rebuild. FlushGrid alone does not change it.
  uint64_t mapRevision() const { return map_revision_; }
  // Changes whenever the graph (nodes, edges or poses) changed.
  uint64_t graphRevision() const { return graph_revision_; }
  MapperStats Stats() const;
  std::vector<GraphNodeView> Nodes() const;
  std::vector<GraphEdgeView> Edges() const;
  // The estimate of a keyframe, if it is in the graph.
  std::optional<Pose2D> KeyframePose(int robot_id, uint32_t seq) const;

  // True if a return at `point` (map) in a scan that robot `robot_id` took at `stamp_s` lands on
  // another robot's body (see teammate_body_radius_m), with the keyframes in the graph now.
  bool OnTeammateBody(int robot_id, double stamp_s, const Eigen::Vector2d& point) const {
    return OnTeammate(point, TeammatesAt(robot_id, stamp_s));
  }

  int robotId() const { return robot_id_; }
  int teamSize() const { return static_cast<int>(starts_.size()); }
  const MapperOptions& options() const { return options_; }
  // The grid as drawn so far: keyframes moved by optimisations since the last FlushGrid are still
  // drawn at their old poses.
  const GridBuilder& grid() const { return grid_; }
  size_t memoryBytes() const;
  // Time spent in the last Optimize (s) and the last keyframe's front end (s), for benchmarks.
  double lastOptimizationSeconds() const { return last_optimization_s_; }
  // The same as this thread's CPU time (s): what the optimisation cost, without the time other
  // processes held the core.
  double lastOptimizationCpuSeconds() const { return last_optimization_cpu_s_; }
  double lastFrontEndSeconds() const { return last_front_end_s_; }
  const OptimizationSummary& lastOptimization() const { return last_optimization_; }

  // Forces an optimisation of the whole graph now (also done automatically after loop closures,
  // then first of the region they affect: see region_radius_m).
  void Optimize();
  // Brings the grid up to date with the optimised poses: every keyframe whose drawn scan would
  // move by at least regrid_tolerance_m (translation plus rotation times its longest drawn beam)
  // is removed at its old pose and drawn at its new one; the others keep their cells. When more
  // than regrid_rebuild_fraction of the keyframes moved, the grid is rebuilt instead. Optimize()
  // only marks the grid stale, so the redraws of several optimisations are batched into the next
  // Map() / FlushGrid() (the node asks for the map at most every map_publish_period_s). Counts are
  // exact: the result equals a rebuild of every keyframe at the pose it is drawn at. Cheap when
  // nothing is pending.
  void FlushGrid();
  // True if an optimisation moved poses since the last FlushGrid.
  bool gridStale() const { return grid_stale_; }
  // Keyframes redrawn by FlushGrid so far (each redraw = one removal and one addition).
  uint64_t redrawnKeyframes() const { return redrawn_keyframes_; }
  // Full rebuilds FlushGrid chose instead of redraws (see regrid_rebuild_fraction).
  uint64_t flushRebuilds() const { return flush_rebuilds_; }
  // Renders the whole grid again from every keyframe at its current pose.
  void RebuildGrid();

 private:
  struct Node {
    Keyframe keyframe;
    std::vector<Eigen::Vector2d> points;   // for matching, base_link
    std::vector<Eigen::Vector2d> facing;   // per point: unit normal of its surface towards the sensor
    double max_point_range_m = 0.0;
    double max_drawn_range_m = 0.0;        // longest beam the grid draws (returns and no-returns)
    int graph_id = -1;
    bool rendered = false;
    Pose2D rendered_pose;
    std::vector<bool> rendered_teammates;  // beams drawn as not obstacles (teammates' bodies)
  };
  struct PendingClosure {
    int from_node;
    int to_node;
    Pose2D measurement;
    Eigen::Matrix3d information;
    Pose2D correction;  // map-frame correction the closure implies for to_node
    int created_at;     // keyframe count
  };

  // Where robot `robot_id` was at `stamp_s`: a segment its centre was on (a == b: a point).
  struct Segment {
    Eigen::Vector2d a, b;
  };
  std::optional<Segment> RobotAt(int robot_id, double stamp_s) const;
  // The segments of every robot but `robot_id` at `stamp_s` (empty when the filter is off).
  std::vector<Segment> TeammatesAt(int robot_id, double stamp_s) const;
  // True if the map point `q` is on a teammate's body (within teammate_body_radius_m of one of
  // `bodies`).
  bool OnTeammate(const Eigen::Vector2d& q, const std::vector<Segment>& bodies) const;
  // The node's matching points (base_link) without those that land on a teammate's body when the
  // node is at `pose`.
  std::vector<Eigen::Vector2d> StaticPoints(const Node& node, const Pose2D& pose) const;
  // Per beam of the node's scan: its return lands on a teammate's body at `pose` (empty: none).
  std::vector<bool> TeammateBeams(const Node& node, const Pose2D& pose) const;
  // Draws the node into the grid at `pose` (after removing it where it was drawn, if it was).
  void Draw(Node* node, const Pose2D& pose);
  // Clears the grid and draws every keyframe at its current estimate.
  void RenderAll();
  int Insert(Keyframe keyframe);
  std::vector<int> ChainNeighbours(int robot_id, uint32_t seq, int count) const;
  // The matching points of `nodes` in map, those that a match of `scan` around `prior` within
  // `window` can reach.
  std::vector<Eigen::Vector2d> MapPoints(const std::vector<int>& nodes, const Node& scan,
                                         const Pose2D& prior, const SearchWindow& window) const;
  void FrontEnd(int node);
  void LoopClosures(int node);
  void AddLoopEdge(const PendingClosure& closure);
  // The optimisation after closures: the affected region first, the whole graph if needed.
  void OptimizeAfterClosures();
  void FinishOptimization(std::chrono::steady_clock::time_point started, double started_cpu_s);
  Eigen::Matrix3d OdometryInformation(const Pose2D& delta) const;
  Eigen::Matrix3d MatchInformation(const MatchResult& match) const;
  const Pose2D& EstimateOf(int node) const { return graph_.pose(nodes_[node].graph_id); }

  const MapperOptions options_;
  const int robot_id_;
  const std::vector<Pose2D> starts_;
  const ScanMatcher matcher_;
  KeyframePolicy policy_;
  PoseGraph graph_;
  GridBuilder grid_;
  std::vector<Node> nodes_;                        // index = graph id
  std::vector<std::map<uint32_t, int>> chains_;    // per robot: seq -> node
  std::vector<std::vector<uint32_t>> gap_starts_;  // per robot: first missing seq of each gap in chains_
  std::vector<std::multimap<double, int>> by_stamp_;  // per robot: stamp -> node
  std::vector<std::optional<ScanLayout>> layouts_; // per robot: first layout seen
  std::vector<int> prior_node_;                    // per robot: node with a gap prior, or -1
  std::map<std::pair<int, uint32_t>, int> odom_edges_;  // (robot, lower seq) -> edge id
  std::vector<std::vector<int>> last_closure_at_;  // [robot a][robot b] -> seq of a (-inf none)
  std::vector<PendingClosure> pending_;
  uint32_t next_own_seq_ = 0;
  int keyframes_since_optimization_ = 0;
  int closures_since_optimization_ = 0;
  bool optimize_now_ = false;
  bool grid_stale_ = false;
  uint64_t redrawn_keyframes_ = 0;
  uint64_t flush_rebuilds_ = 0;
  uint32_t implausible_matches_ = 0;
  uint64_t teammate_points_ = 0;
  uint64_t map_revision_ = 0;
  uint32_t loop_closures_ = 0;
  uint32_t rejected_loop_closures_ = 0;
  uint32_t optimizations_ = 0;
  uint32_t full_optimizations_ = 0;
  std::vector<int> added_since_optimization_;  // nodes
  std::vector<int> closure_ends_;              // nodes, of the closures since the last optimisation
  uint64_t graph_revision_ = 0;
  double last_optimization_s_ = 0.0;
  double last_optimization_cpu_s_ = 0.0;
  OptimizationSummary last_optimization_;
  double last_front_end_s_ = 0.0;
};

}  // namespace mapper
}  // namespace coop_explore

#endif  // COOP_EXPLORE_MAPPER_MAPPER_H_
