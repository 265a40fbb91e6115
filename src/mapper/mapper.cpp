#include "coop_explore/mapper/mapper.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <ctime>

#include <Eigen/Dense>

namespace coop_explore {
namespace mapper {

namespace {

void Append(std::vector<std::string>* all, const std::vector<std::string>& more) {
  all->insert(all->end(), more.begin(), more.end());
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// CPU time of the calling thread (s): unlike wall time, not inflated by other processes.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The matrix that takes an error in `frame`'s axes to map axes (x, y rotated, theta unchanged).
Eigen::Matrix3d FrameToMap(const Pose2D& frame) {
  Eigen::Matrix3d t = Eigen::Matrix3d::Identity();
  const double c = std::cos(frame.theta), s = std::sin(frame.theta);
  t(0, 0) = c;
  t(0, 1) = -s;
  t(1, 0) = s;
  t(1, 1) = c;
  return t;
}

constexpr int kNever = INT_MIN / 2;

}  // namespace

std::vector<std::string> MapperOptions::Validate() const {
  std::vector<std::string> p;
  Append(&p, keyframes.Validate());
  Append(&p, matcher.Validate());
  Append(&p, graph.Validate());
  Append(&p, grid.Validate());
  auto positive = [&p](double v, const char* name) {
    if (!(v > 0.0)) p.push_back(std::string(name) + " must be > 0");
  };
  auto non_negative = [&p](double v, const char* name) {
    if (!(v >= 0.0)) p.push_back(std::string(name) + " must be >= 0");
  };
  auto fraction = [&p](double v, const char* name) {
    if (!(v >= 0.0 && v <= 1.0)) p.push_back(std::string(name) + " must be in [0, 1]");
  };
  if (local_map_keyframes < 1) p.push_back("local_map_keyframes must be >= 1");
  if (local_team_keyframes < 0) p.push_back("local_team_keyframes must be >= 0");
  if (local_team_keyframes_per_robot < 1) p.push_back("local_team_keyframes_per_robot must be >= 1");
  non_negative(local_team_radius_m, "local_team_radius_m");
  positive(local_search_window_m, "local_search_window_m");
  positive(local_search_window_rad, "local_search_window_rad");
  positive(match_max_range_m, "match_max_range_m");
  non_negative(match_point_spacing_m, "match_point_spacing_m");
  fraction(min_match_score, "min_match_score");
  non_negative(teammate_body_radius_m, "teammate_body_radius_m");
  non_negative(teammate_max_speed_mps, "teammate_max_speed_mps");
  positive(front_end_max_correction_m, "front_end_max_correction_m");
  positive(front_end_max_correction_rad, "front_end_max_correction_rad");
  non_negative(team_prior_max_disagreement_m, "team_prior_max_disagreement_m");
  non_negative(team_prior_max_disagreement_rad, "team_prior_max_disagreement_rad");
  positive(odom_sigma_xy_m, "odom_sigma_xy_m");
  non_negative(odom_sigma_xy_per_m, "odom_sigma_xy_per_m");
  positive(odom_sigma_theta_rad, "odom_sigma_theta_rad");
  non_negative(odom_sigma_theta_per_rad, "odom_sigma_theta_per_rad");
  non_negative(odom_sigma_theta_per_m, "odom_sigma_theta_per_m");
  positive(match_sigma_xy_m, "match_sigma_xy_m");
  positive(match_sigma_theta_rad, "match_sigma_theta_rad");
  positive(gap_prior_sigma_xy_m, "gap_prior_sigma_xy_m");
  positive(gap_prior_sigma_theta_rad, "gap_prior_sigma_theta_rad");
  non_negative(loop_search_radius_m, "loop_search_radius_m");
  if (loop_min_seq_gap < 1) p.push_back("loop_min_seq_gap must be >= 1");
  if (loop_max_candidates < 0) p.push_back("loop_max_candidates must be >= 0");
  if (loop_local_map_keyframes < 1) p.push_back("loop_local_map_keyframes must be >= 1");
  positive(loop_search_window_m, "loop_search_window_m");
  positive(loop_search_window_rad, "loop_search_window_rad");
  fraction(loop_min_score, "loop_min_score");
  if (loop_closure_spacing_keyframes < 0) p.push_back("loop_closure_spacing_keyframes must be >= 0");
  non_negative(loop_direct_accept_m, "loop_direct_accept_m");
  non_negative(loop_direct_accept_rad, "loop_direct_accept_rad");
  positive(loop_agreement_m, "loop_agreement_m");
  positive(loop_agreement_rad, "loop_agreement_rad");
  if (loop_pending_keyframes < 1) p.push_back("loop_pending_keyframes must be >= 1");
  if (optimize_min_keyframes < 1) p.push_back("optimize_min_keyframes must be >= 1");
  non_negative(region_radius_m, "region_radius_m");
  positive(region_max_boundary_chi2, "region_max_boundary_chi2");
  if (region_min_keyframes < 0) p.push_back("region_min_keyframes must be >= 0");
  positive(regrid_tolerance_m, "regrid_tolerance_m");
  fraction(regrid_rebuild_fraction, "regrid_rebuild_fraction");
  fraction(max_invalid_beam_fraction, "max_invalid_beam_fraction");
  if (loop_search_window_m < local_search_window_m)
    p.push_back("loop_search_window_m must be >= local_search_window_m");
  return p;
}

const char* ToString(KeyframeOutcome outcome) {
  switch (outcome) {
    case KeyframeOutcome::kAdded: return "added";
    case KeyframeOutcome::kDuplicate: return "duplicate";
    case KeyframeOutcome::kUnknownRobot: return "unknown robot id";
    case KeyframeOutcome::kBadScan: return "bad scan";
    case KeyframeOutcome::kBadPose: return "non-finite pose";
  }
  return "?";
}

Mapper::Mapper(const MapperOptions& options, int robot_id, const std::vector<Pose2D>& start_poses)
    : options_(options),
      robot_id_(robot_id),
      starts_(start_poses),
      matcher_(options.matcher),
      policy_(options.keyframes),
      graph_(options.graph),
      grid_(options.grid),
      chains_(start_poses.size()),
      gap_starts_(start_poses.size()),
      by_stamp_(start_poses.size()),
      layouts_(start_poses.size()),
      prior_node_(start_poses.size(), -1),
      last_closure_at_(start_poses.size(), std::vector<int>(start_poses.size(), kNever)) {}

std::optional<Keyframe> Mapper::AddOwnScan(Scan scan, double stamp_s, const Pose2D& odom_pose,
                                           const Pose2D& sensor_offset, std::string* problem) {
  if (!odom_pose.isFinite() || !sensor_offset.isFinite()) {
    if (problem) *problem = "non-finite odometry pose or sensor offset";
    return std::nullopt;
  }
  if (!policy_.IsKeyframe(odom_pose)) return std::nullopt;
  const ScanCheck check = CleanScan(&scan, options_.max_invalid_beam_fraction);
  if (!check.ok()) {
    if (problem) *problem = check.problem;
    return std::nullopt;
  }
  auto& layout = layouts_[static_cast<size_t>(robot_id_)];
  if (layout && !layout->sameSensor(scan.layout)) {
    if (problem) *problem = "the scan layout differs from this robot's earlier keyframes";
    return std::nullopt;
  }
  Keyframe kf;
  kf.robot_id = robot_id_;
  kf.seq = next_own_seq_;
  kf.stamp_s = stamp_s;
  kf.scan = std::move(scan);
  kf.sensor_offset = sensor_offset;
  kf.odom_pose = odom_pose;
  const int node = Insert(kf);
  ++next_own_seq_;
  policy_.Accept(odom_pose);
  kf.slam_pose = EstimateOf(node);
  return kf;
}

AddResult Mapper::AddTeamKeyframe(Keyframe kf) {
  AddResult result;
  if (kf.robot_id < 0 || kf.robot_id >= teamSize()) {
    result.outcome = KeyframeOutcome::kUnknownRobot;
    result.detail = "robot id " + std::to_string(kf.robot_id) + " is not in the team of " +
                    std::to_string(teamSize());
    return result;
  }
  if (kf.robot_id == robot_id_) {
    result.outcome = KeyframeOutcome::kDuplicate;
    result.detail = "a keyframe of this robot itself";
    return result;
  }
  auto& chain = chains_[static_cast<size_t>(kf.robot_id)];
  if (chain.count(kf.seq)) {
    result.outcome = KeyframeOutcome::kDuplicate;
    result.detail = "robot " + std::to_string(kf.robot_id) + " seq " + std::to_string(kf.seq) +
                    " is already in the graph";
    return result;
  }
  if (!kf.odom_pose.isFinite() || !kf.slam_pose.isFinite() || !kf.sensor_offset.isFinite() ||
      !std::isfinite(kf.stamp_s)) {
    result.outcome = KeyframeOutcome::kBadPose;
    result.detail = "non-finite stamp, odometry, SLAM pose or sensor offset";
    return result;
  }
  const ScanCheck check = CleanScan(&kf.scan, options_.max_invalid_beam_fraction);
  if (!check.ok()) {
    result.outcome = KeyframeOutcome::kBadScan;
    result.detail = check.problem;
    return result;
  }
  const auto& layout = layouts_[static_cast<size_t>(kf.robot_id)];
  if (layout && !layout->sameSensor(kf.scan.layout)) {
    result.outcome = KeyframeOutcome::kBadScan;
    result.detail = "the sensor layout differs from robot " + std::to_string(kf.robot_id) +
                    "'s earlier keyframes";
    return result;
  }
  Insert(std::move(kf));
  return result;
}

int Mapper::Insert(Keyframe kf) {
  const auto t0 = std::chrono::steady_clock::now();
  const int r = kf.robot_id;
  const uint32_t s = kf.seq;
  auto& chain = chains_[static_cast<size_t>(r)];
  if (!layouts_[static_cast<size_t>(r)]) layouts_[static_cast<size_t>(r)] = kf.scan.layout;

  // Initial estimate: keyframe 0 sits at the known start pose (odometry starts there); an own
  // keyframe follows the odometry from the previous one; another robot's comes with its sender's
  // estimate, unless that is far from where the odometry from its predecessor (seq - 1) puts it in
  // this graph: then the sender's estimate predates or lacks corrections this graph made, and the
  // odometry prediction is taken.
  Pose2D initial = kf.slam_pose;
  const bool fixed = s == 0;
  const auto previous = s > 0 ? chain.find(s - 1) : chain.end();
  if (fixed) {
    initial = starts_[static_cast<size_t>(r)] * kf.odom_pose;
  } else if (previous != chain.end()) {
    const Node& prev = nodes_[static_cast<size_t>(previous->second)];
    const Pose2D predicted = EstimateOf(previous->second) * Between(prev.keyframe.odom_pose, kf.odom_pose);
    if (r == robot_id_ ||
        (predicted.translation() - initial.translation()).norm() > options_.team_prior_max_disagreement_m ||
        std::abs(NormalizeAngle(predicted.theta - initial.theta)) > options_.team_prior_max_disagreement_rad)
      initial = predicted;
  }
  Node node;
  node.points = ScanPoints(kf.scan, kf.sensor_offset, options_.match_max_range_m,
                           options_.match_point_spacing_m);
  for (const auto& p : node.points) node.max_point_range_m = std::max(node.max_point_range_m, p.norm());
  {
    // Which side of its surface each point was seen from: the normal of the chord through its
    // neighbours (beam order), turned towards the sensor; the ray back to the sensor otherwise.
    const Eigen::Vector2d sensor = kf.sensor_offset.translation();
    node.facing.resize(node.points.size());
    for (size_t i = 0; i < node.points.size(); ++i) {
      const Eigen::Vector2d back = (sensor - node.points[i]).normalized();
      node.facing[i] = back;
      if (i == 0 || i + 1 == node.points.size()) continue;
      const Eigen::Vector2d chord = node.points[i + 1] - node.points[i - 1];
      if (chord.norm() > options_.matcher.normal_max_chord_m || chord.norm() < 1e-6) continue;
      Eigen::Vector2d n(-chord.y(), chord.x());
      n.normalize();
      node.facing[i] = n.dot(back) >= 0.0 ? n : -n;
    }
  }
  const double free_range = std::min(options_.grid.max_free_range_m, kf.scan.layout.range_max_m);
  for (float r : kf.scan.ranges)
    if (!std::isnan(r))
      node.max_drawn_range_m = std::max(node.max_drawn_range_m, std::min<double>(r, free_range));
  node.max_drawn_range_m += std::hypot(kf.sensor_offset.x, kf.sensor_offset.y);
  node.keyframe = std::move(kf);
  node.graph_id = graph_.AddNode(initial, fixed);
  const int id = node.graph_id;
  nodes_.push_back(std::move(node));

  // Odometry edges to the nearest present neighbours in seq (replacing an edge across a gap).
  auto upper = chain.upper_bound(s);
  std::optional<std::pair<uint32_t, int>> lower_nb, upper_nb;
  if (upper != chain.end()) upper_nb = *upper;
  if (upper != chain.begin()) lower_nb = *std::prev(upper);
  auto odom_edge = [&](int from, int to) {
    PoseGraphEdge e;
    e.from = from;
    e.to = to;
    e.measurement = Between(nodes_[static_cast<size_t>(from)].keyframe.odom_pose,
                            nodes_[static_cast<size_t>(to)].keyframe.odom_pose);
    e.information = OdometryInformation(e.measurement);
    e.type = EdgeType::kOdometry;
    return graph_.AddEdge(e);
  };
  if (lower_nb) {
    auto bridging = odom_edges_.find({r, lower_nb->first});
    if (bridging != odom_edges_.end()) graph_.DeactivateEdge(bridging->second);
    odom_edges_[{r, lower_nb->first}] = odom_edge(lower_nb->second, id);
  }
  if (upper_nb) odom_edges_[{r, s}] = odom_edge(id, upper_nb->second);
  chain[s] = id;
  // The chain's gaps, for Stats (called after every keyframe: walking all chains there was ~1 %
  // of a team's CPU late in a run).
  std::vector<uint32_t>& gap_starts = gap_starts_[static_cast<size_t>(r)];
  gap_starts.clear();
  uint32_t expected = 0;
  for (const auto& entry : chain) {
    if (entry.first > expected) gap_starts.push_back(expected);
    expected = entry.first + 1;
  }
  by_stamp_[static_cast<size_t>(r)].emplace(nodes_[static_cast<size_t>(id)].keyframe.stamp_s, id);

  // A chain without its keyframe 0 is anchored by a weak prior at the sender's estimate.
  int& prior = prior_node_[static_cast<size_t>(r)];
  if (fixed && prior >= 0) {
    graph_.ClearPrior(prior);
    prior = -1;
  } else if (!fixed && !chain.count(0) && prior < 0) {
    Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
    info(0, 0) = info(1, 1) = 1.0 / std::pow(options_.gap_prior_sigma_xy_m, 2);
    info(2, 2) = 1.0 / std::pow(options_.gap_prior_sigma_theta_rad, 2);
    graph_.SetPrior(id, initial, info);
    prior = id;
  }

  if (!fixed) FrontEnd(id);
  last_front_end_s_ = Seconds(t0);

  Draw(&nodes_[static_cast<size_t>(id)], EstimateOf(id));
  ++map_revision_;

  LoopClosures(id);
  ++keyframes_since_optimization_;
  ++graph_revision_;
  added_since_optimization_.push_back(id);
  if (optimize_now_ || (closures_since_optimization_ > 0 &&
                        keyframes_since_optimization_ >= options_.optimize_min_keyframes))
    OptimizeAfterClosures();
  return id;
}

std::vector<int> Mapper::ChainNeighbours(int robot_id, uint32_t seq, int count) const {
  std::vector<int> out;
  const auto& chain = chains_[static_cast<size_t>(robot_id)];
  auto up = chain.upper_bound(seq);
  auto down = chain.lower_bound(seq);  // first >= seq; step back for the ones below
  while (static_cast<int>(out.size()) < count) {
    const bool has_down = down != chain.begin();
    const bool has_up = up != chain.end();
    if (!has_down && !has_up) break;
    // Prefer the closer side, the lower one on ties (earlier keyframes are better settled).
    const bool take_down =
        has_down && (!has_up || seq - std::prev(down)->first <= up->first - seq);
    if (take_down) {
      --down;
      out.push_back(down->second);
    } else {
      out.push_back(up->second);
      ++up;
    }
  }
  return out;
}

std::vector<Eigen::Vector2d> Mapper::MapPoints(const std::vector<int>& nodes, const Node& scan,
                                               const Pose2D& prior, const SearchWindow& window) const {
  // Where the scan's points can land: their box at the prior turned by -, 0 and + the angular
  // window, grown by the linear window, the arc's bulge and the field's reach. Map points farther
  // out cannot change the score of any candidate pose, so the field is built without them.
  const double reach = window.linear_m + options_.matcher.field_max_distance_m +
                       scan.max_point_range_m * (1.0 - std::cos(window.angular_rad)) +
                       2.0 * options_.matcher.field_resolution_m;
  Eigen::Vector2d lo = prior.translation(), hi = prior.translation();
  for (double turn : {-window.angular_rad, 0.0, window.angular_rad}) {
    const Pose2D pose{prior.x, prior.y, prior.theta + turn};
    for (const auto& p : scan.points) {
      const Eigen::Vector2d q = pose * p;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  lo.array() -= reach;
  hi.array() += reach;
  std::vector<Eigen::Vector2d> points;
  const bool facing = options_.match_seen_side_only;
  const Eigen::Vector2d sensor = (prior * scan.keyframe.sensor_offset).translation();
  for (int n : nodes) {
    const Pose2D& pose = EstimateOf(n);
    const Node& node = nodes_[static_cast<size_t>(n)];
    const Keyframe& kf = node.keyframe;
    const std::vector<Segment> bodies = TeammatesAt(kf.robot_id, kf.stamp_s);
    const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
    for (size_t i = 0; i < node.points.size(); ++i) {
      const Eigen::Vector2d q = pose * node.points[i];
      if (!(q.x() >= lo.x() && q.y() >= lo.y() && q.x() <= hi.x() && q.y() <= hi.y())) continue;
      // A surface the scan would see from its other side (a thin wall seen from the corridor
      // and from the room) is not what the scan saw.
      const Eigen::Vector2d& f = node.facing[i];
      if (facing && Eigen::Vector2d(c * f.x() - sn * f.y(), sn * f.x() + c * f.y()).dot(sensor - q) < 0.0) continue;
      if (!OnTeammate(q, bodies)) points.push_back(q);
    }
  }
  return points;
}

std::optional<Mapper::Segment> Mapper::RobotAt(int robot_id, double stamp_s) const {
  const auto& times = by_stamp_[static_cast<size_t>(robot_id)];
  if (times.empty()) {
    const Eigen::Vector2d start = starts_[static_cast<size_t>(robot_id)].translation();
    return Segment{start, start};
  }
  const auto after = times.upper_bound(stamp_s);  // first keyframe later than the stamp
  if (after == times.begin()) {
    // Before the first keyframe we have: at the start pose if that keyframe is the first.
    const Node& first = nodes_[static_cast<size_t>(after->second)];
    if (first.keyframe.seq != 0) return std::nullopt;
    const Eigen::Vector2d p = EstimateOf(after->second).translation();
    return Segment{p, p};
  }
  const auto before = std::prev(after);
  const Pose2D& from = EstimateOf(before->second);
  if (after != times.end()) return Segment{from.translation(), EstimateOf(after->second).translation()};
  const double ahead = std::min(options_.teammate_max_speed_mps * std::max(0.0, stamp_s - before->first),
                                options_.keyframes.min_travel_distance_m);
  return Segment{from.translation(),
                 from.translation() + ahead * Eigen::Vector2d(std::cos(from.theta), std::sin(from.theta))};
}

std::vector<Mapper::Segment> Mapper::TeammatesAt(int robot_id, double stamp_s) const {
  std::vector<Segment> out;
  if (options_.teammate_body_radius_m <= 0.0) return out;
  for (int j = 0; j < teamSize(); ++j)
    if (j != robot_id)
      if (const auto s = RobotAt(j, stamp_s)) out.push_back(*s);
  return out;
}

bool Mapper::OnTeammate(const Eigen::Vector2d& q, const std::vector<Segment>& bodies) const {
  const double r2 = options_.teammate_body_radius_m * options_.teammate_body_radius_m;
  for (const Segment& s : bodies) {
    const Eigen::Vector2d d = s.b - s.a;
    const double len2 = d.squaredNorm();
    const double f = len2 > 0.0 ? std::clamp((q - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
    if ((q - (s.a + f * d)).squaredNorm() <= r2) return true;
  }
  return false;
}

std::vector<bool> Mapper::TeammateBeams(const Node& node, const Pose2D& pose) const {
  const Keyframe& kf = node.keyframe;
  const std::vector<Segment> bodies = TeammatesAt(kf.robot_id, kf.stamp_s);
  if (bodies.empty()) return {};
  const Pose2D sensor = pose * kf.sensor_offset;
  const ScanLayout& layout = kf.scan.layout;
  const int beams = static_cast<int>(kf.scan.ranges.size());
  // Only the beams towards a body within the scan's reach can end on it: those within the angle
  // that the body's bounding circle subtends at the sensor.
  std::vector<bool> candidate(static_cast<size_t>(beams), false);
  bool any_candidate = false;
  for (const Segment& body : bodies) {
    const Eigen::Vector2d centre = 0.5 * (body.a + body.b);
    const double radius = 0.5 * (body.b - body.a).norm() + options_.teammate_body_radius_m;
    const Eigen::Vector2d to = centre - sensor.translation();
    const double d = to.norm();
    if (d - radius > node.max_drawn_range_m) continue;
    if (d <= radius) {
      std::fill(candidate.begin(), candidate.end(), true);
      any_candidate = true;
      break;
    }
    const double half = std::asin(radius / d);
    const double mid = NormalizeAngle(std::atan2(to.y(), to.x()) - sensor.theta) - layout.angle_min_rad;
    for (double turn : {-2.0 * M_PI, 0.0, 2.0 * M_PI}) {  // a scan may cover the full circle
      const int first = std::max(0, static_cast<int>(std::floor((mid + turn - half) / layout.angle_increment_rad)));
      const int last = std::min(beams - 1, static_cast<int>(std::ceil((mid + turn + half) / layout.angle_increment_rad)));
      for (int k = first; k <= last; ++k) candidate[static_cast<size_t>(k)] = any_candidate = true;
    }
  }
  if (!any_candidate) return {};
  std::vector<bool> out(static_cast<size_t>(beams), false);
  bool any = false;
  for (int k = 0; k < beams; ++k) {
    const float r = kf.scan.ranges[static_cast<size_t>(k)];
    if (!candidate[static_cast<size_t>(k)] || !std::isfinite(r)) continue;
    const double a = sensor.theta + layout.angle_min_rad + k * layout.angle_increment_rad;
    const Eigen::Vector2d q = sensor.translation() + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    if (OnTeammate(q, bodies)) out[static_cast<size_t>(k)] = any = true;
  }
  if (!any) return {};
  return out;
}

std::vector<Eigen::Vector2d> Mapper::StaticPoints(const Node& node, const Pose2D& pose) const {
  const std::vector<Segment> bodies = TeammatesAt(node.keyframe.robot_id, node.keyframe.stamp_s);
  if (bodies.empty()) return node.points;
  std::vector<Eigen::Vector2d> out;
  out.reserve(node.points.size());
  for (const auto& p : node.points)
    if (!OnTeammate(pose * p, bodies)) out.push_back(p);
  return out;
}

Eigen::Matrix3d Mapper::OdometryInformation(const Pose2D& delta) const {
  const double d = std::hypot(delta.x, delta.y);
  const double sxy = options_.odom_sigma_xy_m + options_.odom_sigma_xy_per_m * d;
  const double sth = options_.odom_sigma_theta_rad +
                     options_.odom_sigma_theta_per_rad * std::abs(delta.theta) +
                     options_.odom_sigma_theta_per_m * d;
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  info(0, 0) = info(1, 1) = 1.0 / (sxy * sxy);
  info(2, 2) = 1.0 / (sth * sth);
  return info;
}

// The matcher's normalised information (x, y, theta in map), scaled so that a well-constrained
// match has sigma match_sigma_xy_m / match_sigma_theta_rad, with nothing along a degeneracy.
Eigen::Matrix3d Mapper::MatchInformation(const MatchResult& m) const {
  Eigen::Matrix3d h = m.information;
  if (m.degenerate) {
    Eigen::Matrix3d p = Eigen::Matrix3d::Identity();
    p.topLeftCorner<2, 2>() -= m.degenerate_direction * m.degenerate_direction.transpose();
    h = p.transpose() * h * p;
    h.topLeftCorner<2, 2>() += 1e-6 * m.degenerate_direction * m.degenerate_direction.transpose();
  }
  const double sxy = 1.0 / (options_.match_sigma_xy_m * std::sqrt(0.5));
  const double sth = 1.0 / (options_.match_sigma_theta_rad * std::sqrt(std::max(h(2, 2), 1e-6)));
  const Eigen::Vector3d s(sxy, sxy, sth);
  Eigen::Matrix3d info = s.asDiagonal() * h * s.asDiagonal();
  info.diagonal() += Eigen::Vector3d::Constant(1e-6);
  return info;
}

void Mapper::FrontEnd(int id) {
  Node& node = nodes_[static_cast<size_t>(id)];
  const int r = node.keyframe.robot_id;
  std::vector<int> neighbours = ChainNeighbours(r, node.keyframe.seq, options_.local_map_keyframes + 1);
  neighbours.erase(std::remove(neighbours.begin(), neighbours.end(), id), neighbours.end());
  if (neighbours.empty()) return;
  const Pose2D prior = EstimateOf(id);
  if (options_.local_team_keyframes > 0) {
    // The nearest keyframes of the other robots, at most local_team_keyframes_per_robot each.
    std::vector<std::pair<double, int>> near;
    const double r2 = options_.local_team_radius_m * options_.local_team_radius_m;
    for (int j = 0; j < static_cast<int>(nodes_.size()); ++j) {
      if (j == id || nodes_[static_cast<size_t>(j)].keyframe.robot_id == r) continue;
      const double d2 = (EstimateOf(j).translation() - prior.translation()).squaredNorm();
      if (d2 <= r2) near.push_back({d2, j});
    }
    std::sort(near.begin(), near.end());
    std::vector<int> per_robot(static_cast<size_t>(teamSize()), 0);
    int taken = 0;
    for (const auto& [d2, j] : near) {
      if (taken >= options_.local_team_keyframes) break;
      int& count = per_robot[static_cast<size_t>(nodes_[static_cast<size_t>(j)].keyframe.robot_id)];
      if (count >= options_.local_team_keyframes_per_robot) continue;
      ++count;
      ++taken;
      neighbours.push_back(j);
    }
  }
  const SearchWindow window{options_.local_search_window_m, options_.local_search_window_rad};
  const LikelihoodField field(options_.matcher, MapPoints(neighbours, node, prior, window),
                              window.linear_m + options_.matcher.field_max_distance_m);
  const std::vector<Eigen::Vector2d> points = StaticPoints(node, prior);
  teammate_points_ += node.points.size() - points.size();
  const MatchResult m = matcher_.Match(field, points, prior, window);
  if (!m.success || m.score < options_.min_match_score) return;  // keep the odometry estimate
  // Plausibility: the match may not move the keyframe far from its odometry prediction.
  const auto& chain = chains_[static_cast<size_t>(r)];
  if (node.keyframe.seq > 0) {
    const auto previous = chain.find(node.keyframe.seq - 1);
    if (previous != chain.end()) {
      const Node& p = nodes_[static_cast<size_t>(previous->second)];
      const Pose2D predicted = EstimateOf(previous->second) * Between(p.keyframe.odom_pose, node.keyframe.odom_pose);
      if ((m.pose.translation() - predicted.translation()).norm() > options_.front_end_max_correction_m ||
          std::abs(NormalizeAngle(m.pose.theta - predicted.theta)) > options_.front_end_max_correction_rad) {
        ++implausible_matches_;
        return;
      }
    }
  }
  graph_.setPose(id, m.pose);
  const int anchor = neighbours.front();
  PoseGraphEdge e;
  e.from = anchor;
  e.to = id;
  e.measurement = Between(EstimateOf(anchor), m.pose);
  const Eigen::Matrix3d to_map = FrameToMap(EstimateOf(anchor));
  e.information = to_map.transpose() * MatchInformation(m) * to_map;
  e.type = EdgeType::kMatch;
  graph_.AddEdge(e);
}

void Mapper::LoopClosures(int id) {
  const Node& node = nodes_[static_cast<size_t>(id)];
  const int r = node.keyframe.robot_id;
  const int s = static_cast<int>(node.keyframe.seq);
  const int now = static_cast<int>(nodes_.size());
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const PendingClosure& p) {
                                  return now - p.created_at > options_.loop_pending_keyframes;
                                }),
                 pending_.end());
  if (options_.loop_max_candidates == 0) return;
  const Pose2D estimate = EstimateOf(id);
  // The nearest candidate of each robot.
  std::vector<std::pair<double, int>> best(static_cast<size_t>(teamSize()), {1e300, -1});
  const double r2 = options_.loop_search_radius_m * options_.loop_search_radius_m;
  for (int j = 0; j < static_cast<int>(nodes_.size()); ++j) {
    const Keyframe& other = nodes_[static_cast<size_t>(j)].keyframe;
    if (other.robot_id == r && std::abs(static_cast<int>(other.seq) - s) < options_.loop_min_seq_gap)
      continue;
    if (s - last_closure_at_[static_cast<size_t>(r)][static_cast<size_t>(other.robot_id)] <
        options_.loop_closure_spacing_keyframes)
      continue;
    const double d2 = (EstimateOf(j).translation() - estimate.translation()).squaredNorm();
    auto& b = best[static_cast<size_t>(other.robot_id)];
    if (d2 < r2 && d2 < b.first) b = {d2, j};
  }
  std::sort(best.begin(), best.end());
  if (best.front().second < 0) return;
  // A closure scoring below loop_min_score is rejected, so the search may give up on poses
  // that cannot come near it. Refinement moved the score of bench_mapper's 6,000 closure
  // attempts by at most +0.08 from the best lattice pose's; the margin is twice that.
  constexpr double kRefinementScoreMargin = 0.15;
  SearchWindow window{options_.loop_search_window_m, options_.loop_search_window_rad};
  window.min_score = std::max(0.0, options_.loop_min_score - kRefinementScoreMargin);
  const std::vector<Eigen::Vector2d> points = StaticPoints(node, estimate);
  for (int c = 0; c < options_.loop_max_candidates && c < teamSize(); ++c) {
    const int candidate = best[static_cast<size_t>(c)].second;
    if (candidate < 0) break;
    const Keyframe& ck = nodes_[static_cast<size_t>(candidate)].keyframe;
    std::vector<int> local = ChainNeighbours(ck.robot_id, ck.seq, options_.loop_local_map_keyframes);
    if (ck.robot_id == r) {
      local.erase(std::remove_if(local.begin(), local.end(),
                                 [&](int n) {
                                   return std::abs(static_cast<int>(
                                              nodes_[static_cast<size_t>(n)].keyframe.seq) - s) <
                                          options_.loop_min_seq_gap / 2;
                                 }),
                  local.end());
    }
    if (local.empty()) continue;
    const LikelihoodField field(options_.matcher, MapPoints(local, node, estimate, window),
                                window.linear_m + options_.matcher.field_max_distance_m);
    const MatchResult m = matcher_.Match(field, points, estimate, window);
    if (!m.success || m.degenerate || m.score < options_.loop_min_score) continue;
    PendingClosure closure;
    closure.from_node = candidate;
    closure.to_node = id;
    closure.measurement = Between(EstimateOf(candidate), m.pose);
    const Eigen::Matrix3d to_map = FrameToMap(EstimateOf(candidate));
    closure.information = to_map.transpose() * MatchInformation(m) * to_map;
    closure.correction = m.pose * estimate.inverse();
    closure.created_at = now;
    const double shift = (m.pose.translation() - estimate.translation()).norm();
    const double turn = std::abs(NormalizeAngle(m.pose.theta - estimate.theta));
    if (shift <= options_.loop_direct_accept_m && turn <= options_.loop_direct_accept_rad) {
      AddLoopEdge(closure);
      last_closure_at_[static_cast<size_t>(r)][static_cast<size_t>(ck.robot_id)] = s;
      continue;
    }
    // A large correction needs a second, independent closure that implies the same correction.
    bool confirmed = false;
    for (size_t i = 0; i < pending_.size(); ++i) {
      const PendingClosure& p = pending_[i];
      if (p.to_node == id) continue;
      const Pose2D diff = Between(p.correction, closure.correction);
      if (std::hypot(diff.x, diff.y) <= options_.loop_agreement_m &&
          std::abs(diff.theta) <= options_.loop_agreement_rad) {
        AddLoopEdge(p);
        AddLoopEdge(closure);
        --rejected_loop_closures_;  // p was counted as unconfirmed
        pending_.erase(pending_.begin() + static_cast<long>(i));
        last_closure_at_[static_cast<size_t>(r)][static_cast<size_t>(ck.robot_id)] = s;
        optimize_now_ = true;
        confirmed = true;
        break;
      }
    }
    if (!confirmed) {
      pending_.push_back(closure);
      ++rejected_loop_closures_;  // unconfirmed; taken back if a later closure confirms it
    }
  }
}

void Mapper::AddLoopEdge(const PendingClosure& closure) {
  PoseGraphEdge e;
  e.from = closure.from_node;
  e.to = closure.to_node;
  e.measurement = closure.measurement;
  e.information = closure.information;
  e.type = EdgeType::kLoopClosure;
  graph_.AddEdge(e);
  closure_ends_.push_back(e.from);
  closure_ends_.push_back(e.to);
  ++loop_closures_;
  ++closures_since_optimization_;
}

void Mapper::Optimize() {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  last_optimization_ = graph_.Optimize();
  ++full_optimizations_;
  FinishOptimization(t0, cpu0);
}

void Mapper::OptimizeAfterClosures() {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  std::vector<int> region;
  const bool use_region = options_.region_radius_m > 0.0 &&
                          static_cast<int>(nodes_.size()) >= options_.region_min_keyframes;
  if (use_region) {
    std::vector<bool> in(nodes_.size(), false);
    for (int n : added_since_optimization_) in[static_cast<size_t>(n)] = true;
    std::vector<Eigen::Vector2d> centres;
    for (int n : closure_ends_) centres.push_back(EstimateOf(n).translation());
    const double r2 = options_.region_radius_m * options_.region_radius_m;
    for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
      const Eigen::Vector2d p = EstimateOf(n).translation();
      for (const Eigen::Vector2d& c : centres)
        if ((p - c).squaredNorm() <= r2) {
          in[static_cast<size_t>(n)] = true;
          break;
        }
      if (in[static_cast<size_t>(n)]) region.push_back(n);
    }
  }
  const bool region_first = use_region && 2 * region.size() <= nodes_.size();
  bool full = !region_first;
  if (region_first) {
    last_optimization_ = graph_.OptimizeRegion(region);
    full = last_optimization_.boundary_chi2_max > options_.region_max_boundary_chi2;
  }
  if (full) {
    const OptimizationSummary region_summary = last_optimization_;
    last_optimization_ = graph_.Optimize();
    if (region_first) {
      last_optimization_.build_s += region_summary.build_s;
      last_optimization_.solve_s += region_summary.solve_s;
      last_optimization_.iterations += region_summary.iterations;
    }
    ++full_optimizations_;
  }
  FinishOptimization(t0, cpu0);
}

void Mapper::FinishOptimization(std::chrono::steady_clock::time_point started, double started_cpu_s) {
  last_optimization_s_ = Seconds(started);
  last_optimization_cpu_s_ = ThreadCpuSeconds() - started_cpu_s;
  ++optimizations_;
  added_since_optimization_.clear();
  closure_ends_.clear();
  keyframes_since_optimization_ = 0;
  closures_since_optimization_ = 0;
  optimize_now_ = false;
  grid_stale_ = true;
  ++map_revision_;
  ++graph_revision_;
}

void Mapper::FlushGrid() {
  if (!grid_stale_) return;
  grid_stale_ = false;
  // Every drawn cell moves by at most the translation plus the turn times the beam length.
  auto moved = [&](const Node& n) {
    const Pose2D& now = EstimateOf(n.graph_id);
    return !n.rendered ||
           (now.translation() - n.rendered_pose.translation()).norm() +
                   std::abs(NormalizeAngle(now.theta - n.rendered_pose.theta)) * n.max_drawn_range_m >=
               options_.regrid_tolerance_m;
  };
  size_t movers = 0;
  for (const Node& n : nodes_) movers += moved(n) ? 1 : 0;
  if (options_.regrid_rebuild_fraction < 1.0 &&
      static_cast<double>(movers) > options_.regrid_rebuild_fraction * static_cast<double>(nodes_.size())) {
    ++flush_rebuilds_;
    RenderAll();
    return;
  }
  for (Node& n : nodes_) {
    if (!moved(n)) continue;
    if (n.rendered) ++redrawn_keyframes_;
    Draw(&n, EstimateOf(n.graph_id));
  }
}

void Mapper::Draw(Node* n, const Pose2D& pose) {
  const Keyframe& kf = n->keyframe;
  if (n->rendered) grid_.Remove(kf.scan, kf.sensor_offset, n->rendered_pose, n->rendered_teammates);
  n->rendered_teammates = TeammateBeams(*n, pose);
  grid_.Add(kf.scan, kf.sensor_offset, pose, n->rendered_teammates);
  n->rendered = true;
  n->rendered_pose = pose;
}

void Mapper::RebuildGrid() {
  grid_stale_ = false;
  ++map_revision_;
  RenderAll();
}

void Mapper::RenderAll() {
  grid_.Clear();
  for (Node& n : nodes_) {
    n.rendered = false;
    Draw(&n, EstimateOf(n.graph_id));
  }
}

Pose2D Mapper::MapToOdom() const {
  const auto& chain = chains_[static_cast<size_t>(robot_id_)];
  if (chain.empty()) return starts_[static_cast<size_t>(robot_id_)];
  const int last = chain.rbegin()->second;
  return EstimateOf(last) * nodes_[static_cast<size_t>(last)].keyframe.odom_pose.inverse();
}

MapperStats Mapper::Stats() const {
  MapperStats st;
  for (int r = 0; r < teamSize(); ++r) {
    const auto& chain = chains_[static_cast<size_t>(r)];
    st.keyframes_per_robot.push_back(static_cast<uint32_t>(chain.size()));
    st.total_keyframes += static_cast<uint32_t>(chain.size());
    for (const uint32_t seq : gap_starts_[static_cast<size_t>(r)]) st.gaps.push_back({r, seq});
  }
  st.loop_closures = loop_closures_;
  st.rejected_loop_closures = rejected_loop_closures_;
  st.optimizations = optimizations_;
  st.full_optimizations = full_optimizations_;
  st.implausible_matches = implausible_matches_;
  st.teammate_points = teammate_points_;
  return st;
}

std::vector<GraphNodeView> Mapper::Nodes() const {
  std::vector<GraphNodeView> out;
  out.reserve(nodes_.size());
  for (const Node& n : nodes_)
    out.push_back({n.keyframe.robot_id, n.keyframe.seq, EstimateOf(n.graph_id)});
  return out;
}

std::vector<GraphEdgeView> Mapper::Edges() const {
  std::vector<GraphEdgeView> out;
  for (const PoseGraphEdge& e : graph_.edges()) {
    if (!e.active) continue;
    out.push_back({EstimateOf(e.from), EstimateOf(e.to), e.type,
                   nodes_[static_cast<size_t>(e.from)].keyframe.robot_id,
                   nodes_[static_cast<size_t>(e.to)].keyframe.robot_id});
  }
  return out;
}

std::optional<Pose2D> Mapper::KeyframePose(int robot_id, uint32_t seq) const {
  if (robot_id < 0 || robot_id >= teamSize()) return std::nullopt;
  const auto& chain = chains_[static_cast<size_t>(robot_id)];
  auto it = chain.find(seq);
  if (it == chain.end()) return std::nullopt;
  return EstimateOf(it->second);
}

size_t Mapper::memoryBytes() const {
  size_t bytes = grid_.memoryBytes();
  for (const Node& n : nodes_)
    bytes += sizeof(Node) + n.keyframe.scan.ranges.capacity() * sizeof(float) +
             (n.points.capacity() + n.facing.capacity()) * sizeof(Eigen::Vector2d) +
             n.rendered_teammates.capacity() / 8;
  bytes += graph_.edges().capacity() * sizeof(PoseGraphEdge) +
           static_cast<size_t>(graph_.size()) * (sizeof(Pose2D) + 1);
  return bytes;
}

}  // namespace mapper
}  // namespace coop_explore
