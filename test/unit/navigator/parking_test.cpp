#include "coop_explore/navigator/parking.h"

#include <gtest/gtest.h>

#include "coop_explore/navigator/costmap_builder.h"
#include "coop_explore/navigator/navigation.h"
#include "coop_explore/navigator/planner.h"
#include "test_helpers.h"

namespace coop_explore {
namespace {

using testing::ClearanceTo;
using testing::FillBox;
using testing::Room;
using testing::Unicycle;

// A 14 x 8 m floor: a 2.1 m corridor along y = 0 .. 2.1 (the hospital's), a wall above it with a
// 0.95 m door at x = 10 .. 10.95, and a hall above the wall.
OccupancyGrid CorridorAndHall() {
  OccupancyGrid grid = Room(14.0, 8.0, 0.05);
  FillBox(&grid, 0.0, 2.1, 14.0, 2.2, kOccupied);
  FillBox(&grid, 10.0, 2.05, 10.95, 2.25, kFree);
  return grid;
}

class ParkingTest : public ::testing::Test {
 protected:
  std::optional<Eigen::Vector2d> Find(const Eigen::Vector2d& position,
                                      const std::vector<Eigen::Vector2d>& teammates = {}) const {
    return FindParkingPlace(costmap_, planner_.carvedPenalty(costmap_, position, {}), position, teammates,
                            kArrivalToleranceM, options_);
  }

  static constexpr double kArrivalToleranceM = 0.3;
  // The least clearance of a place FindParkingPlace picks.
  double wanted() const { return options_.clearance_m + kArrivalToleranceM + 0.05 - 1e-6; }

  OccupancyGrid grid_ = CorridorAndHall();
  Costmap costmap_ = BuildCostmap(grid_, CostmapOptions{});
  Planner planner_{PlannerOptions{}};
  ParkingOptions options_;
};

TEST_F(ParkingTest, ARobotInACorridorParksInTheHallThroughTheDoor) {
  const std::optional<Eigen::Vector2d> place = Find({3.0, 1.05});
  ASSERT_TRUE(place.has_value());
  EXPECT_GT(place->y(), 2.2);  // not in the corridor: its middle is 1.0 m from the walls
  EXPECT_GE(ClearanceTo(grid_, *place), wanted());
  // The nearest such place: just through the door, not anywhere in the hall.
  EXPECT_LT((*place - Eigen::Vector2d(10.475, 2.15)).norm(), wanted() + 0.3);
}

TEST_F(ParkingTest, ARobotInADoorParksNextToIt) {
  const std::optional<Eigen::Vector2d> place = Find({10.475, 2.15});
  ASSERT_TRUE(place.has_value());
  EXPECT_GT(place->y(), 2.2);
  EXPECT_LT((*place - Eigen::Vector2d(10.475, 2.15)).norm(), wanted() + 0.3);
}

TEST_F(ParkingTest, ARobotInTheOpenStaysWhereItIs) {
  EXPECT_FALSE(Find({5.0, 5.0}).has_value());
}

TEST_F(ParkingTest, ARobotNextToATeammateMovesAwayFromIt) {
  const Eigen::Vector2d teammate(5.5, 5.0);
  const std::optional<Eigen::Vector2d> place = Find({5.0, 5.0}, {teammate});
  ASSERT_TRUE(place.has_value());
  EXPECT_GE((*place - teammate).norm(), wanted());
  EXPECT_GE(ClearanceTo(grid_, *place), wanted());
}

TEST_F(ParkingTest, NoPlaceWithinReachOrParkingOffKeepsTheRobotWhereItIs) {
  options_.search_m = 3.0;  // the door is 7 m along the corridor
  EXPECT_FALSE(Find({3.0, 1.05}).has_value());
  options_.search_m = 20.0;
  options_.clearance_m = 0.0;
  EXPECT_FALSE(Find({3.0, 1.05}).has_value());
}

TEST_F(ParkingTest, TheNavigationDrivesAFinishedRobotOutOfTheCorridorAndStays) {
  NavigationOptions options;
  Navigation nav(options);
  Unicycle robot;
  robot.pose = {8.0, 1.05, 0.0};
  ASSERT_TRUE(nav.park(costmap_, robot.pose, {}, {}, 0.0));
  NavigationStep step;
  double now = 0.0;
  for (; now < 120.0; now += 0.1) {
    step = nav.update(now, robot.pose, costmap_, false, {});
    if (step.status == NavigationStatus::kSucceeded || step.status == NavigationStatus::kAborted) break;
    robot.step(step.command, 0.1);
  }
  ASSERT_EQ(step.status, NavigationStatus::kSucceeded) << step.reason;
  // Where it stopped (within the goal tolerance of the place) it is out of the way: no second
  // drive.
  EXPECT_GE(ClearanceTo(grid_, robot.pose.translation()), options.parking.clearance_m);
  EXPECT_FALSE(nav.park(costmap_, robot.pose, {}, {}, now));
}

TEST(ParkingOptions, ValidateNamesEachBadValue) {
  ParkingOptions options;
  EXPECT_TRUE(options.Validate().empty());
  options.clearance_m = -1.0;
  options.search_m = 0.0;
  EXPECT_EQ(options.Validate().size(), 2u);
  NavigationOptions navigation;
  navigation.parking.search_m = std::nan("");
  EXPECT_EQ(navigation.Validate().size(), 1u);
}

}  // namespace
}  // namespace coop_explore
