#include "coop_explore/operator/local_map.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "test_helpers.h"

namespace coop_explore {
namespace op {
namespace {

using testing::ScanWalls;
using testing::Segment;

class LocalMapTest : public ::testing::Test {
 protected:
  LocalMapTest() : options_(testing::ShippedOptions().local_map), map_(options_) {}
  LocalMap::Cell At(double x, double y) const {
    const Eigen::Vector2i c = map_.geometry().worldToCell({x, y});
    return map_.cell(c.x(), c.y());
  }
  LocalMapOptions options_;
  LocalMap map_;
};

TEST_F(LocalMapTest, WindowGeometryFromOptions) {
  EXPECT_EQ(map_.geometry().width, 120);
  EXPECT_EQ(map_.geometry().height, 120);
  EXPECT_DOUBLE_EQ(map_.geometry().resolution_m, 0.05);
  EXPECT_NEAR(map_.geometry().origin.x(), -3.0, 1e-12);
}

TEST_F(LocalMapTest, ScanMarksReturnsAndClearsRays) {
  // A wall across x = 2.01 (not on a cell border), 6 m long: beams within atan(3 / 2.01) hit it.
  const std::vector<Segment> walls = {{{2.01, -3.0}, {2.01, 3.0}}};
  const ScanInsertResult r = map_.Insert(ScanWalls(Pose2D(), walls), Pose2D());
  const int expected_hits = 2 * static_cast<int>(std::atan2(3.0, 2.01) / (M_PI / 180.0)) + 1;
  EXPECT_EQ(r.hits, expected_hits);
  EXPECT_EQ(r.no_returns, 181 - expected_hits);
  EXPECT_EQ(r.invalid, 0);
  EXPECT_EQ(At(2.02, 0.0), LocalMap::kOccupiedCell);
  EXPECT_EQ(At(2.02, 1.0), LocalMap::kOccupiedCell);
  EXPECT_EQ(At(1.0, 0.0), LocalMap::kFreeCell);
  EXPECT_EQ(At(1.9, 0.5), LocalMap::kFreeCell);
  EXPECT_EQ(At(2.5, 0.0), LocalMap::kUnknownCell);  // behind the wall
  EXPECT_EQ(At(-1.0, 0.0), LocalMap::kUnknownCell);  // behind the sensor
  // Every occupied cell is on the wall.
  for (const Eigen::Vector2d& c : map_.OccupiedCentres()) EXPECT_DOUBLE_EQ(c.x(), 2.025);
}

TEST_F(LocalMapTest, MovedObstacleIsClearedOtherMemoryKept) {
  map_.Insert(ScanWalls(Pose2D(), {{{1.51, -0.3}, {1.51, 0.3}}}), Pose2D());
  ASSERT_EQ(At(1.52, 0.0), LocalMap::kOccupiedCell);
  map_.MarkOccupied({-1.0, 0.0});  // behind the sensor, never seen by it
  // The obstacle has gone: the next scan (walls far away) clears its cells.
  map_.Insert(ScanWalls(Pose2D(), {{{2.81, -3.0}, {2.81, 3.0}}}), Pose2D());
  EXPECT_EQ(At(1.52, 0.0), LocalMap::kFreeCell);
  EXPECT_EQ(At(-1.0, 0.0), LocalMap::kOccupiedCell);
}

TEST_F(LocalMapTest, NoReturnClearsTheRayUpToTheWindow) {
  map_.MarkOccupied({2.0, 0.06});  // the 2 deg beam passes 4 mm from its centre
  LaserScan2D scan = ScanWalls(Pose2D(), {});
  const ScanInsertResult r = map_.Insert(scan, Pose2D());
  EXPECT_EQ(r.no_returns, 181);
  EXPECT_EQ(At(2.0, 0.06), LocalMap::kFreeCell);
  EXPECT_EQ(At(2.9, 0.0), LocalMap::kFreeCell);
  EXPECT_TRUE(map_.OccupiedCentres().empty());
}

// An occupied cell that beams only graze stays: the cell line strays up to a cell off the beam,
// and a beam along a cell's edge says nothing of the rest of it (a door jamb's end cell freed by
// the last beam along the end face, just out of the laser's view: issue 4). The 0 deg beam runs
// along the lower edge of the cell at (2.0, 0.0) and is the only one whose line crosses it; the
// cell at (2.0, 0.06) is freed by a beam through its middle (NoReturnClearsTheRayUpToTheWindow).
TEST_F(LocalMapTest, BeamsGrazingAnOccupiedCellLeaveIt) {
  map_.MarkOccupied({2.0, 0.0});
  map_.MarkOccupied({2.0, -0.05});
  map_.Insert(ScanWalls(Pose2D(), {}), Pose2D());
  EXPECT_EQ(At(2.0, 0.0), LocalMap::kOccupiedCell);
  EXPECT_EQ(At(2.0, -0.05), LocalMap::kFreeCell);  // its neighbour, crossed by the -1 deg beam
}

// An occupied cell in front of a wall (a return short by the range noise) is freed by the next
// beams through its middle, though it lies next to their returns: walls do not grow by the noise.
// (A first version of the grazing rule above also kept occupied cells next to a scan's returns;
// in 9 hospital runs that made exploration take 22 % longer, with 44 % more escapes.)
TEST_F(LocalMapTest, AWallDoesNotGrowByTheRangeNoise) {
  map_.MarkOccupied({1.97, 0.125});  // the cell in front of the wall face, at y 0.10-0.15
  map_.Insert(ScanWalls(Pose2D(), {{{2.01, -1.0}, {2.01, 1.0}}}), Pose2D());
  EXPECT_EQ(At(2.02, 0.125), LocalMap::kOccupiedCell);  // the wall
  EXPECT_EQ(At(1.97, 0.125), LocalMap::kFreeCell);
}

TEST_F(LocalMapTest, InvalidBeamsAreCountedAndSkipped) {
  LaserScan2D scan = ScanWalls(Pose2D(), {{{1.01, -30.0}, {1.01, 30.0}}});
  scan.ranges[10] = std::numeric_limits<float>::quiet_NaN();
  scan.ranges[20] = -std::numeric_limits<float>::infinity();
  scan.ranges[30] = 0.001f;  // below range_min
  scan.ranges[40] = -2.0f;
  const ScanInsertResult r = map_.Insert(scan, Pose2D());
  EXPECT_EQ(r.invalid, 4);
  EXPECT_EQ(r.no_returns, 4);  // +-90 and +-89 deg pass the wall's ends
  EXPECT_EQ(r.hits, 181 - 4 - 4);
}

TEST_F(LocalMapTest, ReturnsOutsideTheWindowAreNotMarked) {
  map_.Insert(ScanWalls(Pose2D(), {{{5.0, -9.0}, {5.0, 9.0}}}), Pose2D());
  EXPECT_TRUE(map_.OccupiedCentres().empty());
  EXPECT_EQ(At(2.9, 0.0), LocalMap::kFreeCell);
}

TEST_F(LocalMapTest, FollowKeepsCellsAtTheirOdomPlace) {
  map_.MarkOccupied({1.0, 1.0});
  map_.MarkOccupied({-2.9, 0.0});
  map_.Follow({0.2, 0.2});  // within the re-centring distance: nothing moves
  EXPECT_NEAR(map_.geometry().origin.x(), -3.0, 1e-12);
  map_.Follow({0.53, -0.02});
  EXPECT_NEAR(map_.geometry().origin.x(), -2.45, 1e-9);  // 0.55 - 3 (snapped to the resolution)
  EXPECT_NEAR(map_.geometry().origin.y(), -3.0, 1e-9);
  EXPECT_EQ(At(1.0, 1.0), LocalMap::kOccupiedCell);
  ASSERT_EQ(map_.OccupiedCentres().size(), 1u);  // (-2.9, 0) left the window
  EXPECT_NEAR(map_.OccupiedCentres()[0].x(), 1.025, 1e-9);
  // A scan in the moved window lands where it should.
  const Pose2D sensor{0.53, -0.02, 0.0};
  map_.Insert(ScanWalls(sensor, {{{3.01, -3.0}, {3.01, 3.0}}}), sensor);
  EXPECT_EQ(At(3.02, 0.0), LocalMap::kOccupiedCell);
}

TEST_F(LocalMapTest, RotatedSensorPose) {
  const Pose2D sensor{0.0, 0.0, 0.5 * M_PI};  // looking along +y
  map_.Insert(ScanWalls(sensor, {{{-3.0, 1.51}, {3.0, 1.51}}}), sensor);
  EXPECT_EQ(At(0.0, 1.52), LocalMap::kOccupiedCell);
  EXPECT_EQ(At(0.0, 0.7), LocalMap::kFreeCell);
  EXPECT_EQ(At(1.0, -0.5), LocalMap::kUnknownCell);  // behind the sensor
}

// The reference: every valid beam walks its own line from the sensor's cell (the iterator clips
// it to the window), freeing each cell before its end cell; returns inside the window are
// marked afterwards. Insert skips beams whose clipped line repeats the previous beam's.
std::vector<uint8_t> ReferenceInsert(const LaserScan2D& scan, const Pose2D& sensor, const GridGeometry& g) {
  std::vector<uint8_t> cells(static_cast<size_t>(g.size()), LocalMap::kUnknownCell);
  cv::Mat image(g.height, g.width, CV_8UC1, cells.data());
  const auto cell_of = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::floor((p.x() - g.origin.x()) / g.resolution_m)),
                     static_cast<int>(std::floor((p.y() - g.origin.y()) / g.resolution_m)));
  };
  const cv::Point origin = cell_of(sensor.translation());
  std::vector<cv::Point> hits;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    const bool no_return = r >= scan.range_max_m;
    const double a = sensor.theta + scan.angle_min_rad + i * scan.angle_increment_rad;
    const double length = no_return ? scan.range_max_m : r;
    const cv::Point end = cell_of(sensor.translation() + length * Eigen::Vector2d(std::cos(a), std::sin(a)));
    const bool mark = !no_return && g.contains(end.x, end.y);
    if (mark) hits.push_back(end);
    cv::LineIterator it(image, origin, end, 8);
    for (int k = 0; k < it.count; ++k, ++it) {
      if (mark && it.pos() == end) break;
      **it = LocalMap::kFreeCell;
    }
  }
  for (const cv::Point& h : hits) image.at<uint8_t>(h.y, h.x) = LocalMap::kOccupiedCell;
  return cells;
}

