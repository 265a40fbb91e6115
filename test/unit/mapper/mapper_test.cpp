#include "coop_explore/mapper/mapper.h"

#include <algorithm>
#include <memory>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_helpers.h"

namespace coop_explore {
namespace mapper {
namespace {

using testing::IsNearPose;

// One robot's drive: true poses, noisy odometry, and its mapper's keyframes with their truth.
struct Drive {
  std::vector<Pose2D> truth, odom;
  std::vector<Keyframe> keyframes;
  std::vector<Pose2D> keyframe_truth;
};

class MapperTest : public ::testing::Test {
 protected:
  MapperTest() : starts_({{1.5, 1.5, 0.0}, {1.5, 3.0, M_PI / 2}}) {}

  // Drives robot `id` along `waypoints` in the loop world, feeding `mapper` every scan (0.25 m
  // apart), and optionally a list of team keyframes to deliver along the way.
  Drive Run(Mapper* mapper, int id, const std::vector<Eigen::Vector2d>& waypoints, uint64_t seed) {
    Drive d;
    d.truth = testing::Route(waypoints, 0.25, 0.25);
    std::mt19937_64 rng(seed);
    d.odom = testing::NoisyOdometry(d.truth, 0.03, 0.05, &rng, 0.01);
    for (size_t i = 0; i < d.truth.size(); ++i) {
      std::string problem;
      auto kf = mapper->AddOwnScan(testing::SimulateScan(world_, d.truth[i], laser_, 0.01, &rng),
                                   0.1 * i, d.odom[i], laser_, &problem);
      EXPECT_TRUE(problem.empty()) << problem;
      if (kf) {
        d.keyframes.push_back(*kf);
        d.keyframe_truth.push_back(d.truth[i]);
      }
    }
    (void)id;
    return d;
  }
  double Rmse(const Mapper& mapper, int robot, const Drive& d) const {
    double sum = 0.0;
    for (size_t k = 0; k < d.keyframes.size(); ++k) {
      const auto pose = mapper.KeyframePose(robot, d.keyframes[k].seq);
      EXPECT_TRUE(pose);
      if (pose) sum += (pose->translation() - d.keyframe_truth[k].translation()).squaredNorm();
    }
    return std::sqrt(sum / d.keyframes.size());
  }
  std::vector<Eigen::Vector2d> Route0() const {
    return {{1.5, 1.5}, {18.5, 1.5}, {18.5, 12.5}, {1.5, 12.5}, {1.5, 1.5}, {12, 1.5}};
  }
  std::vector<Eigen::Vector2d> Route1() const {
    return {{1.5, 3.0}, {1.5, 12.5}, {18.5, 12.5}, {18.5, 1.5}, {4, 1.5}, {1.5, 1.5}, {1.5, 8}};
  }

