// Shared builders for the mapper's unit tests: line-segment worlds (a room, a long corridor, a
// loop of corridors), an analytic laser ray caster, and drives along routes with odometry noise.
#ifndef COOP_EXPLORE_TEST_UNIT_MAPPER_TEST_HELPERS_H_
#define COOP_EXPLORE_TEST_UNIT_MAPPER_TEST_HELPERS_H_

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <gmock/gmock.h>

#include "coop_explore/common/pose2d.h"
#include "coop_explore/mapper/keyframe.h"

namespace coop_explore {
namespace mapper {
namespace testing {

struct Segment {
  Eigen::Vector2d a, b;
};
using World = std::vector<Segment>;

inline void AddBox(World* w, double x0, double y0, double x1, double y1) {
  w->push_back({{x0, y0}, {x1, y0}});
  w->push_back({{x1, y0}, {x1, y1}});
  w->push_back({{x1, y1}, {x0, y1}});
  w->push_back({{x0, y1}, {x0, y0}});
}

// A robot's body (Pioneer 3-AT: 0.626 x 0.505 m, centred on base_link) at `pose`.
inline void AddBody(World* w, const Pose2D& pose, double length_m = 0.626, double width_m = 0.505) {
  const Eigen::Vector2d c[4] = {pose * Eigen::Vector2d(length_m / 2, width_m / 2),
                                pose * Eigen::Vector2d(-length_m / 2, width_m / 2),
                                pose * Eigen::Vector2d(-length_m / 2, -width_m / 2),
                                pose * Eigen::Vector2d(length_m / 2, -width_m / 2)};
  for (int i = 0; i < 4; ++i) w->push_back({c[i], c[(i + 1) % 4]});
}

// A 10 x 8 m room (corner at the origin) with two boxes and a pillar: well constrained.
inline World Room() {
  World w;
  AddBox(&w, 0, 0, 10, 8);
  AddBox(&w, 2, 5, 3, 6.5);
  AddBox(&w, 7, 1.5, 8.5, 2.5);
  AddBox(&w, 6, 6, 6.4, 6.4);
  return w;
}

// A straight corridor 2 m wide along x, from x = -60 to 60: its ends are beyond the laser's 30 m
// from anywhere near x = 0, so a scan there cannot tell x.
inline World Corridor() {
  World w;
  w.push_back({{-60, -1}, {60, -1}});
  w.push_back({{-60, 1}, {60, 1}});
  return w;
}

// A 20 x 14 m block of corridors (outer walls and an inner block), 3 m wide, with a few niches,
// for driving a loop.
inline World Loop() {
  World w;
  AddBox(&w, 0, 0, 20, 14);
  AddBox(&w, 3, 3, 17, 11);
  AddBox(&w, 6, 0, 6.6, 0.8);
  AddBox(&w, 13, 13.2, 14, 14);
  AddBox(&w, 19.2, 6, 20, 7);
  AddBox(&w, 3, 7, 2.4, 8);
  AddBox(&w, 9, 3, 10, 2.5);
  AddBox(&w, 11, 11, 11.5, 11.6);
  return w;
}

// The Pioneer's laser: 180 deg, 721 beams, 30 m.
inline ScanLayout PioneerLaser() {
  ScanLayout l;
  l.beams = 721;
  l.angle_min_rad = -M_PI / 2;
  l.angle_increment_rad = M_PI / 720;
  l.range_min_m = 0.05;
  l.range_max_m = 30.0;
  return l;
}

inline double CastRay(const World& world, const Eigen::Vector2d& o, const Eigen::Vector2d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : world) {
    const Eigen::Vector2d e = s.b - s.a;
    const double den = d.x() * (-e.y()) - d.y() * (-e.x());
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d q = s.a - o;
    const double t = (q.x() * (-e.y()) - q.y() * (-e.x())) / den;
    const double u = (d.x() * q.y() - d.y() * q.x()) / den;
    if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
  }
  return best;
}

// A scan from base_link at `pose` (laser at `offset`), with Gaussian range noise.
inline Scan SimulateScan(const World& world, const Pose2D& pose, const Pose2D& offset,
                         double noise_m = 0.0, std::mt19937_64* rng = nullptr) {
  Scan scan;
  scan.layout = PioneerLaser();
  const Pose2D sensor = pose * offset;
  std::normal_distribution<double> noise(0.0, noise_m);
  for (int k = 0; k < scan.layout.beams; ++k) {
    const double a = sensor.theta + scan.layout.angle_min_rad + k * scan.layout.angle_increment_rad;
    double r = CastRay(world, sensor.translation(), {std::cos(a), std::sin(a)});
    if (r > scan.layout.range_max_m) {
      r = std::numeric_limits<double>::infinity();
    } else if (rng && noise_m > 0) {
      r += noise(*rng);
    }
    scan.ranges.push_back(static_cast<float>(r));
  }
  return scan;
}

// Poses every `step_m` (and every `turn_step_rad` when turning on the spot) along a polyline,
// heading along each leg.
inline std::vector<Pose2D> Route(const std::vector<Eigen::Vector2d>& waypoints, double step_m,
                                 double turn_step_rad) {
  std::vector<Pose2D> poses;
  double heading = std::atan2(waypoints[1].y() - waypoints[0].y(), waypoints[1].x() - waypoints[0].x());
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Eigen::Vector2d d = waypoints[i + 1] - waypoints[i];
    const double target = std::atan2(d.y(), d.x());
    // turn on the spot
    double turn = NormalizeAngle(target - heading);
    const int turns = static_cast<int>(std::ceil(std::abs(turn) / turn_step_rad));
    for (int t = 1; t <= turns; ++t)
      poses.push_back({waypoints[i].x(), waypoints[i].y(), NormalizeAngle(heading + turn * t / turns)});
    heading = target;
    const int steps = static_cast<int>(std::ceil(d.norm() / step_m));
    for (int s = (i == 0 ? 0 : 1); s <= steps; ++s) {
      const Eigen::Vector2d p = waypoints[i] + d * (static_cast<double>(s) / steps);
      poses.push_back({p.x(), p.y(), heading});
    }
  }
  return poses;
}

// Odometry along true poses: each increment perturbed by Gaussian noise proportional to it.
inline std::vector<Pose2D> NoisyOdometry(const std::vector<Pose2D>& truth, double sigma_per_m,
                                         double sigma_rad_per_rad, std::mt19937_64* rng,
                                         double bias_rad_per_m = 0.0) {
  std::vector<Pose2D> odom;
  std::normal_distribution<double> n(0.0, 1.0);
  Pose2D current;  // odometry starts at the identity at the first pose
  odom.push_back(current);
  for (size_t i = 1; i < truth.size(); ++i) {
    Pose2D d = Between(truth[i - 1], truth[i]);
    const double dist = std::hypot(d.x, d.y);
    d.x += n(*rng) * sigma_per_m * dist;
    d.y += n(*rng) * sigma_per_m * dist;
    d.theta += n(*rng) * sigma_rad_per_rad * std::abs(d.theta) + n(*rng) * 0.01 * dist +
               bias_rad_per_m * dist;
    current = current * d;
    odom.push_back(current);
  }
  return odom;
}

}  // namespace testing
}  // namespace mapper

inline void PrintTo(const Pose2D& p, std::ostream* os) {
  *os << "(" << p.x << ", " << p.y << ", " << p.theta << ")";
}

namespace mapper {
namespace testing {

MATCHER_P2(IsNearPose, expected, tolerance, "") {
  const double d = std::hypot(arg.x - expected.x, arg.y - expected.y);
  const double a = std::abs(NormalizeAngle(arg.theta - expected.theta));
  *result_listener << "off by " << d << " m, " << a << " rad";
  return d <= tolerance && a <= tolerance;
}

}  // namespace testing
}  // namespace mapper
}  // namespace coop_explore

#endif  // COOP_EXPLORE_TEST_UNIT_MAPPER_TEST_HELPERS_H_