TEST_F(LocalMapTest, InsertFreesAndMarksWhatEveryBeamAloneWould) {
  // Random rooms of walls at 0.3 to 8 m, 721 beams (neighbours often end in one cell), some
  // beams without a return: the map after one scan is the reference's, cell by cell.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-8.0, 8.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    LocalMap map(options_);
    const Pose2D sensor{0.3 * unit(rng) - 0.15, 0.3 * unit(rng) - 0.15, 2.0 * M_PI * unit(rng) - M_PI};
    std::vector<Segment> walls;
    for (int w = 0; w < 12; ++w) {
      const Eigen::Vector2d a(coordinate(rng), coordinate(rng));
      const Eigen::Vector2d dir = Eigen::Vector2d(unit(rng) - 0.5, unit(rng) - 0.5).normalized();
      walls.push_back({a, a + (0.5 + 4.0 * unit(rng)) * dir});
    }
    walls.push_back({{0.3 + 0.5 * unit(rng), -0.4}, {0.5 + 0.5 * unit(rng), 0.4}});  // one close wall
    const LaserScan2D scan = ScanWalls(sensor, walls, 721, M_PI, trial % 2 == 0 ? 30.0 : 5.0);
    map.Insert(scan, sensor);
    const std::vector<uint8_t> expected = ReferenceInsert(scan, sensor, map.geometry());
    int differing = 0;
    for (int cy = 0; cy < map.geometry().height; ++cy)
      for (int cx = 0; cx < map.geometry().width; ++cx)
        if (map.cell(cx, cy) != expected[static_cast<size_t>(map.geometry().index(cx, cy))]) ++differing;
    EXPECT_EQ(differing, 0) << "trial " << trial;
  }
}