  MapperOptions options_;  // shipped defaults
  const std::vector<Pose2D> starts_;
  const testing::World world_ = testing::Loop();
  const Pose2D laser_{0.2, 0.0, 0.0};
};

TEST_F(MapperTest, MapToOdomIsTheStartPoseBeforeTheFirstKeyframe) {
  Mapper mapper(options_, 1, starts_);
  EXPECT_THAT(mapper.MapToOdom(), IsNearPose(starts_[1], 1e-12));
  EXPECT_EQ(mapper.Stats().total_keyframes, 0u);
}

TEST_F(MapperTest, ASingleRobotClosesTheLoopAndStaysAccurate) {
  Mapper mapper(options_, 0, starts_);
  const Drive d = Run(&mapper, 0, Route0(), 11);
  // Keyframes: the route is ~68 m plus four 90-degree turns, one per metre or per 0.52 rad.
  EXPECT_GE(d.keyframes.size(), 55u);
  EXPECT_LE(d.keyframes.size(), 90u);
  const MapperStats stats = mapper.Stats();
  EXPECT_EQ(stats.keyframes_per_robot[0], d.keyframes.size());
  EXPECT_EQ(stats.total_keyframes, d.keyframes.size());
  EXPECT_GT(stats.loop_closures, 0u);
  EXPECT_GT(stats.optimizations, 0u);
  EXPECT_LT(Rmse(mapper, 0, d), 0.10);
  // The odometry alone is much worse: the test is not trivially passed.
  double odom_sum = 0.0;
  for (size_t k = 0; k < d.keyframes.size(); ++k)
    odom_sum += ((starts_[0] * d.keyframes[k].odom_pose).translation() - d.keyframe_truth[k].translation()).squaredNorm();
  EXPECT_GT(std::sqrt(odom_sum / d.keyframes.size()), 0.3);
  // map -> odom maps the current odometry onto the truth.
  EXPECT_THAT(mapper.EstimateInMap(d.odom.back()), IsNearPose(d.truth.back(), 0.15));
  // The map's walls are where the world's are.
  const OccupancyGrid grid = mapper.Map();
  auto at = [&](double x, double y) { return grid.cells[static_cast<size_t>(grid.geometry.worldToIndex({x, y}))]; };
  auto occupied_near = [&](double x, double y) {  // within one cell
    for (double dx : {-0.05, 0.0, 0.05})
      for (double dy : {-0.05, 0.0, 0.05})
        if (at(x + dx, y + dy) == kOccupied) return true;
    return false;
  };
  EXPECT_TRUE(occupied_near(10.0, 0.0));   // outer south wall
  EXPECT_TRUE(occupied_near(10.0, 3.0));   // inner block's south wall
  EXPECT_TRUE(occupied_near(20.0, 10.0));  // outer east wall
  EXPECT_EQ(at(10.0, 1.5), kFree);
  EXPECT_EQ(at(10.0, 7.0), kUnknown);  // inside the inner block
}

// Cells of `a` and `b` (same resolution, world-fixed cells) that differ, over the union of both;
// a cell outside a grid counts as unknown there.
int DifferingCells(const OccupancyGrid& a, const OccupancyGrid& b, int* known) {
  auto value = [](const OccupancyGrid& g, const Eigen::Vector2d& p) -> int8_t {
    const Eigen::Vector2i c = g.geometry.worldToCell(p);
    return g.geometry.contains(c.x(), c.y()) ? g.at(c.x(), c.y()) : kUnknown;
  };
  int differ = 0;
  *known = 0;
  for (const OccupancyGrid* g : {&a, &b})
    for (int i = 0; i < g->geometry.size(); ++i) {
      const Eigen::Vector2d p = g->geometry.indexToWorld(i);
      const int8_t va = value(a, p), vb = value(b, p);
      if (g == &b && a.geometry.contains(a.geometry.worldToCell(p).x(), a.geometry.worldToCell(p).y()))
        continue;  // counted in the pass over a
      if (va != kUnknown || vb != kUnknown) ++*known;
      if (va != vb) ++differ;
    }
  return differ;
}

// The map asked for every few scans (as the node does) while loops close: the batched redraw of
// moved keyframes gives exactly the grid of a full rebuild when every motion is redrawn.
TEST_F(MapperTest, BatchedRedrawAfterOptimisationsEqualsAFullRebuild) {
  options_.regrid_tolerance_m = 1e-9;
  options_.regrid_rebuild_fraction = 1.0;  // the redraw itself, never the rebuild
  Mapper mapper(options_, 0, starts_);
  const std::vector<Pose2D> truth = testing::Route(Route0(), 0.25, 0.25);
  std::mt19937_64 rng(11);
  const std::vector<Pose2D> odom = testing::NoisyOdometry(truth, 0.03, 0.05, &rng, 0.01);
  int stale_flushes = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    std::string problem;
    mapper.AddOwnScan(testing::SimulateScan(world_, truth[i], laser_, 0.01, &rng), 0.1 * i, odom[i],
                      laser_, &problem);
    if (i % 40 == 39) {
      if (mapper.gridStale()) ++stale_flushes;
      mapper.Map();
      EXPECT_FALSE(mapper.gridStale());
    }
  }
  ASSERT_GT(mapper.Stats().optimizations, 1u);
  EXPECT_GT(stale_flushes, 0);
  mapper.Optimize();
  EXPECT_TRUE(mapper.gridStale());
  const uint64_t revision = mapper.mapRevision();
  const OccupancyGrid flushed = mapper.Map();
  EXPECT_GT(mapper.redrawnKeyframes(), 0u);
  EXPECT_EQ(mapper.mapRevision(), revision);  // the redraw only catches up with the optimisation
  mapper.RebuildGrid();
  const OccupancyGrid rebuilt = mapper.Map();
  int known = 0;
  EXPECT_EQ(DifferingCells(flushed, rebuilt, &known), 0);
  EXPECT_GT(known, 10000);
}

// With the shipped tolerance, keyframes that moved by less than it keep their cells: the map stays
// within a fraction of a percent of a full rebuild, with fewer redraws.
TEST_F(MapperTest, RedrawWithinTheToleranceStaysCloseToAFullRebuild) {
  Mapper mapper(options_, 0, starts_);
  Run(&mapper, 0, Route0(), 11);
  mapper.Optimize();
  const OccupancyGrid flushed = mapper.Map();
  mapper.RebuildGrid();
  int known = 0;
  const int differ = DifferingCells(flushed, mapper.Map(), &known);
  EXPECT_GT(known, 10000);
  EXPECT_LT(differ, 0.005 * known);
}

// A loop closure that moves most keyframes: the next Map() renders the grid once from scratch
// instead of removing and redrawing each moved keyframe (half the renders), with the same result as
// a full rebuild; when the rebuild is switched off, the same flush redraws the keyframes.
TEST_F(MapperTest, FlushRebuildsTheGridWhenMostKeyframesMoved) {
  for (const double fraction : {0.5, 1.0}) {
    options_.regrid_rebuild_fraction = fraction;
    Mapper mapper(options_, 0, starts_);
    Run(&mapper, 0, Route0(), 11);  // the map is asked for only at the end
    ASSERT_GT(mapper.Stats().optimizations, 0u);
    ASSERT_TRUE(mapper.gridStale());
    const OccupancyGrid flushed = mapper.Map();
    if (fraction < 1.0) {
      EXPECT_EQ(mapper.flushRebuilds(), 1u);
      EXPECT_EQ(mapper.redrawnKeyframes(), 0u);
    } else {
      EXPECT_EQ(mapper.flushRebuilds(), 0u);
      EXPECT_GT(mapper.redrawnKeyframes(), mapper.Stats().total_keyframes / 2);
    }
    mapper.RebuildGrid();
    int known = 0;
    const int differ = DifferingCells(flushed, mapper.Map(), &known);
    EXPECT_GT(known, 10000);
    if (fraction < 1.0) {
      EXPECT_EQ(differ, 0);
    }
  }
}

TEST_F(MapperTest, MergesTwoRobotsStreamsWithDuplicatesReorderingAndGaps) {
  Mapper a(options_, 0, starts_), b(options_, 1, starts_);
  const Drive da = Run(&a, 0, Route0(), 21);
  const Drive db = Run(&b, 1, Route1(), 22);
  // b's keyframes reach a reordered (pairs swapped), every 5th twice, and seq 7 held back.
  std::vector<Keyframe> to_a;
  for (size_t k = 0; k + 1 < db.keyframes.size(); k += 2) {
    to_a.push_back(db.keyframes[k + 1]);
    to_a.push_back(db.keyframes[k]);
  }
  if (db.keyframes.size() % 2) to_a.push_back(db.keyframes.back());
  int duplicates = 0;
  for (size_t k = 0; k < to_a.size(); ++k) {
    if (to_a[k].seq == 7) continue;
    const AddResult r = a.AddTeamKeyframe(to_a[k]);
    EXPECT_EQ(r.outcome, KeyframeOutcome::kAdded) << r.detail;
    if (k % 5 == 0) {
      EXPECT_EQ(a.AddTeamKeyframe(to_a[k]).outcome, KeyframeOutcome::kDuplicate);
      ++duplicates;
    }
  }
  EXPECT_GT(duplicates, 5);
  MapperStats stats = a.Stats();
  ASSERT_EQ(stats.gaps.size(), 1u);
  EXPECT_EQ(stats.gaps[0], (std::pair<int, uint32_t>{1, 7}));
  EXPECT_EQ(a.AddTeamKeyframe(db.keyframes[7]).outcome, KeyframeOutcome::kAdded);
  for (const Keyframe& kf : da.keyframes) b.AddTeamKeyframe(kf);
  a.Optimize();
  b.Optimize();

  stats = a.Stats();
  EXPECT_TRUE(stats.gaps.empty());
  EXPECT_EQ(stats.keyframes_per_robot, (std::vector<uint32_t>{static_cast<uint32_t>(da.keyframes.size()),
                                                              static_cast<uint32_t>(db.keyframes.size())}));
  EXPECT_EQ(stats.total_keyframes, da.keyframes.size() + db.keyframes.size());
  EXPECT_EQ(b.Stats().keyframes_per_robot, stats.keyframes_per_robot);
  for (const Mapper* m : {&a, &b}) {
    EXPECT_LT(Rmse(*m, 0, da), 0.10);
    EXPECT_LT(Rmse(*m, 1, db), 0.10);
  }
  // Both mappers hold the same graph: their estimates agree keyframe by keyframe (they saw the
  // keyframes in different orders, so not exactly).
  for (const auto& n : a.Nodes()) {
    const auto other = b.KeyframePose(n.robot_id, n.seq);
    ASSERT_TRUE(other);
    EXPECT_THAT(*other, IsNearPose(n.pose, 0.2)) << "robot " << n.robot_id << " seq " << n.seq;
  }
}

TEST_F(MapperTest, ATeamKeyframeFarFromItsOdometryPredictionStartsThere) {
  Mapper a(options_, 0, starts_), b(options_, 1, starts_);
  const Drive db = Run(&b, 1, Route1(), 22);
  // b's estimates reach a 2 m off from seq 1 on (a sender that has not caught up): a places them
  // by the odometry from its own estimate of the previous keyframe instead, and matches them there.
  for (Keyframe kf : db.keyframes) {
    if (kf.seq > 0) kf.slam_pose = kf.slam_pose * Pose2D{2.0, 0.0, 0.0};
    ASSERT_EQ(a.AddTeamKeyframe(kf).outcome, KeyframeOutcome::kAdded);
  }
  a.Optimize();
  EXPECT_LT(Rmse(a, 1, db), 0.10);
  // Taking every sender's estimate as it comes leaves them off.
  MapperOptions trusting = options_;
  trusting.team_prior_max_disagreement_m = 1e9;
  trusting.team_prior_max_disagreement_rad = 1e9;
  Mapper c(trusting, 0, starts_);
  for (Keyframe kf : db.keyframes) {
    if (kf.seq > 0) kf.slam_pose = kf.slam_pose * Pose2D{2.0, 0.0, 0.0};
    c.AddTeamKeyframe(kf);
  }
  c.Optimize();
  EXPECT_GT(Rmse(c, 1, db), 0.5);
}

TEST_F(MapperTest, RefusesBadKeyframesWithoutLosingAcceptedOnes) {
  Mapper a(options_, 0, starts_), b(options_, 1, starts_);
  const Drive db = Run(&b, 1, {{1.5, 3.0}, {1.5, 8.0}}, 5);
  ASSERT_GE(db.keyframes.size(), 3u);
  ASSERT_EQ(a.AddTeamKeyframe(db.keyframes[0]).outcome, KeyframeOutcome::kAdded);
  Keyframe unknown = db.keyframes[1];
  unknown.robot_id = 7;
  EXPECT_EQ(a.AddTeamKeyframe(unknown).outcome, KeyframeOutcome::kUnknownRobot);
  Keyframe layout = db.keyframes[1];
  layout.scan.layout.beams = 361;
  layout.scan.ranges.resize(361);
  layout.scan.layout.angle_increment_rad *= 2;
  EXPECT_EQ(a.AddTeamKeyframe(layout).outcome, KeyframeOutcome::kBadScan);
  Keyframe nan_pose = db.keyframes[1];
  nan_pose.slam_pose.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(a.AddTeamKeyframe(nan_pose).outcome, KeyframeOutcome::kBadPose);
  Keyframe mine = db.keyframes[1];
  mine.robot_id = 0;
  EXPECT_EQ(a.AddTeamKeyframe(mine).outcome, KeyframeOutcome::kDuplicate);
  EXPECT_EQ(a.AddTeamKeyframe(db.keyframes[1]).outcome, KeyframeOutcome::kAdded);
  EXPECT_EQ(a.Stats().keyframes_per_robot[1], 2u);
  // An own scan with mismatched beams is refused with a reason, and changes nothing.
  std::string problem;
  Scan bad = testing::SimulateScan(world_, starts_[0], laser_);
  bad.ranges.pop_back();
  EXPECT_FALSE(a.AddOwnScan(bad, 0.0, {}, laser_, &problem));
  EXPECT_THAT(problem, ::testing::HasSubstr("ranges"));
  EXPECT_EQ(a.Stats().total_keyframes, 2u);
}

TEST_F(MapperTest, OptionsValidateListsEveryProblem) {
  EXPECT_TRUE(options_.Validate().empty());
  MapperOptions bad = options_;
  bad.keyframes.min_travel_distance_m = -1;
  bad.grid.resolution_m = 0;
  bad.loop_min_score = 2;
  EXPECT_EQ(bad.Validate().size(), 3u);
}

TEST_F(MapperTest, ReturnsOnATeammatesBodyAreKnownFromItsKeyframes) {
  Mapper mapper(options_, 0, starts_);
  // Robot 1 before any keyframe of it: at its start pose (1.5, 3.0).
  EXPECT_TRUE(mapper.OnTeammateBody(0, 0.0, {1.8, 3.0}));
  EXPECT_FALSE(mapper.OnTeammateBody(0, 0.0, {2.1, 3.0}));
  // Robot 1's keyframes at 0 s (start) and 2 s (1 m further, heading +y).
  auto keyframe = [&](uint32_t seq, double stamp_s, const Pose2D& odom) {
    Keyframe kf;
    kf.robot_id = 1;
    kf.seq = seq;
    kf.stamp_s = stamp_s;
    kf.odom_pose = odom;
    kf.slam_pose = starts_[1] * odom;
    kf.sensor_offset = laser_;
    kf.scan = testing::SimulateScan(world_, kf.slam_pose, laser_);
    return kf;
  };
  ASSERT_EQ(mapper.AddTeamKeyframe(keyframe(0, 0.0, {})).outcome, KeyframeOutcome::kAdded);
  ASSERT_EQ(mapper.AddTeamKeyframe(keyframe(1, 2.0, {1.0, 0.0, 0.0})).outcome, KeyframeOutcome::kAdded);
  const Pose2D second = *mapper.KeyframePose(1, 1);
  ASSERT_THAT(second, IsNearPose(Pose2D{1.5, 4.0, M_PI / 2}, 0.05));
  // Between its keyframes: on the segment joining them.
  EXPECT_TRUE(mapper.OnTeammateBody(0, 1.0, {1.9, 3.5}));
  EXPECT_FALSE(mapper.OnTeammateBody(0, 1.0, {2.1, 3.5}));
  // After its newest keyframe: at most teammate_max_speed_mps x 1 s ahead of it, along its heading.
  EXPECT_TRUE(mapper.OnTeammateBody(0, 3.0, second * Eigen::Vector2d(0.75 + 0.4, 0.0)));
  EXPECT_FALSE(mapper.OnTeammateBody(0, 3.0, second * Eigen::Vector2d(0.75 + 0.5, 0.0)));
  EXPECT_FALSE(mapper.OnTeammateBody(0, 3.0, second * Eigen::Vector2d(0.0, 0.5)));
  EXPECT_FALSE(mapper.OnTeammateBody(0, 30.0, second * Eigen::Vector2d(1.5, 0.0)));  // at most 1 m
  // A robot's own body is not a teammate's; and the filter can be turned off.
  EXPECT_FALSE(mapper.OnTeammateBody(1, 1.0, {1.5, 3.5}));
  MapperOptions off = options_;
  off.teammate_body_radius_m = 0.0;
  EXPECT_FALSE(Mapper(off, 0, starts_).OnTeammateBody(0, 0.0, {1.5, 3.0}));
}

// Two robots over open ground: robot 0 drives 8 m along x at 0.5 m/s, passing robot 1, which
// creeps along ahead of it, 1 m to the side, at 0.05 m/s: robot 0 sees nothing but its teammate.
// Matching that body, which moved 0.1 m between robot 0's keyframes, pulls robot 0 back by as much
// at every keyframe; left out, nothing is matched and robot 0 keeps its odometry.
TEST_F(MapperTest, AMovingTeammateDoesNotPullTheMatch) {
  const testing::World open_ground;
  const std::vector<Pose2D> starts{{0.0, 0.0, 0.0}, {5.0, 1.0, 0.0}};
  const int n = static_cast<int>(starts.size());
  MapperOptions options = options_;
  options.match_point_spacing_m = 0.02;  // enough points on the teammate to match it
  auto drive = [&](const MapperOptions& options) {
    std::vector<std::unique_ptr<Mapper>> mappers;
    for (int i = 0; i < n; ++i) mappers.push_back(std::make_unique<Mapper>(options, i, starts));
    std::vector<std::vector<Pose2D>> truth(n), odom(n);
    std::mt19937_64 rng(7);
    for (int i = 0; i < n; ++i) {
      // Every 0.1 s: robot 0 at 0.5 m/s, robot 1 at 0.05 m/s.
      const double step_m = i == 0 ? 0.05 : 0.005;
      truth[i] = testing::Route({starts[i].translation(), starts[i].translation() + Eigen::Vector2d(160 * step_m, 0)},
                                step_m, 0.1);
      odom[i] = testing::NoisyOdometry(truth[i], 0.03, 0.05, &rng);
    }
    double worst = 0.0;
    for (size_t t = 0; t < truth[0].size(); ++t)
      for (int i = 0; i < n; ++i) {
        if (!mappers[i]->WantsScan(odom[i][t])) continue;
        testing::World seen = open_ground;
        for (int j = 0; j < n; ++j)
          if (j != i) testing::AddBody(&seen, truth[j][t]);
        std::string problem;
        const auto kf = mappers[i]->AddOwnScan(testing::SimulateScan(seen, truth[i][t], laser_, 0.01, &rng),
                                               0.1 * t, odom[i][t], laser_, &problem);
        if (!kf) continue;
        for (int j = 0; j < n; ++j)
          if (j != i) mappers[j]->AddTeamKeyframe(*kf);
        if (i == 0) worst = std::max(worst, std::abs(kf->slam_pose.x - truth[0][t].x));
      }
    return worst;
  };
  const double filtered = drive(options);
  EXPECT_LT(filtered, 0.1);
  MapperOptions matching_teammates = options;
  matching_teammates.teammate_body_radius_m = 0.0;
  EXPECT_GT(drive(matching_teammates), 3.0 * filtered) << "the scene does not bias a matcher that uses the teammate";
}

// A thin wall (0.1 m) between robot 0, driving along it, and robot 1, parked on the other side
// facing it: robot 1's keyframe holds the wall's far face, 0.1 m beyond the near face robot 0
// sees. Robot 0's odometry puts its next keyframe 6 cm towards the wall, nearer the far face than
// the near one: matched against both faces it lands on the far one, through the wall; matched
// only against surfaces that face its sensor, it stays on the near one.
TEST_F(MapperTest, AThinWallsFarFaceDoesNotPullTheMatchThroughTheWall) {
  testing::World wall;
  testing::AddBox(&wall, -20.0, 1.0, 20.0, 1.1);
  const std::vector<Pose2D> starts{{0.0, 0.4, 0.0}, {1.0, 1.7, -M_PI / 2}};
  auto second_keyframe = [&](const MapperOptions& options) {
    Mapper mapper(options, 0, starts);
    Keyframe parked;
    parked.robot_id = 1;
    parked.stamp_s = 2.0;
    parked.slam_pose = starts[1];
    parked.sensor_offset = laser_;
    parked.scan = testing::SimulateScan(wall, starts[1], laser_);
    EXPECT_EQ(mapper.AddTeamKeyframe(parked).outcome, KeyframeOutcome::kAdded);
    std::string problem;
    EXPECT_TRUE(mapper.AddOwnScan(testing::SimulateScan(wall, starts[0], laser_), 0.0, Pose2D{}, laser_, &problem));
    const Pose2D truth{1.0, 0.4, 0.0};
    const Pose2D odometry{1.0, 0.06, 0.0};  // 6 cm off towards the wall
    EXPECT_TRUE(mapper.AddOwnScan(testing::SimulateScan(wall, truth, laser_), 2.0, odometry, laser_, &problem));
    return *mapper.KeyframePose(0, 1);
  };
  EXPECT_THAT(second_keyframe(options_), IsNearPose(Pose2D{1.0, 0.4, 0.0}, 0.02));
  MapperOptions both_faces = options_;
  both_faces.match_seen_side_only = false;
  EXPECT_GT(second_keyframe(both_faces).y, 0.4 + 0.08) << "the scene does not pull a matcher that uses both faces";
}

}  // namespace
}  // namespace mapper
}  // namespace coop_explore
