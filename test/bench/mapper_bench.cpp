// scripts/bench mapper: the mapper on each shipped world (worlds/*.yaml), its team of robots
// driving a seeded route of random goals (planned on the ground truth with the common wavefront,
// kept >= 0.4 m from walls, followed by a carrot controller at 0.5 m/s, 60 deg/s) with the world's
// odometry noise, the simulator's laser (scans also see the other robots, except one that would
// overlap the scanner: the bench's robots do not avoid each other) and every keyframe shared with
// every other robot's mapper at once. Prints one JSON object:
//  - per world and robot: distance driven, closest approach to a wall, trajectory RMSE of robot
//    0's mapper (and of odometry alone) against the truth; map accuracy of robot 0's map (known
//    cells that the ground truth agrees with, within one cell; the wrong cells by kind; the
//    accuracy of the same keyframes drawn at their true poses, the grid's own limit); keyframe time (the whole
//    AddOwnScan/AddTeamKeyframe of a keyframe: front end, loop closures, optimisations);
//    optimisation times; Map() times (every mapper asked every 2 s of sim time, as the node does:
//    this is where the batched redraw of moved keyframes happens) and the redraw count;
//  - a 3,000-keyframe graph (5 robots in hospital, one keyframe per metre or 0.52 rad, fed to one
//    mapper): the time of its optimisations after loop closures once above 80 % of the size, of a
//    final (warm) optimisation (wall and this thread's CPU time), of a full grid rebuild, Map() times,
//    and memory per 1,000; the load average when it ended.
// Times are wall-clock on this machine (see "machine"), single-threaded.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "coop_explore/common/random.h"
#include "coop_explore/common/unicycle.h"
#include "coop_explore/common/wavefront.h"
#include "coop_explore/mapper/mapper.h"
#include "coop_explore/mapper/mapper_options_io.h"
#include "coop_explore/sim/laser.h"
#include "coop_explore/sim/odometry.h"
#include "coop_explore/sim/world.h"

using namespace coop_explore;
using Clock = std::chrono::steady_clock;

// Two robots closer than this (twice the footprint's circumscribed radius) would overlap.
constexpr double kOverlapM = 0.8;

