#include "coop_explore/operator/operator.h"

#include <array>
#include <cmath>
#include <memory>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coop_explore/common/unicycle.h"
#include "coop_explore/operator/footprint.h"
#include "test_helpers.h"

namespace coop_explore {
namespace op {
namespace {

using testing::ScanWalls;
using testing::Segment;
using testing::TouchesMap;

// A differential-drive base like the simulator's: the velocity approaches the command within the
// acceleration limits, the pose integrates it in 10 ms steps.
struct Base {
  Pose2D pose;
  VelocityCommand velocity;
  void Advance(const VelocityCommand& command, double dt_s, const OperatorOptions& o) {
    const double step = 0.01;
    for (double t = 0.0; t < dt_s - 1e-9; t += step) {
      const auto approach = [](double v, double target, double dv) {
        return target > v ? std::min(target, v + dv) : std::max(target, v - dv);
      };
      velocity.linear_mps =
          approach(velocity.linear_mps, command.linear_mps, o.max_linear_acceleration_mps2 * step);
      velocity.angular_rps =
          approach(velocity.angular_rps, command.angular_rps, o.max_angular_acceleration_rps2 * step);
      pose = IntegrateUnicycle(pose, velocity.linear_mps, velocity.angular_rps, step);
    }
  }
};

class OperatorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { tables_ = BuildOperatorTables(testing::ShippedOptions()); }
  static void TearDownTestSuite() { tables_ = {}; }
  void SetUp() override {
    options_ = testing::ShippedOptions();
    op_ = std::make_unique<Operator>(options_, tables_);
  }
  // Runs `steps` control periods: scan (if walls are given), step, drive. Returns the decisions.
  std::vector<OperatorDecision> Drive(const DesiredMotion& desired, int steps,
                                      const std::vector<Segment>* walls = nullptr) {
    std::vector<OperatorDecision> out;
    for (int i = 0; i < steps; ++i) {
      if (walls != nullptr) {
        const Pose2D sensor = base_.pose * Pose2D{0.16, 0.0, 0.0};
        op_->AddScan(ScanWalls(sensor, *walls, 361), sensor, base_.pose.translation(), now_);
      }
      out.push_back(op_->Step(base_.pose, desired, now_, 0.0));
      base_.Advance(out.back().command, options_.control_period_s, options_);
      now_ += options_.control_period_s;
    }
    return out;
  }
  static OperatorTables tables_;
  OperatorOptions options_;
  std::unique_ptr<Operator> op_;
  Base base_;
  double now_ = 100.0;
};

OperatorTables OperatorTest::tables_;

TEST(SharedOperatorTables, OneCopyPerDistinctTable) {
  OperatorOptions options = testing::ShippedOptions();
  const OperatorTables a = SharedOperatorTables(options), b = SharedOperatorTables(options);
  EXPECT_EQ(a.keep, b.keep);
  EXPECT_EQ(a.select, b.select);
  EXPECT_NE(a.keep, a.select);
  options.safety_margin_m += 0.01;  // other growths: other tables
  const OperatorTables c = SharedOperatorTables(options);
  EXPECT_NE(c.keep, a.keep);
  EXPECT_NE(c.select, a.select);
  EXPECT_NEAR(c.keep->growth_m(), a.keep->growth_m() + 0.01, 1e-12);
  EXPECT_EQ(a.keep->entryCount(), BuildOperatorTables(testing::ShippedOptions()).keep->entryCount());
}

TEST_F(OperatorTest, PicksStraightWhenFreeAndRespectsTheLimits) {
  const auto decisions = Drive({1.0, 0.0, false}, 40);
  double last_v = 0.0;
  for (const OperatorDecision& d : decisions) {
    EXPECT_EQ(d.command.angular_rps, 0.0);
    EXPECT_LE(d.command.linear_mps - last_v, 0.3 * 0.1 + 1e-9);  // acceleration limit
    EXPECT_GE(d.command.linear_mps, last_v - 1e-12);             // never slows in free space
    EXPECT_LE(d.command.linear_mps, 0.75 + 1e-12);
    EXPECT_FALSE(d.stuck);
    last_v = d.command.linear_mps;
  }
  EXPECT_NEAR(decisions.back().command.linear_mps, 0.75, 1e-9);
  EXPECT_EQ(decisions.back().arc, 0);
  EXPECT_NEAR(base_.pose.y, 0.0, 1e-9);
}

TEST_F(OperatorTest, FollowsTheRequestedTurnWhenFree) {
  const auto decisions = Drive({0.4, -0.4, false}, 30);
  const OperatorDecision& d = decisions.back();
  EXPECT_NEAR(d.command.linear_mps, 0.4 * 0.75, 0.02);
  EXPECT_NEAR(d.command.angular_rps, -0.4 * 0.5 * M_PI, 0.05);
}

TEST_F(OperatorTest, TurnsAwayFromAWallAhead) {
  // Wall ahead on the left half of the path, 1.4 m away; the request is straight on.
  const std::vector<Segment> left_wall = {{{1.4, -0.05}, {1.4, 2.0}}};
  const auto left = Drive({1.0, 0.0, false}, 25, &left_wall);
  double min_turn = 0.0;
  for (const auto& d : left) min_turn = std::min(min_turn, d.command.angular_rps);
  EXPECT_LT(min_turn, -0.1);  // turned right
  EXPECT_FALSE(TouchesMap(options_.arcs.footprint, base_.pose, op_->localMap(), 0.0));
  EXPECT_LT(base_.pose.y, -0.1);

  SetUp();
  base_ = Base();
  const std::vector<Segment> right_wall = {{{1.4, 0.05}, {1.4, -2.0}}};
  const auto right = Drive({1.0, 0.0, false}, 25, &right_wall);
  double max_turn = 0.0;
  for (const auto& d : right) max_turn = std::max(max_turn, d.command.angular_rps);
  EXPECT_GT(max_turn, 0.1);  // turned left
  EXPECT_GT(base_.pose.y, 0.1);
}

TEST_F(OperatorTest, StopModeStopsBeforeTheWallWithoutTurning) {
  const std::vector<Segment> wall = {{{2.5, -3.0}, {2.5, 3.0}}};
  const auto decisions = Drive({1.0, 0.0, true}, 120, &wall);
  for (const auto& d : decisions) EXPECT_EQ(d.command.angular_rps, 0.0);
  EXPECT_EQ(decisions.back().command.linear_mps, 0.0);
  EXPECT_EQ(base_.velocity.linear_mps, 0.0);
  const double gap = 2.5 - (base_.pose.x + 0.313);
  EXPECT_GT(gap, options_.safety_margin_m);
  EXPECT_LT(gap, 0.3);  // it got close, it did not give up early
  EXPECT_FALSE(decisions.back().stuck);  // stop mode never escapes
}

TEST_F(OperatorTest, AvoidModeNeverTouchesAWallAhead) {
  // A wall across the whole way: in avoid mode it may turn, but it never touches it.
  const std::vector<Segment> wall = {{{2.0, -3.0}, {2.0, 3.0}}};
  for (const auto& d : Drive({1.0, 0.0, false}, 150, &wall)) {
    (void)d;
    ASSERT_FALSE(TouchesMap(options_.arcs.footprint, base_.pose, op_->localMap(), 0.0));
  }
  EXPECT_LT(base_.pose.x + 0.313, 2.0);
}

TEST_F(OperatorTest, SlowsDownNearObstacles) {
  // A corridor 0.92 m wide: the wall cells' centres are 0.475 m off the axis, their clearance
  // (minus the cell half-diagonal) 0.187 m, below slow_clearance_m.
  const std::vector<Segment> corridor = {{{-3.0, 0.46}, {30.0, 0.46}}, {{-3.0, -0.46}, {30.0, -0.46}}};
  const auto decisions = Drive({1.0, 0.0, false}, 60, &corridor);
  const double v = decisions.back().command.linear_mps;
  const double clearance = 0.475 - 0.2525 - 0.025 * std::sqrt(2.0);
  const double expected = 0.75 * clearance / options_.slow_clearance_m;
  ASSERT_GT(expected, 0.75 * options_.min_slow_fraction);
  EXPECT_LT(v, 0.75 * 0.5);
  EXPECT_NEAR(v, expected, 0.01);
  EXPECT_GT(base_.pose.x, 1.0);  // but it drives through
}

TEST_F(OperatorTest, BrakesWhenTheRequestStops) {
  Drive({1.0, 0.0, false}, 30);
  ASSERT_GT(base_.velocity.linear_mps, 0.5);
  const auto decisions = Drive({0.0, 0.0, false}, 40);
  double last = decisions.front().command.linear_mps + 0.03;
  for (const auto& d : decisions) {
    EXPECT_GE(d.command.linear_mps, last - 0.03 - 1e-9);  // within the deceleration limit
    last = d.command.linear_mps;
  }
  EXPECT_EQ(decisions.back().command.linear_mps, 0.0);
  EXPECT_EQ(decisions.back().command.angular_rps, 0.0);
}

TEST_F(OperatorTest, BlindBrakeFollowsTheCurrentArc) {
  Drive({0.6, 0.3, false}, 30);
  const VelocityCommand before = op_->lastCommand();
  ASSERT_GT(before.linear_mps, 0.3);
  OperatorDecision d = op_->Brake(now_);
  EXPECT_TRUE(d.braking);
  EXPECT_LT(d.command.linear_mps, before.linear_mps);
  EXPECT_NEAR(d.command.angular_rps / d.command.linear_mps, before.angular_rps / before.linear_mps, 1e-9);
  for (int i = 0; i < 40; ++i) d = op_->Brake(now_ += 0.1);
  EXPECT_EQ(d.command.linear_mps, 0.0);
  EXPECT_EQ(d.command.angular_rps, 0.0);
}

TEST_F(OperatorTest, BoxedInIsStuckThenEscapesBackwards) {
  // A dead end: walls left, right and ahead, open behind. The request keeps pushing ahead.
  const std::vector<Segment> dead_end = {
      {{-1.0, 0.40}, {0.55, 0.40}}, {{-1.0, -0.40}, {0.55, -0.40}}, {{0.55, -0.40}, {0.55, 0.40}}};
  // The laser does not see behind the robot: seed the map with the walls alongside and the way
  // in (it came in driving forwards, so it saw that ground).
  for (double x = -1.0; x <= 0.55; x += 0.02) {
    op_->mutableLocalMap()->MarkOccupied({x, 0.40});
    op_->mutableLocalMap()->MarkOccupied({x, -0.40});
    for (double y = -0.38; y <= 0.38; y += 0.02) op_->mutableLocalMap()->MarkFreeIfUnknown({x, y});
  }
  bool was_stuck = false, escaped = false;
  double min_x = 0.0;
  for (const auto& d : Drive({1.0, 0.0, false}, 80, &dead_end)) {
    ASSERT_FALSE(TouchesMap(options_.arcs.footprint, base_.pose, op_->localMap(), 0.0));
    was_stuck |= d.stuck;
    escaped |= d.escaping && d.command.linear_mps < 0.0;
    min_x = std::min(min_x, base_.pose.x);
  }
  EXPECT_TRUE(was_stuck);
  EXPECT_TRUE(escaped);
  EXPECT_LT(min_x, -0.1);  // it backed off
}

// The same dead end, but the robot never saw the ground behind it (it started there): with
// escape_over_seen_ground_only the escape does not back off onto it (a wall may stand there, as in the start corner of the exploration
// world). A backward request of the navigator is still followed.
TEST_F(OperatorTest, TheEscapeDoesNotBackOntoUnseenGround) {
  const std::vector<Segment> dead_end = {
      {{-1.0, 0.40}, {0.55, 0.40}}, {{-1.0, -0.40}, {0.55, -0.40}}, {{0.55, -0.40}, {0.55, 0.40}}};
  const auto seen_only = [&] {
    options_.escape_over_seen_ground_only = true;
    op_ = std::make_unique<Operator>(options_, tables_);
  };
  seen_only();
  bool escaped = false;
  double min_linear = 0.0;
  for (const auto& d : Drive({1.0, 0.0, false}, 80, &dead_end)) {
    escaped |= d.escaping;
    if (d.escaping) min_linear = std::min(min_linear, d.command.linear_mps);
  }
  EXPECT_TRUE(escaped);
  EXPECT_GE(min_linear, 0.0);
  EXPECT_GT(base_.pose.x, -0.02);
  SetUp();
  seen_only();
  base_ = Base{};
  double min_requested = 0.0;
  for (const auto& d : Drive({-1.0, 0.0, false}, 20, &dead_end)) min_requested = std::min(min_requested, d.command.linear_mps);
  EXPECT_LT(min_requested, -0.1);
}

// reverse_over_seen_ground_only: the navigator's backward requests keep off unseen ground too
// (a door jamb behind a robot that turned there), while ground it drove over stays open.
TEST_F(OperatorTest, WithReverseOverSeenGroundOnlyNoRequestBacksOntoUnseenGround) {
  const std::vector<Segment> corridor = {{{-3.0, 0.60}, {4.0, 0.60}}, {{-3.0, -0.60}, {4.0, -0.60}}};
  options_.reverse_over_seen_ground_only = true;
  op_ = std::make_unique<Operator>(options_, tables_);
  double min_linear = 0.0;
  for (const auto& d : Drive({-1.0, 0.0, false}, 30, &corridor)) min_linear = std::min(min_linear, d.command.linear_mps);
  EXPECT_GE(min_linear, 0.0);  // nothing behind it was ever seen
  EXPECT_GT(base_.pose.x, -0.02);
  // Driven 1.3 m ahead, the ground behind is ground it saw: backing off over it is allowed.
  for (int i = 0; i < 150 && base_.pose.x < 1.3; ++i) Drive({1.0, 0.0, false}, 1, &corridor);
  ASSERT_GE(base_.pose.x, 1.3);
  const double before = base_.pose.x;
  for (const auto& d : Drive({-1.0, 0.0, false}, 30, &corridor)) min_linear = std::min(min_linear, d.command.linear_mps);
  EXPECT_LT(min_linear, -0.1);
  EXPECT_LT(base_.pose.x, before - 0.2);
  // Off (the default), the backward request is followed at once.
  SetUp();
  base_ = Base{};
  min_linear = 0.0;
  for (const auto& d : Drive({-1.0, 0.0, false}, 30, &corridor)) min_linear = std::min(min_linear, d.command.linear_mps);
  EXPECT_LT(min_linear, -0.1);
}

TEST_F(OperatorTest, StuckClearsWhenTheRequestStops) {
  const std::vector<Segment> box = {{{0.5, -1.0}, {0.5, 1.0}}};
  bool stuck = false;
  for (const auto& d : Drive({1.0, 0.0, true}, 50, &box)) stuck |= d.stuck;
  EXPECT_FALSE(stuck);  // stop mode: standing at the wall is what was asked for
}

// A post straight ahead, the request straight on: the mirror-symmetric choice goes right (the
// rule that lets two robots meeting head-on pass each other).
TEST_F(OperatorTest, DodgesAnObstacleStraightAheadToTheRight) {
  const std::vector<Segment> post = {{{2.0, -0.1}, {2.0, 0.1}}, {{2.0, 0.1}, {2.2, 0.1}}, {{2.0, -0.1}, {2.2, -0.1}}};
  double min_turn = 0.0, max_turn = 0.0;
  for (const auto& d : Drive({1.0, 0.0, false}, 40, &post)) {
    ASSERT_FALSE(TouchesMap(options_.arcs.footprint, base_.pose, op_->localMap(), 0.0));
    min_turn = std::min(min_turn, d.command.angular_rps);
    max_turn = std::max(max_turn, d.command.angular_rps);
  }
  EXPECT_LT(min_turn, -0.1);
  EXPECT_LT(base_.pose.y, -0.2);  // passed on the right
}

// The three sides of a robot-sized box (0.6 x 0.5 m) a laser on the x axis sees, its face at x.
std::vector<Segment> RobotBoxFacing(double x) {
  return {{{x, -0.25}, {x, 0.25}}, {{x, 0.25}, {x + 0.6, 0.25}}, {{x, -0.25}, {x + 0.6, -0.25}}};
}

// A robot-sized box that drove up to 0.9 m ahead: its cells are moving, so the operator counts
// the extra margin from them (clearance, speed); the same box standing there all along is static.
TEST_F(OperatorTest, KeepsMoreDistanceToMovingObstacles) {
  const Pose2D sensor = base_.pose * Pose2D{0.16, 0.0, 0.0};
  const double face = 0.313 + 0.9;
  const auto decide = [&](bool moving) {
    SetUp();
    for (int k = 0; k < 15; ++k) {
      const double x = moving ? std::max(face, face + 1.0 - 0.1 * k) : face;
      op_->AddScan(ScanWalls(sensor, RobotBoxFacing(x), 361), sensor, base_.pose.translation(), now_ + 0.1 * k);
    }
    return op_->Step(base_.pose, {1.0, 0.0, true}, now_, 0.0);
  };
  const OperatorDecision still = decide(false), moving = decide(true);
  ASSERT_FALSE(op_->localMap().MovingCentres().empty());
  EXPECT_NEAR(still.clearance_m, 0.9 - 0.025 * std::sqrt(2.0), 0.03);
  EXPECT_NEAR(moving.clearance_m, still.clearance_m - options_.moving_obstacle_margin_m, 0.03);
  EXPECT_LT(moving.free_time_s, still.free_time_s);
}

// A robot-sized box crossing 1.2 m ahead from the left at 0.75 m/s, still 0.4 m clear of the
// straight path: extrapolated along its velocity it blocks the straight arc (stop mode, robot at
// rest); without the extrapolation (prediction 0) the arc is free over its whole horizon. (Slower
// than a cell per scan, the local map would not flag the box's cells moving.)
TEST_F(OperatorTest, BlocksWhereAMovingObstacleIsGoing) {
  const auto box = [](double x, double y) {
    return std::vector<Segment>{{{x, y - 0.25}, {x, y + 0.25}}, {{x, y + 0.25}, {x + 0.5, y + 0.25}},
                                {{x, y - 0.25}, {x + 0.5, y - 0.25}}, {{x + 0.5, y - 0.25}, {x + 0.5, y + 0.25}}};
  };
  const Pose2D sensor = base_.pose * Pose2D{0.16, 0.0, 0.0};
  const auto decide = [&](double prediction_s) {
    options_ = testing::ShippedOptions();
    options_.moving_obstacle_prediction_s = prediction_s;
    op_ = std::make_unique<Operator>(options_, tables_);
    for (int k = 0; k < 8; ++k)
      op_->AddScan(ScanWalls(sensor, box(1.2, 1.6 - 0.075 * k), 361), sensor, base_.pose.translation(),
                   now_ + 0.1 * k);
    return op_->Step(base_.pose, {1.0, 0.0, true}, now_ + 0.8, 0.0);
  };
  const OperatorDecision predicted = decide(1.0), static_only = decide(0.0);
  ASSERT_EQ(op_->movingObstacles().size(), 1u);
  EXPECT_TRUE(op_->movingObstacles()[0].has_velocity);
  EXPECT_NEAR(op_->movingObstacles()[0].velocity.y(), -0.75, 0.15);
  const Arc& straight = op_->arcTable().arcs()[static_cast<size_t>(op_->arcTable().NearestArc(1.0, 0.0))];
  EXPECT_NEAR(static_only.free_time_s, straight.horizon_s, 1e-6);
  EXPECT_LT(predicted.free_time_s, 0.5 * straight.horizon_s);
  EXPECT_LT(predicted.command.linear_mps, static_only.command.linear_mps + 1e-12);
}

// A robot-sized box coming straight at the robot (at rest, stop mode) from 2.2 m ahead at 0.75 m/s,
// seen moving in two scans: its track is too young for a velocity. Assumed to come on at
// moving_obstacle_assumed_speed_mps, it blocks the straight arc earlier than the box as the laser
// last saw it (0: the assumption off).
TEST_F(OperatorTest, ExtrapolatesAMovingObstacleAheadBeforeItsVelocityIsKnown) {
  const Pose2D sensor = base_.pose * Pose2D{0.16, 0.0, 0.0};
  const auto decide = [&](double assumed_speed_mps) {
    options_ = testing::ShippedOptions();
    options_.moving_obstacle_assumed_speed_mps = assumed_speed_mps;
    op_ = std::make_unique<Operator>(options_, tables_);
    for (int k = 0; k < 3; ++k)
      op_->AddScan(ScanWalls(sensor, RobotBoxFacing(0.313 + 2.2 - 0.075 * k), 361), sensor, base_.pose.translation(),
                   now_ + 0.1 * k);
    return op_->Step(base_.pose, {1.0, 0.0, true}, now_ + 0.2, 0.0);
  };
  const OperatorDecision seen = decide(0.0);
  const OperatorDecision assumed = decide(0.75);
  ASSERT_EQ(op_->movingObstacles().size(), 1u);
  EXPECT_FALSE(op_->movingObstacles()[0].has_velocity);
  // Extrapolated over moving_obstacle_prediction_s (1 s) at 0.75 m/s: 0.75 m closer, less the
  // moving obstacle margin that the box's own cells have (the extrapolated ones have none), on
  // the straight arc at 0.75 m/s.
  const double expected_s = (0.75 * options_.moving_obstacle_prediction_s - options_.moving_obstacle_margin_m) / 0.75;
  EXPECT_NEAR(seen.free_time_s - assumed.free_time_s, expected_s, 0.1);
  EXPECT_GT(expected_s, 0.5);
}

// Whether the footprints of two robots overlap (the simulator's contact), checked on a dense
// sampling of one outline against the other rectangle.
bool FootprintsTouch(const Footprint& fp, const Pose2D& a, const Pose2D& b) {
  const std::array<Eigen::Vector2d, 4> corners = FootprintCorners(fp, b);
  for (size_t k = 0; k < 4; ++k)
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector2d p = corners[k] + (corners[(k + 1) % 4] - corners[k]) * (i / 50.0);
      if (DistanceToFootprint(fp, a, p) <= 0.0) return true;
    }
  return false;
}

// A teammate right behind the robot, where the 180 deg laser does not look, known only from its
// state; the request is to turn in place, whose corners would swing into it. With the teammate
// the robot never touches it (and turns much less); without, it turns round (and would hit it).
TEST_F(OperatorTest, DoesNotTurnIntoATeammateBehindIt) {
  const std::vector<Segment> room = {{{3.0, -3.0}, {3.0, 3.0}}, {{-3.0, 2.9}, {3.0, 2.9}}, {{-3.0, -2.9}, {3.0, -2.9}}};
  const Pose2D teammate{-0.66, 0.05, 0.0};
  const auto turn = [&](bool known) {
    SetUp();
    base_ = Base{};
    double turned = 0.0;
    bool touched = false;
    for (int i = 0; i < 40; ++i) {
      TeammateBody body;
      body.pose = teammate;
      op_->SetTeammates(known ? std::vector<TeammateBody>{body} : std::vector<TeammateBody>{});
      const double before = base_.pose.theta;
      Drive({0.0, 1.0, false}, 1, &room);
      turned += std::abs(NormalizeAngle(base_.pose.theta - before));
      touched |= FootprintsTouch(options_.arcs.footprint, base_.pose, teammate);
    }
    return std::make_pair(turned, touched);
  };
  const auto [turned_known, touched_known] = turn(true);
  const auto [turned_blind, touched_blind] = turn(false);
  EXPECT_FALSE(touched_known);
  EXPECT_TRUE(touched_blind);  // the geometry is right: blind, the turn hits the teammate
  EXPECT_GT(turned_blind, 1.0);
  EXPECT_LT(turned_known, 0.5 * turned_blind);
}

// Standing in a slot that holds the rear half of the body (a door it drove into, its jambs 8 cm
// off the sides, a teammate or a wall right behind), asked to turn on the spot towards a path
// behind it: every turn swings a rear corner into a jamb, backing off is blocked, only straight
// ahead is free. The escape takes the freest arc, forward, out of the slot, and then the robot
// turns. With an escape that only backed off, it stood there for good (robot 1 of the hospital
// demo in a door from 34 s to the end at 900 s; the front robot of a queue, which could not turn
// with the next robot against its side, from 110 s to 900 s).
TEST_F(OperatorTest, TheEscapeDrivesForwardWhenBackingOffIsBlocked) {
  const std::vector<Segment> walls = {{{3.0, -3.0}, {3.0, 3.0}},        {{-0.05, 2.9}, {3.0, 2.9}},
                                      {{-0.05, -2.9}, {3.0, -2.9}},     {{-0.9, 0.33}, {-0.05, 0.33}},
                                      {{-0.9, -0.33}, {-0.05, -0.33}},  {{-0.43, -0.33}, {-0.43, 0.33}}};
  // The laser looks ahead: the jambs and the wall behind are in the map from earlier scans.
  for (const Segment& wall : walls)
    for (double t = 0.0; t <= 1.0; t += 0.01) {
      const Eigen::Vector2d p = wall.a + t * (wall.b - wall.a);
      if (p.x() < 0.0) op_->mutableLocalMap()->MarkOccupied(p);
    }
  for (double x = -0.36; x <= 2.9; x += 0.02)
    for (double y = -0.28; y <= 0.28; y += 0.02) op_->mutableLocalMap()->MarkFreeIfUnknown({x, y});
  double max_escape_linear = 0.0;
  for (int i = 0; i < 200; ++i) {
    const OperatorDecision d = Drive({0.0, 1.0, false}, 1, &walls).back();
    ASSERT_FALSE(TouchesMap(options_.arcs.footprint, base_.pose, op_->localMap(), 0.0))
        << "step " << i << " at (" << base_.pose.x << ", " << base_.pose.y << ", " << base_.pose.theta << ")";
    if (d.escaping) max_escape_linear = std::max(max_escape_linear, d.command.linear_mps);
  }
  EXPECT_GT(max_escape_linear, 0.05);
  EXPECT_GT(base_.pose.x, 0.25);                                 // out of the slot
  EXPECT_GT(std::abs(NormalizeAngle(base_.pose.theta)), 1.0);  // and turning
}

// The same box driving up, but it is a teammate whose state shows it standing still by now (it
// inched forward in a queue, it turns on the spot): no margin, as for the static box. With a
// velocity in its state, the margin again.
TEST_F(OperatorTest, NoMovingMarginOnATeammateStandingStill) {
  const Pose2D sensor = base_.pose * Pose2D{0.16, 0.0, 0.0};
  const double face = 0.313 + 0.9;
  const auto decide = [&](bool teammate, double speed) {
    SetUp();
    if (teammate) {
      TeammateBody body;
      body.pose = Pose2D{face + 0.313, 0.0, M_PI};
      body.has_velocity = true;
      body.velocity = Eigen::Vector2d(-speed, 0.0);
      op_->SetTeammates({body});
    }
    for (int k = 0; k < 15; ++k)
      op_->AddScan(ScanWalls(sensor, RobotBoxFacing(std::max(face, face + 1.0 - 0.1 * k)), 361), sensor,
                   base_.pose.translation(), now_ + 0.1 * k);
    return op_->Step(base_.pose, {1.0, 0.0, true}, now_, 0.0);
  };
  const OperatorDecision unknown = decide(false, 0.0);
  ASSERT_FALSE(op_->localMap().MovingCentres().empty());
  const OperatorDecision standing = decide(true, 0.0);
  ASSERT_FALSE(op_->localMap().MovingCentres().empty());
  const OperatorDecision driving = decide(true, 0.5);
  EXPECT_NEAR(standing.clearance_m, 0.9 - 0.025 * std::sqrt(2.0), 0.03);
  EXPECT_NEAR(unknown.clearance_m, standing.clearance_m - options_.moving_obstacle_margin_m, 0.03);
  EXPECT_NEAR(driving.clearance_m, unknown.clearance_m, 0.03);
}

// A teammate's state says it is 1 m ahead, but the laser sees free space there (its pose in this
// robot's map is off, or it has gone): the scan wins, the robot drives on as without the state.
TEST_F(OperatorTest, TheLaserOverridesATeammateStateInItsView) {
  const std::vector<Segment> far_wall = {{{6.0, -3.0}, {6.0, 3.0}}};
  const auto drive = [&](bool known) {
    SetUp();
    base_ = Base{};
    TeammateBody body;
    body.pose = Pose2D{1.0, 0.0, M_PI};
    if (known) op_->SetTeammates({body});
    return Drive({1.0, 0.0, false}, 10, &far_wall).back().command;
  };
  const VelocityCommand with_state = drive(true), without = drive(false);
  EXPECT_GT(without.linear_mps, 0.25);
  EXPECT_DOUBLE_EQ(with_state.linear_mps, without.linear_mps);
  EXPECT_DOUBLE_EQ(with_state.angular_rps, without.angular_rps);
}

// A teammate crossing 1.2 m ahead from the left at 0.75 m/s, known from its state only (the
// laser sees free space everywhere): where it is going blocks the straight arc (stop mode, robot
// at rest), where it is (seen free) does not.
TEST_F(OperatorTest, BlocksWhereATeammateIsGoing) {
  const std::vector<Segment> far_wall = {{{6.0, -3.0}, {6.0, 3.0}}};
  const Pose2D sensor = base_.pose * Pose2D{0.16, 0.0, 0.0};
  const auto decide = [&](bool moving) {
    SetUp();
    op_->AddScan(ScanWalls(sensor, far_wall, 361), sensor, base_.pose.translation(), now_);
    TeammateBody body;
    body.pose = Pose2D{1.45, 1.3, -M_PI / 2.0};
    body.velocity = Eigen::Vector2d(0.0, -0.75);
    body.has_velocity = moving;
    op_->SetTeammates({body});
    return op_->Step(base_.pose, {1.0, 0.0, true}, now_, 0.0);
  };
  const OperatorDecision crossing = decide(true), standing = decide(false);
  const Arc& straight = op_->arcTable().arcs()[static_cast<size_t>(op_->arcTable().NearestArc(1.0, 0.0))];
  EXPECT_NEAR(standing.free_time_s, straight.horizon_s, 1e-6);
  EXPECT_LT(crossing.free_time_s, 0.5 * straight.horizon_s);
}

// A door of the hospital world (0.95 m in a 0.15 m wall) ahead, the request steering to a carrot
// on the line through the door's centre as the navigator's follower does in narrow passages.
// From a few start offsets the robot passes the door without touching it.
TEST_F(OperatorTest, PassesANarrowDoor) {
  const double wall_x = 1.5, thickness = 0.15, half_door = 0.475;
  const std::vector<Segment> door = {
      {{wall_x, half_door}, {wall_x, 3.0}},          {{wall_x, -half_door}, {wall_x, -3.0}},
      {{wall_x + thickness, half_door}, {wall_x + thickness, 3.0}},
      {{wall_x + thickness, -half_door}, {wall_x + thickness, -3.0}},
      {{wall_x, half_door}, {wall_x + thickness, half_door}},
      {{wall_x, -half_door}, {wall_x + thickness, -half_door}}};
  for (const bool stop_mode : {false, true})
  for (const Pose2D start : {Pose2D{0.0, 0.0, 0.0}, Pose2D{0.0, 0.08, 0.1}, Pose2D{0.0, -0.1, -0.15},
                             Pose2D{-0.5, 0.2, 0.0}}) {
    SetUp();
    base_ = Base();
    base_.pose = start;
    double max_x = start.x;
    for (int step = 0; step < 200 && base_.pose.x < wall_x + 1.2; ++step) {
      const Eigen::Vector2d carrot(base_.pose.x + 0.35, 0.0);
      const Eigen::Vector2d to = carrot - base_.pose.translation();
      const double error = NormalizeAngle(std::atan2(to.y(), to.x()) - base_.pose.theta);
      const DesiredMotion desired{std::abs(error) < 0.15 ? 0.5 : 0.0,
                                  std::clamp(2.0 * error / (0.5 * M_PI), -1.0, 1.0), stop_mode};
      const OperatorDecision d = Drive(desired, 1, &door).back();
      ASSERT_FALSE(TouchesMap(options_.arcs.footprint, base_.pose, op_->localMap(), 0.0))
          << "start " << start.y << " step " << step;
      EXPECT_FALSE(d.stuck) << "start y " << start.y << " step " << step << " x " << base_.pose.x;
      max_x = std::max(max_x, base_.pose.x);
    }
    EXPECT_GT(max_x, wall_x + 1.2) << "start y " << start.y << " got to x " << max_x;
  }
}

// The property the operator guarantees: in a static world it never drives the (grown) footprint
// into an occupied cell, whatever it is asked to do, with the base following its commands within
// the acceleration limits.
TEST_F(OperatorTest, NeverPicksACollidingArcOnRandomLocalMaps) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coord(-2.8, 2.8), unit(-1.0, 1.0);
  std::uniform_int_distribution<int> count(5, 60);
  int moving_steps = 0, braking_steps = 0, steps = 0;
  for (int world = 0; world < 60; ++world) {
    SetUp();
    base_ = Base();
    const int obstacles = count(rng);
    for (int k = 0; k < obstacles; ++k) {
      // Blobs of a few cells; none inside the start footprint's growth.
      const Eigen::Vector2d c(coord(rng), coord(rng));
      for (int j = 0; j < 4; ++j) {
        const Eigen::Vector2d p = c + 0.06 * Eigen::Vector2d(unit(rng), unit(rng));
        if (DistanceToFootprint(options_.arcs.footprint, Pose2D(), p) > 0.15)
          op_->mutableLocalMap()->MarkOccupied(p);
      }
    }
    DesiredMotion desired{unit(rng), unit(rng), world % 5 == 0};
    for (int step = 0; step < 80; ++step) {
      if (step % 20 == 0) desired = {unit(rng), unit(rng), world % 5 == 0};
      const OperatorDecision d = op_->Step(base_.pose, desired, now_, 0.0);
      braking_steps += d.braking ? 1 : 0;
      ++steps;
      base_.Advance(d.command, options_.control_period_s, options_);
      now_ += options_.control_period_s;
      if (std::abs(base_.velocity.linear_mps) > 0.05) ++moving_steps;
      ASSERT_FALSE(TouchesMap(options_.arcs.footprint, base_.pose, op_->localMap(),
                              options_.safety_margin_m * 0.5))
          << "world " << world << " step " << step;
    }
  }
  EXPECT_GT(moving_steps, 1000);  // the robots did drive around
  // In a static world the fallback (braking along the current arc: safe, but abrupt) is rare.
  EXPECT_LT(braking_steps, steps / 100);
}

TEST(OperatorOptionsTest, ValidateListsEveryProblem) {
  OperatorOptions o;
  EXPECT_TRUE(o.Validate().empty());
  o.max_linear_acceleration_mps2 = 0.0;
  o.braking_distance_factor = 0.5;
  o.weight_closeness = 0.0;
  o.arcs.arc_count = 10;
  EXPECT_EQ(o.Validate().size(), 4u);
  OperatorOptions small;
  small.local_map.size_m = 4.0;  // does not cover the lookahead
  EXPECT_EQ(small.Validate().size(), 1u);
}

}  // namespace
}  // namespace op
}  // namespace coop_explore
