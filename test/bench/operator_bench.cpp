// scripts/bench operator: the operator's cycle time (scan insertion + arc selection) in a cluttered
// corridor with doors, closed loop (the robot drives the chosen commands), 721-beam scans as the
// simulator sends them. Prints one JSON object; times in microseconds of this machine, plus the
// share of one core (thread CPU time) that 5 operators at 10 Hz scans and 10x real time need.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "coop_explore/common/unicycle.h"
#include "coop_explore/operator/operator.h"
#include "../unit/operator/scan_builder.h"

using namespace coop_explore;
using namespace coop_explore::op;
using Clock = std::chrono::steady_clock;

namespace {

double Micros(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// CPU time of this thread [us]: robust against the other processes sharing the machine.
double ThreadCpuMicros() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

std::vector<testing::Segment> CorridorWorld() {
  std::vector<testing::Segment> walls;
  // A corridor 2.4 m wide along x, doors of 1 m every 4 m on both sides, boxes in it.
  for (double x = -2.0; x < 60.0; x += 4.0) {
    walls.push_back({{x, 1.2}, {x + 3.0, 1.2}});
    walls.push_back({{x + 1.0, -1.2}, {x + 4.0, -1.2}});
    walls.push_back({{x + 3.0, 1.2}, {x + 3.0, 3.0}});  // room walls behind the doors
    walls.push_back({{x + 1.0, -1.2}, {x + 1.0, -3.0}});
  }
  walls.push_back({{-2.0, 3.0}, {62.0, 3.0}});  // the rooms' back walls and the ends
  walls.push_back({{-2.0, -3.0}, {62.0, -3.0}});
  walls.push_back({{-2.0, -3.0}, {-2.0, 3.0}});
  walls.push_back({{62.0, -3.0}, {62.0, 3.0}});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> y(-0.8, 0.8);
  for (double x = 3.0; x < 60.0; x += 5.0) {
    const double cy = y(rng);
    walls.push_back({{x, cy - 0.2}, {x + 0.4, cy - 0.2}});
    walls.push_back({{x + 0.4, cy - 0.2}, {x + 0.4, cy + 0.2}});
    walls.push_back({{x + 0.4, cy + 0.2}, {x, cy + 0.2}});
    walls.push_back({{x, cy + 0.2}, {x, cy - 0.2}});
  }
  return walls;
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

}  // namespace

int main() {
  OperatorOptions options;  // the shipped defaults (config/operator.yaml equals them, see tests)
  const auto t_build = Clock::now();
  Operator op(options);
  const double build_ms = Micros(t_build, Clock::now()) / 1000.0;

  const std::vector<testing::Segment> walls = CorridorWorld();
  const Pose2D mount{0.16, 0.0, 0.0};
  const int cycles = 3000;
  // One drive down the corridor; with `teammates`, four teammates known from their states drive
  // along (1.2 m and 2.5 m behind, where the laser does not look, and 2 m and 4 m ahead, seen).
  struct Run {
    std::vector<double> insert_us, step_us, cycle_us, cpu_us;
    double distance = 0.0;
    int escapes = 0;
  };
  const auto drive = [&](bool teammates) {
    Run run;
    Pose2D pose;
    double v = 0.0, w = 0.0, now = 0.0;
    op.Reset();
    for (int i = 0; i < cycles; ++i) {
      if (pose.x > 50.0) {  // the end of the corridor: start again
        pose = Pose2D();
        v = w = 0.0;
        op.Reset();
      }
      const Pose2D sensor = pose * mount;
      const LaserScan2D scan = testing::ScanWalls(sensor, walls, 721);
      // A navigator stand-in: full speed, steering back to the corridor's axis.
      const double heading_error = NormalizeAngle(std::atan2(-pose.y, 2.0) - pose.theta);
      DesiredMotion desired{1.0, std::clamp(1.5 * heading_error, -1.0, 1.0), false};
      std::vector<TeammateBody> bodies;
      if (teammates)
        for (const double offset : {-2.5, -1.2, 2.0, 4.0}) {
          TeammateBody body;
          body.pose = Pose2D{pose.x + offset, 0.0, 0.0};
          body.velocity = Eigen::Vector2d(std::max(v, 0.2), 0.0);
          body.has_velocity = true;
          bodies.push_back(body);
        }
      const double c0 = ThreadCpuMicros();
      const auto t0 = Clock::now();
      op.AddScan(scan, sensor, pose.translation(), now);
      const auto t1 = Clock::now();
      op.SetTeammates(bodies);
      const OperatorDecision d = op.Step(pose, desired, now, 0.02);
      const auto t2 = Clock::now();
      run.cpu_us.push_back(ThreadCpuMicros() - c0);
      run.insert_us.push_back(Micros(t0, t1));
      run.step_us.push_back(Micros(t1, t2));
      run.cycle_us.push_back(Micros(t0, t2));
      run.escapes += d.escaping ? 1 : 0;
      // The base follows within its acceleration limits (10 ms steps).
      for (int k = 0; k < 10; ++k) {
        const auto approach = [](double x, double target, double dx) {
          return target > x ? std::min(target, x + dx) : std::max(target, x - dx);
        };
        v = approach(v, d.command.linear_mps, options.max_linear_acceleration_mps2 * 0.01);
        w = approach(w, d.command.angular_rps, options.max_angular_acceleration_rps2 * 0.01);
        pose = IntegrateUnicycle(pose, v, w, 0.01);
        run.distance += std::abs(v) * 0.01;
      }
      now += 0.1;
    }
    return run;
  };
  const Run alone = drive(false), team = drive(true);
  const std::vector<double>& insert_us = alone.insert_us;
  const std::vector<double>& step_us = alone.step_us;
  const std::vector<double>& cycle_us = alone.cycle_us;
  const std::vector<double>& cpu_us = alone.cpu_us;
  const double distance = alone.distance;
  const int escapes = alone.escapes;
  const auto stats = [](std::vector<double> x, double* mean, double* p50, double* p99, double* max) {
    double sum = 0.0;
    for (double e : x) sum += e;
    *mean = sum / x.size();
    std::sort(x.begin(), x.end());
    *p50 = x[x.size() / 2];
    *p99 = x[x.size() * 99 / 100];
    *max = x.back();
  };
  double im, i50, i99, imax, sm, s50, s99, smax, cm, c50, c99, cmax, um, u50, u99, umax;
  stats(cpu_us, &um, &u50, &u99, &umax);
  stats(insert_us, &im, &i50, &i99, &imax);
  stats(step_us, &sm, &s50, &s99, &smax);
  stats(cycle_us, &cm, &c50, &c99, &cmax);
  double tm, t50, t99, tmax;
  stats(team.cpu_us, &tm, &t50, &t99, &tmax);
  const double share = 5 * 10 * 10 * um * 1e-6;  // 5 robots x 10 Hz x 10x real time, CPU time
  std::printf(
      "{\"benchmark\": \"operator\", \"machine\": \"%s, %u hw threads\", \"cycles\": %d, "
      "\"beams\": 721, \"arcs\": %zu, \"table_entries\": %zu, \"table_build_ms\": %.1f, "
      "\"insert_us\": {\"mean\": %.1f, \"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}, "
      "\"select_us\": {\"mean\": %.1f, \"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}, "
      "\"cycle_us\": {\"mean\": %.1f, \"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}, "
      "\"cycle_cpu_us\": {\"mean\": %.1f, \"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}, "
      "\"core_share_5_robots_10hz_10x\": %.3f, \"distance_driven_m\": %.1f, \"escape_cycles\": %d, "
      "\"with_4_teammates\": {\"cycle_cpu_us\": {\"mean\": %.1f, \"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}, "
      "\"distance_driven_m\": %.1f, \"escape_cycles\": %d}}\n",
      CpuModel().c_str(), std::thread::hardware_concurrency(), cycles, op.arcTable().arcs().size(),
      op.arcTable().entryCount(), build_ms, im, i50, i99, imax, sm, s50, s99, smax, cm, c50, c99, cmax,
      um, u50, u99, umax, share, distance, escapes, tm, t50, t99, tmax, team.distance, team.escapes);
  return 0;
}