namespace {

double Ms(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Stats {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / v.size();
  }
  double quantile(double q) const {
    if (v.empty()) return 0;
    auto c = v;
    std::sort(c.begin(), c.end());
    return c[static_cast<size_t>(q * (c.size() - 1))];
  }
  double max() const { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }
};

// Clearance (m) of every cell from the walls.
std::vector<float> Clearance(const OccupancyGrid& grid) {
  cv::Mat img(grid.geometry.height, grid.geometry.width, CV_8UC1);
  for (int i = 0; i < grid.geometry.size(); ++i)
    img.at<uint8_t>(grid.geometry.cellY(i), grid.geometry.cellX(i)) = grid.cells[i] == kFree ? 255 : 0;
  cv::Mat dist;
  cv::distanceTransform(img, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  std::vector<float> out(grid.geometry.size());
  for (int i = 0; i < grid.geometry.size(); ++i)
    out[i] = dist.at<float>(grid.geometry.cellY(i), grid.geometry.cellX(i)) * grid.geometry.resolution_m;
  return out;
}

// A route of `length_m` through random far goals, as world points every cell, from `start`.
std::vector<Eigen::Vector2d> RandomRoute(const OccupancyGrid& grid, const std::vector<float>& clearance,
                                         const Pose2D& start, double length_m, std::mt19937_64* rng) {
  const GridGeometry& g = grid.geometry;
  std::vector<uint16_t> penalty(g.size());
  for (int i = 0; i < g.size(); ++i) {
    const float c = clearance[i];
    penalty[i] = c < 0.4f ? kBlocked : static_cast<uint16_t>(std::max(0.0f, (1.2f - c)) * 300.0f);
  }
  std::vector<Eigen::Vector2d> route{start.translation()};
  double travelled = 0.0;
  int from = g.worldToIndex(start.translation());
  penalty[from] = 0;
  for (int leg = 0; leg < 200 && travelled < length_m; ++leg) {
    WavefrontOptions options;
    const WavefrontResult wave = ComputeWavefront(g, penalty, {{from, 0, 0}}, options);
    std::vector<int> far;
    for (int c : wave.order)
      if (clearance[c] > 0.6f && wave.costToMetres(wave.cost[c]) > 8.0) far.push_back(c);
    if (far.empty()) break;
    const int goal = far[std::uniform_int_distribution<size_t>(0, far.size() - 1)(*rng)];
    for (int c : ExtractPath(wave, goal)) {
      const Eigen::Vector2d p = g.indexToWorld(c);
      travelled += (p - route.back()).norm();
      route.push_back(p);
    }
    from = goal;
  }
  return route;
}

// The true poses (every 0.1 s) of a differential-drive robot following `route` with a carrot
// controller. A progress index tracks the route and only moves forward: to the nearest route point
// within kWindow (arc length) ahead, the farthest one on ties (within kTie), so that where the route doubles
// back the index passes to the way back. The carrot sits kLookahead further along the route (arc
// length). The robot turns in place when the carrot is more than kTurnInPlace off its heading,
// else drives an arc towards it, slower with the heading error. Proportional steering.
std::vector<Pose2D> Follow(const std::vector<Eigen::Vector2d>& route, const Pose2D& start) {
  constexpr double kDt = 0.1, kMaxV = 0.5, kMaxW = 60.0 * M_PI / 180.0;
  constexpr double kLookahead = 0.6, kWindow = 1.0, kTie = 0.01, kTurnInPlace = 0.7, kGain = 1.5;
  constexpr double kDone = 0.15;
  std::vector<Pose2D> poses{start};
  if (route.size() < 2) return poses;
  std::vector<double> along(route.size(), 0.0);  // arc length at each route point
  for (size_t i = 1; i < route.size(); ++i) along[i] = along[i - 1] + (route[i] - route[i - 1]).norm();
  Pose2D p = start;
  size_t progress = 0;
  const size_t max_steps = static_cast<size_t>(along.back() / (kMaxV * kDt)) * 4 + 2000;  // a guard
  while (poses.size() < max_steps) {
    auto dist = [&](size_t i) { return (route[i] - p.translation()).norm(); };
    double nearest = dist(progress);
    size_t end = progress;
    while (end + 1 < route.size() && along[end + 1] - along[progress] <= kWindow) ++end;
    for (size_t j = progress; j <= end; ++j) nearest = std::min(nearest, dist(j));
    for (size_t j = end + 1; j-- > progress;)
      if (dist(j) <= nearest + kTie) {
        progress = j;
        break;
      }
    if (progress + 1 == route.size() && dist(progress) < kDone) break;
    size_t carrot = progress;
    while (carrot + 1 < route.size() && along[carrot] - along[progress] < kLookahead) ++carrot;
    const Eigen::Vector2d d = route[carrot] - p.translation();
    const double err = NormalizeAngle(std::atan2(d.y(), d.x()) - p.theta);
    const double w = std::clamp(kGain * err, -kMaxW, kMaxW);
    const double v = std::abs(err) > kTurnInPlace
                         ? 0.0
                         : std::min(kMaxV * (1.0 - std::abs(err) / kTurnInPlace), d.norm() / kDt);
    p = IntegrateUnicycle(p, v, w, kDt);
    poses.push_back(p);
  }
  return poses;
}

struct RobotRun {
  std::vector<Pose2D> truth;
  sim::Odometry odometry;
  std::mt19937_64 rng;
  std::vector<std::pair<uint32_t, Pose2D>> keyframe_truth;  // seq, true pose
  std::vector<Pose2D> keyframe_odom;
  std::vector<mapper::Scan> keyframe_scans;  // as the mapper keeps them
};

mapper::Scan MakeScan(const sim::LaserModel& laser, std::vector<float> ranges) {
  mapper::Scan scan;
  scan.layout.angle_min_rad = laser.angleMin();
  scan.layout.angle_increment_rad = laser.angleIncrement();
  scan.layout.range_min_m = laser.min_range_m;
  scan.layout.range_max_m = laser.max_range_m;
  scan.layout.beams = laser.beams;
  scan.ranges = std::move(ranges);
  return scan;
}

double Accuracy(const OccupancyGrid& map, const OccupancyGrid& truth, long* known_cells,
                long* wrong_occupied, long* wrong_free) {
  long known = 0, agree = 0;
  *wrong_occupied = *wrong_free = 0;
  for (int i = 0; i < map.geometry.size(); ++i) {
    const int8_t v = map.cells[i];
    if (v == kUnknown) continue;
    ++known;
    const Eigen::Vector2i c = truth.geometry.worldToCell(map.geometry.indexToWorld(i));
    bool ok = false;
    for (int dx = -1; dx <= 1 && !ok; ++dx)
      for (int dy = -1; dy <= 1 && !ok; ++dy)
        if (truth.geometry.contains(c.x() + dx, c.y() + dy) &&
            truth.at(c.x() + dx, c.y() + dy) == (v == kOccupied ? kOccupied : kFree))
          ok = true;
    if (ok) ++agree;
    else ++*(v == kOccupied ? wrong_occupied : wrong_free);
  }
  *known_cells = known;
  return known ? static_cast<double>(agree) / known : 0.0;
}

// With COOP_MAPPER_BENCH_IMAGES=<dir>: writes <dir>/<world>_diff.png, the map against the truth
// (in the truth's cells, y up): grey = truth occupied, unknown in the map; white / black = map free /
// occupied, agreeing; red = map occupied where the truth is free (within one cell); blue = map
// free where the truth is occupied; robot 0's estimates of the keyframes: green dots, with a
// yellow line to the true pose when more than 0.1 m off.
void WriteDiffImage(const std::string& path, const OccupancyGrid& map, const OccupancyGrid& truth,
                    const std::vector<std::pair<Pose2D, Pose2D>>& keyframes) {
  const GridGeometry& g = truth.geometry;
  cv::Mat img(g.height, g.width, CV_8UC3, cv::Scalar(230, 230, 230));
  for (int i = 0; i < g.size(); ++i)
    if (truth.cells[i] == kOccupied) img.at<cv::Vec3b>(g.height - 1 - g.cellY(i), g.cellX(i)) = {150, 150, 150};
  for (int i = 0; i < map.geometry.size(); ++i) {
    const int8_t v = map.cells[i];
    if (v == kUnknown) continue;
    const Eigen::Vector2i c = g.worldToCell(map.geometry.indexToWorld(i));
    if (!g.contains(c.x(), c.y())) continue;
    bool ok = false;
    for (int dx = -1; dx <= 1 && !ok; ++dx)
      for (int dy = -1; dy <= 1 && !ok; ++dy)
        if (g.contains(c.x() + dx, c.y() + dy) &&
            truth.at(c.x() + dx, c.y() + dy) == (v == kOccupied ? kOccupied : kFree))
          ok = true;
    cv::Vec3b colour = v == kOccupied ? cv::Vec3b(0, 0, 0) : cv::Vec3b(255, 255, 255);
    if (!ok) colour = v == kOccupied ? cv::Vec3b(0, 0, 255) : cv::Vec3b(255, 0, 0);
    img.at<cv::Vec3b>(g.height - 1 - c.y(), c.x()) = colour;
  }
  auto pixel = [&](const Pose2D& p) {
    const Eigen::Vector2i c = g.worldToCell(p.translation());
    return cv::Point(c.x(), g.height - 1 - c.y());
  };
  for (const auto& [estimate, real] : keyframes) {
    if ((estimate.translation() - real.translation()).norm() > 0.1)
      cv::line(img, pixel(estimate), pixel(real), cv::Scalar(0, 220, 255), 1);
    cv::circle(img, pixel(estimate), 1, cv::Scalar(0, 170, 0), cv::FILLED);
  }
  cv::imwrite(path, img);
}

// The team drives `length_m` each through `world_name`; every robot runs its own mapper.
std::string RunWorld(const std::string& world_name, double length_m, uint64_t seed,
                     const mapper::MapperOptions& options) {
  const auto loaded = sim::LoadWorld(std::string(COOP_SOURCE_DIR) + "/worlds/" + world_name + ".yaml");
  if (!loaded.world) return "{\"world\": \"" + world_name + "\", \"error\": \"" + loaded.error + "\"}";
  const sim::World& world = *loaded.world;
  const int n = static_cast<int>(world.robots.size());
  std::vector<Pose2D> starts;
  for (const auto& r : world.robots) starts.push_back(r.start);
  const std::vector<float> clearance = Clearance(world.grid);
  sim::LaserSimulator laser_sim(world.grid);

  std::vector<std::unique_ptr<mapper::Mapper>> mappers;
  std::vector<RobotRun> runs;
  size_t steps = 0;
  for (int i = 0; i < n; ++i) {
    mappers.push_back(std::make_unique<mapper::Mapper>(options, i, starts));
    std::mt19937_64 route_rng = MakeRandomStream(seed, world_name + "/route_" + std::to_string(i));
    const auto route = RandomRoute(world.grid, clearance, starts[i], length_m, &route_rng);
    // 10 Hz at 0.5 m/s and 60 deg/s.
    RobotRun run{Follow(route, starts[i]), sim::Odometry(world.robots[i].odometry_noise),
                 MakeRandomStream(seed, world_name + "/robot_" + std::to_string(i)), {}, {}, {}};
    steps = std::max(steps, run.truth.size());
    runs.push_back(std::move(run));
  }
  Stats keyframe_ms, front_end_ms, optimization_ms;
  long refused_scans = 0;
  std::vector<float> ranges;
  Stats map_ms;  // Map() as the node calls it, every map_publish_period_s (2 s) of sim time
  for (size_t t = 0; t < steps; ++t) {
    if (t % 20 == 19)
      for (int i = 0; i < n; ++i) {
        const auto t0 = Clock::now();
        const OccupancyGrid published = mappers[i]->Map();
        map_ms.add(Ms(t0));
      }
    for (int i = 0; i < n; ++i) {
      RobotRun& run = runs[i];
      const size_t k = std::min(t, run.truth.size() - 1);
      if (t > 0 && t < run.truth.size()) run.odometry.Update(run.truth[k - 1], run.truth[k], &run.rng);
      if (!mappers[i]->WantsScan(run.odometry.pose())) continue;
      std::vector<std::pair<Pose2D, sim::Footprint>> others;
      // The bench's robots do not avoid each other: a robot that would overlap this one (closer
      // than two footprint radii, a collision in reality) is left out of its scan.
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const Pose2D& other = runs[j].truth[std::min(t, runs[j].truth.size() - 1)];
        if ((other.translation() - run.truth[k].translation()).norm() > kOverlapM)
          others.push_back({other, sim::Footprint()});
      }
      laser_sim.Scan(run.truth[k], world.robots[i].laser, others, &run.rng, &ranges);
      const uint32_t optimizations = mappers[i]->Stats().optimizations;
      const auto t0 = Clock::now();
      std::string problem;
      const auto kf = mappers[i]->AddOwnScan(MakeScan(world.robots[i].laser, ranges), t * 0.1,
                                             run.odometry.pose(), world.robots[i].laser.mount, &problem);
      keyframe_ms.add(Ms(t0));
      if (!kf) {
        if (!problem.empty()) ++refused_scans;
        continue;
      }
      front_end_ms.add(mappers[i]->lastFrontEndSeconds() * 1e3);
      if (mappers[i]->Stats().optimizations != optimizations)
        optimization_ms.add(mappers[i]->lastOptimizationSeconds() * 1e3);
      run.keyframe_truth.push_back({kf->seq, run.truth[k]});
      run.keyframe_odom.push_back(kf->odom_pose);
      run.keyframe_scans.push_back(kf->scan);
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const uint32_t opt_j = mappers[j]->Stats().optimizations;
        const auto t1 = Clock::now();
        mappers[j]->AddTeamKeyframe(*kf);
        keyframe_ms.add(Ms(t1));
        front_end_ms.add(mappers[j]->lastFrontEndSeconds() * 1e3);
        if (mappers[j]->Stats().optimizations != opt_j)
          optimization_ms.add(mappers[j]->lastOptimizationSeconds() * 1e3);
      }
    }
  }
  mapper::Mapper& m0 = *mappers[0];
  m0.Optimize();
  const OccupancyGrid map = m0.Map();
  long known = 0, wrong_occupied = 0, wrong_free = 0;
  const double accuracy = Accuracy(map, world.grid, &known, &wrong_occupied, &wrong_free);
  // The same keyframes drawn at their true poses: the best the grid can do with these scans.
  double true_pose_accuracy = 0.0;
  {
    mapper::GridBuilder truth_grid(options.grid);
    for (int i = 0; i < n; ++i)
      for (size_t k = 0; k < runs[i].keyframe_scans.size(); ++k)
        truth_grid.Add(runs[i].keyframe_scans[k], world.robots[i].laser.mount, runs[i].keyframe_truth[k].second);
    long k0 = 0, o0 = 0, f0 = 0;
    true_pose_accuracy = Accuracy(truth_grid.ToOccupancyGrid(), world.grid, &k0, &o0, &f0);
  }
  if (const char* dir = std::getenv("COOP_MAPPER_BENCH_IMAGES")) {
    std::vector<std::pair<Pose2D, Pose2D>> keyframes;
    for (int i = 0; i < n; ++i)
      for (const auto& [seq, truth] : runs[i].keyframe_truth)
        if (const auto est = m0.KeyframePose(i, seq)) keyframes.push_back({*est, truth});
    WriteDiffImage(std::string(dir) + "/" + world_name + "_diff.png", map, world.grid, keyframes);
  }
  char buf[8192];
  std::string robots = "[";
  double worst_rmse = 0.0;
  for (int i = 0; i < n; ++i) {
    double se = 0.0, se_odom = 0.0;
    for (size_t k = 0; k < runs[i].keyframe_truth.size(); ++k) {
      const auto& [seq, truth] = runs[i].keyframe_truth[k];
      const auto est = m0.KeyframePose(i, seq);
      if (est) se += (est->translation() - truth.translation()).squaredNorm();
      se_odom += ((starts[i] * runs[i].keyframe_odom[k]).translation() - truth.translation()).squaredNorm();
    }
    const double cnt = std::max<size_t>(1, runs[i].keyframe_truth.size());
    const double rmse = std::sqrt(se / cnt);
    worst_rmse = std::max(worst_rmse, rmse);
    double driven = 0.0, min_clearance = 1e9;
    for (size_t k = 0; k < runs[i].truth.size(); ++k) {
      if (k) driven += (runs[i].truth[k].translation() - runs[i].truth[k - 1].translation()).norm();
      const Eigen::Vector2i c = world.grid.geometry.worldToCell(runs[i].truth[k].translation());
      if (world.grid.geometry.contains(c.x(), c.y()))
        min_clearance = std::min<double>(min_clearance, clearance[world.grid.geometry.index(c.x(), c.y())]);
    }
    std::snprintf(buf, sizeof buf,
                  "%s{\"robot\": %d, \"driven_m\": %.1f, \"min_clearance_m\": %.2f, \"keyframes\": %zu, "
                  "\"ate_rmse_m\": %.4f, \"odometry_rmse_m\": %.4f}",
                  i ? ", " : "", i, driven, min_clearance, runs[i].keyframe_truth.size(), rmse,
                  std::sqrt(se_odom / cnt));
    robots += buf;
  }
  robots += "]";
  // The same estimates after the rigid motion that fits them best to the truth (2D Umeyama): what
  // is left is the map's inner distortion; the difference to ate_rmse is a rotation / shift of
  // the whole map.
  double aligned_rmse = 0.0, all_rmse = 0.0;
  Pose2D fit;
  {
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> pairs;  // estimate, truth
    for (int i = 0; i < n; ++i)
      for (const auto& [seq, truth] : runs[i].keyframe_truth)
        if (const auto est = m0.KeyframePose(i, seq)) pairs.push_back({est->translation(), truth.translation()});
    if (!pairs.empty()) {
      Eigen::Vector2d me = Eigen::Vector2d::Zero(), mt = Eigen::Vector2d::Zero();
      for (const auto& [e, t] : pairs) {
        me += e;
        mt += t;
      }
      me /= pairs.size();
      mt /= pairs.size();
      double sxx = 0.0, sxy = 0.0;  // rotation angle from the cross-covariance
      for (const auto& [e, t] : pairs) {
        const Eigen::Vector2d a = e - me, b = t - mt;
        sxx += a.dot(b);
        sxy += a.x() * b.y() - a.y() * b.x();
      }
      fit = Pose2D{mt.x(), mt.y(), std::atan2(sxy, sxx)} * Pose2D{-me.x(), -me.y(), 0.0};
      double se = 0.0, se_all = 0.0;
      for (const auto& [e, t] : pairs) {
        se += (fit * e - t).squaredNorm();
        se_all += (e - t).squaredNorm();
      }
      aligned_rmse = std::sqrt(se / pairs.size());
      all_rmse = std::sqrt(se_all / pairs.size());
    }
  }
  const auto st = m0.Stats();
  std::snprintf(buf, sizeof buf,
                "{\"world\": \"%s\", \"robots\": %s, \"ate_rmse_worst_m\": %.4f, \"ate_rmse_all_m\": %.4f, \"ate_rmse_all_aligned_m\": %.4f, "
                "\"rigid_fit\": {\"x_m\": %.4f, \"y_m\": %.4f, \"theta_rad\": %.5f}, "
                "\"map_accuracy\": %.5f, \"map_accuracy_at_true_poses\": %.5f, "
                "\"map_known_cells\": %ld, \"map_wrong_occupied_cells\": %ld, \"map_wrong_free_cells\": %ld, \"total_keyframes\": %u, \"loop_closures\": %u, "
                "\"optimizations\": %u, \"refused_scans\": %ld, ",
                world_name.c_str(), robots.c_str(), worst_rmse, all_rmse, aligned_rmse, fit.x, fit.y, fit.theta, accuracy, true_pose_accuracy, known, wrong_occupied, wrong_free, st.total_keyframes,
                st.loop_closures, st.optimizations, refused_scans);
  std::string out = buf;
  std::snprintf(buf, sizeof buf,
                "\"keyframe_ms_mean\": %.3f, \"keyframe_ms_p95\": %.3f, \"keyframe_ms_max\": %.3f, "
                "\"front_end_ms_mean\": %.3f, \"optimization_ms_mean\": %.3f, \"optimization_ms_max\": %.3f, "
                "\"map_ms_mean\": %.3f, \"map_ms_max\": %.3f, \"redrawn_keyframes\": %lu}",
                keyframe_ms.mean(), keyframe_ms.quantile(0.95), keyframe_ms.max(), front_end_ms.mean(),
                optimization_ms.mean(), optimization_ms.max(), map_ms.mean(), map_ms.max(),
                static_cast<unsigned long>(m0.redrawnKeyframes()));
  return out + buf;
}