TEST(LocalMapOptionsTest, ValidateListsEveryProblem) {
  LocalMapOptions o;
  EXPECT_TRUE(o.Validate().empty());
  o.size_m = -1.0;
  o.resolution_m = 0.0;
  o.recenter_distance_m = -1.0;
  EXPECT_EQ(o.Validate().size(), 3u);
}

// A static wall seen from a moving sensor with range noise never counts as moving; a box that
// drives towards the sensor does, and stops counting moving_hold_scans after it stopped.
TEST_F(LocalMapTest, FlagsObstaclesThatMoveOutOfFreeSpace) {
  ASSERT_GT(options_.moving_hold_scans, 0);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  const std::vector<Segment> walls = {{{-3.0, 1.2}, {3.0, 1.2}}, {{-3.0, -1.2}, {3.0, -1.2}}};
  for (int k = 0; k < 30; ++k) {
    const Pose2D sensor{0.02 * k, 0.0, 0.01 * (k % 5)};
    LaserScan2D scan = ScanWalls(sensor, walls, 361);
    for (float& r : scan.ranges)
      if (std::isfinite(r)) r += static_cast<float>(noise(rng));
    map_.Follow(sensor.translation());
    map_.Insert(scan, sensor);
    ASSERT_TRUE(map_.MovingCentres().empty()) << "scan " << k;
  }
  // A 0.5 m box face approaching from x = 2.5 at 0.06 m per scan (0.6 m/s at 10 Hz).
  const Pose2D sensor{0.6, 0.0, 0.0};
  const auto box_at = [&](double x) {
    std::vector<Segment> world = walls;
    world.push_back({{x, -0.25}, {x, 0.25}});
    return world;
  };
  double x = 2.5;
  int face_hits = 0, face_moving = 0;
  for (int k = 0; k < 12; ++k, x -= 0.06) {
    map_.Insert(ScanWalls(sensor, box_at(x), 361), sensor);
    if (k < 2) continue;
    // Each new front appeared, though the one before lies a cell behind it: that one is hidden
    // now, so it is no static surface seen one cell off.
    for (const LocalMap::Hit& hit : map_.LatestHits())
      if (hit.centre.x() < 2.55 && std::abs(hit.centre.y()) < 0.3) {
        ++face_hits;
        face_moving += hit.moving || hit.appeared ? 1 : 0;
      }
  }
  EXPECT_GT(face_hits, 0);
  EXPECT_GE(face_moving, 0.9 * face_hits);
  const std::vector<Eigen::Vector2d> moving = map_.MovingCentres();
  ASSERT_FALSE(moving.empty());
  for (const Eigen::Vector2d& c : moving) {
    // The box face, where it is and where it was (in its own shadow), not the walls.
    EXPECT_GT(c.x(), x);
    EXPECT_LT(c.x(), 2.55);
    EXPECT_LT(std::abs(c.y()), 0.3);
  }
  for (int k = 0; k <= options_.moving_hold_scans; ++k) map_.Insert(ScanWalls(sensor, box_at(x), 361), sensor);
  EXPECT_TRUE(map_.MovingCentres().empty());
  EXPECT_FALSE(map_.OccupiedCentres().empty());
}

}  // namespace
}  // namespace op
}  // namespace coop_explore