// The machine's 1-minute load average (other processes share the cores: wall times grow with it).
double LoadAverage() {
  std::ifstream in("/proc/loadavg");
  double load = -1.0;
  in >> load;
  return load;
}

// One mapper fed 5 robots' keyframes (one per metre / 0.52 rad) until the graph has `target`.
std::string RunLargeGraph(int target, uint64_t seed, const mapper::MapperOptions& options) {
  const auto loaded = sim::LoadWorld(std::string(COOP_SOURCE_DIR) + "/worlds/hospital.yaml");
  if (!loaded.world) return "{\"error\": \"" + loaded.error + "\"}";
  const sim::World& world = *loaded.world;
  const int n = static_cast<int>(world.robots.size());
  std::vector<Pose2D> starts;
  for (const auto& r : world.robots) starts.push_back(r.start);
  const std::vector<float> clearance = Clearance(world.grid);
  sim::LaserSimulator laser_sim(world.grid);
  mapper::Mapper mapper(options, 0, starts);
  std::vector<std::vector<Pose2D>> truth(n);
  std::vector<sim::Odometry> odom;
  std::vector<std::mt19937_64> rngs;
  for (int i = 0; i < n; ++i) {
    std::mt19937_64 route_rng = MakeRandomStream(seed, "large/route_" + std::to_string(i));
    truth[i] = Follow(RandomRoute(world.grid, clearance, starts[i], 1.2 * target / n, &route_rng), starts[i]);
    odom.emplace_back(world.robots[i].odometry_noise);
    rngs.push_back(MakeRandomStream(seed, "large/robot_" + std::to_string(i)));
  }
  std::vector<uint32_t> seq(n, 0);
  std::vector<std::tuple<int, uint32_t, Pose2D>> keyframe_truth;  // robot, seq, true pose
  std::vector<Pose2D> last(n);
  std::vector<bool> started(n, false);
  Stats optimization_ms, optimization_iterations, optimization_build_ms, optimization_solve_ms;
  Stats full_optimization_ms, region_optimization_ms, region_free_nodes;
  Stats full_optimization_cpu_ms, full_optimization_linear_solves;
  std::vector<float> ranges;
  const auto t_all = Clock::now();
  Stats map_ms;  // Map() every 2 s of sim time, as the node publishes it
  for (size_t t = 0; static_cast<int>(mapper.Stats().total_keyframes) < target; ++t) {
    if (t % 20 == 19) {
      const auto t0 = Clock::now();
      const OccupancyGrid published = mapper.Map();
      map_ms.add(Ms(t0));
    }
    bool any = false;
    for (int i = 0; i < n; ++i) {
      if (t >= truth[i].size()) continue;
      any = true;
      if (t > 0) odom[i].Update(truth[i][t - 1], truth[i][t], &rngs[i]);
      const Pose2D d = Between(last[i], odom[i].pose());
      if (started[i] && std::hypot(d.x, d.y) < 1.0 && std::abs(d.theta) < 0.52) continue;
      started[i] = true;
      last[i] = odom[i].pose();
      laser_sim.Scan(truth[i][t], world.robots[i].laser, {}, &rngs[i], &ranges);
      const uint32_t before = mapper.Stats().optimizations;
      const uint32_t full_before = mapper.Stats().full_optimizations;
      if (i == 0) {
        std::string problem;
        const auto kf = mapper.AddOwnScan(MakeScan(world.robots[i].laser, ranges), t * 0.1, odom[i].pose(),
                                          world.robots[i].laser.mount, &problem);
        if (kf) keyframe_truth.push_back({0, kf->seq, truth[0][t]});
      } else {
        keyframe_truth.push_back({i, seq[i], truth[i][t]});
        mapper::Keyframe kf;
        kf.robot_id = i;
        kf.seq = seq[i]++;
        kf.stamp_s = t * 0.1;
        kf.scan = MakeScan(world.robots[i].laser, ranges);
        kf.sensor_offset = world.robots[i].laser.mount;
        kf.odom_pose = odom[i].pose();
        // The sender's estimate: its odometry from the start pose (no correction: the harder case).
        kf.slam_pose = starts[i] * odom[i].pose();
        mapper.AddTeamKeyframe(kf);
      }
      if (mapper.Stats().optimizations != before && mapper.Stats().total_keyframes > 0.8 * target) {
        optimization_ms.add(mapper.lastOptimizationSeconds() * 1e3);
        const mapper::OptimizationSummary& o = mapper.lastOptimization();
        optimization_iterations.add(o.iterations);
        optimization_build_ms.add(o.build_s * 1e3);
        optimization_solve_ms.add(o.solve_s * 1e3);
        if (mapper.Stats().full_optimizations != full_before) {
          full_optimization_ms.add(mapper.lastOptimizationSeconds() * 1e3);
          full_optimization_cpu_ms.add(mapper.lastOptimizationCpuSeconds() * 1e3);
          full_optimization_linear_solves.add(o.linear_solves);
        } else {
          region_optimization_ms.add(mapper.lastOptimizationSeconds() * 1e3);
          region_free_nodes.add(o.free_nodes);
        }
      }
    }
    if (!any) break;
  }
  const double build_s = Ms(t_all) / 1e3;
  const auto t_opt = Clock::now();
  mapper.Optimize();
  const double warm_ms = Ms(t_opt);
  const double warm_cpu_ms = mapper.lastOptimizationCpuSeconds() * 1e3;
  double se = 0.0;
  for (const auto& [robot, s, real] : keyframe_truth)
    if (const auto est = mapper.KeyframePose(robot, s)) se += (est->translation() - real.translation()).squaredNorm();
  const double ate = std::sqrt(se / std::max<size_t>(1, keyframe_truth.size()));
  // Full grid rebuild: every keyframe rendered again into an empty grid.
  const auto t_grid = Clock::now();
  mapper.RebuildGrid();
  const double rebuild_ms = Ms(t_grid);
  const auto st = mapper.Stats();
  const size_t bytes = mapper.memoryBytes();
  const size_t grid_bytes = mapper.grid().memoryBytes();
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "{\"keyframes\": %u, \"ate_rmse_m\": %.4f, \"loop_closures\": %u, \"optimizations\": %u, "
                "\"optimization_ms_mean_above_80pct\": %.2f, \"optimization_ms_max_above_80pct\": %.2f, "
                "\"optimization_iterations_mean_above_80pct\": %.1f, \"optimization_iterations_max_above_80pct\": %.0f, "
                "\"optimization_build_ms_mean_above_80pct\": %.2f, \"optimization_solve_ms_mean_above_80pct\": %.2f, "
                "\"region_optimizations_above_80pct\": %zu, \"region_optimization_ms_mean\": %.2f, "
                "\"region_optimization_ms_max\": %.2f, \"region_free_keyframes_mean\": %.0f, "
                "\"full_optimizations_above_80pct\": %zu, \"full_optimization_ms_mean\": %.2f, "
                "\"full_optimization_ms_max\": %.2f, \"full_optimization_cpu_ms_mean\": %.2f, "
                "\"full_optimization_cpu_ms_max\": %.2f, \"full_optimization_linear_solves_mean\": %.1f, "
                "\"optimization_ms_final\": %.2f, \"optimization_cpu_ms_final\": %.2f, \"grid_rebuild_ms\": %.1f, "
                "\"memory_bytes_per_1000_keyframes_without_grid\": %.0f, \"grid_bytes\": %zu, \"build_s\": %.1f, "
                "\"map_ms_mean\": %.2f, \"map_ms_max\": %.2f, \"redrawn_keyframes\": %lu, \"flush_rebuilds\": %lu, "
                "\"load_average_1min\": %.2f}",
                st.total_keyframes, ate, st.loop_closures, st.optimizations, optimization_ms.mean(),
                optimization_ms.max(), optimization_iterations.mean(), optimization_iterations.max(),
                optimization_build_ms.mean(), optimization_solve_ms.mean(), region_optimization_ms.v.size(),
                region_optimization_ms.mean(), region_optimization_ms.max(), region_free_nodes.mean(),
                full_optimization_ms.v.size(), full_optimization_ms.mean(), full_optimization_ms.max(),
                full_optimization_cpu_ms.mean(), full_optimization_cpu_ms.max(), full_optimization_linear_solves.mean(),
                warm_ms, warm_cpu_ms, rebuild_ms,
                (bytes - grid_bytes) * 1000.0 / std::max<uint32_t>(1, st.total_keyframes), grid_bytes, build_s,
                map_ms.mean(), map_ms.max(), static_cast<unsigned long>(mapper.redrawnKeyframes()),
                static_cast<unsigned long>(mapper.flushRebuilds()), LoadAverage());
  return buf;
}

std::string Machine() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown";
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}

}  // namespace

// bench_mapper [route_m per robot (120)] [keyframes of the large graph (3000, 0: skip)]
//              [--worlds=hospital,moon,parking] [--seed=1 (routes and noise of the worlds)]
//              [mapper parameter=value ...] (config/mapper.yaml names)
int main(int argc, char** argv) {
  const double length_m = argc > 1 ? std::atof(argv[1]) : 120.0;
  const int large = argc > 2 ? std::atoi(argv[2]) : 3000;
  std::vector<std::string> worlds{"hospital", "moon", "parking"};
  std::map<std::string, double> values;
  std::string overrides;
  uint64_t seed = 1;
  for (int a = 3; a < argc; ++a) {
    const std::string arg = argv[a];
    const size_t eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "bench_mapper: '%s' is not name=value\n", arg.c_str());
      return 2;
    }
    if (arg.rfind("--seed=", 0) == 0) {
      seed = std::strtoull(arg.c_str() + eq + 1, nullptr, 10);
      continue;
    }
    if (arg.rfind("--worlds=", 0) == 0) {
      worlds.clear();
      std::stringstream list(arg.substr(eq + 1));
      for (std::string w; std::getline(list, w, ',');) worlds.push_back(w);
      continue;
    }
    values[arg.substr(0, eq)] = std::atof(arg.c_str() + eq + 1);
    overrides += (overrides.empty() ? "" : ", ") + ("\"" + arg.substr(0, eq) + "\": " + arg.substr(eq + 1));
  }
  mapper::MapperOptions options;  // shipped defaults, then the overrides
  mapper::MapperNodeOptions node_options;
  std::vector<std::string> problems = mapper::SetMapperParameters(values, &options, &node_options);
  for (const std::string& p : options.Validate()) problems.push_back(p);
  for (const std::string& p : problems) std::fprintf(stderr, "bench_mapper: %s\n", p.c_str());
  if (!problems.empty()) return 2;
  std::printf("{\"benchmark\": \"mapper\", \"machine\": \"%s\", \"seed\": %lu, \"route_length_m_per_robot\": %.0f, "
              "\"parameter_overrides\": {%s}, \"worlds\": [",
              Machine().c_str(), static_cast<unsigned long>(seed), length_m, overrides.c_str());
  bool first = true;
  for (const std::string& world : worlds) {
    std::printf("%s%s", first ? "" : ", ", RunWorld(world, length_m, seed, options).c_str());
    std::fflush(stdout);
    first = false;
  }
  std::printf("], \"large_graph\": %s}\n", large > 0 ? RunLargeGraph(large, 2, options).c_str() : "null");
  return 0;
}
