// scripts/bench planner: costmap build (full and incremental) and planning time on 1000^2 and
// 2000^2 cell maps of rooms and corridors at 0.05 m. Best of the repeats, in process CPU time
// (one core; other load on the machine inflates it little), the machine and load noted.
#include <algorithm>
#include <cstdio>
#include <random>

#include "bench_machine.h"
#include "coop_explore/navigator/costmap_builder.h"
#include "coop_explore/navigator/planner.h"

using namespace coop_explore;

namespace {

using bench::CpuMs;
double Ms(double t0) { return CpuMs() - t0; }

// A building: a grid of 8 m rooms with 1 m doors in every wall, and random clutter.
OccupancyGrid Building(int side, std::mt19937& rng) {
  GridGeometry g;
  g.width = g.height = side;
  OccupancyGrid grid(g, kFree);
  const int room = 160, door = 20;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const bool wall_x = x % room == 0 && (y % room) / door != 3;
      const bool wall_y = y % room == 0 && (x % room) / door != 5;
      if (wall_x || wall_y || x == side - 1 || y == side - 1) grid.at(x, y) = kOccupied;
    }
  std::uniform_int_distribution<int> pos(0, side - 1);
  for (int k = 0; k < side * side / 4000; ++k) {
    const int x = pos(rng), y = pos(rng);
    if (std::min(x, y) > 100 && std::max(x, y) < side - 100) grid.at(x, y) = kOccupied;  // corners stay clear
  }
  return grid;
}

}  // namespace

int main() {
  std::printf("{\"benchmark\": \"planner\", \"results\": [");
  bool first = true;
  for (int side : {1000, 2000}) {
    std::mt19937 rng(1);
    OccupancyGrid grid = Building(side, rng);
    const CostmapOptions costmap_options;
    double build_ms = 1e9;
    for (int rep = 0; rep < 3; ++rep) {
      const double t0 = CpuMs();
      const Costmap c = BuildCostmap(grid, costmap_options);
      build_ms = std::min(build_ms, Ms(t0));
      if (c.penalty.empty()) return 1;
    }
    // Incremental: a scan-sized patch (10 m x 10 m at one place) changes.
    CostmapBuilder builder(costmap_options);
    builder.update(grid);
    double incremental_ms = 1e9;
    for (int rep = 0; rep < 5; ++rep) {
      for (int y = 300; y < 500; ++y)
        for (int x = 300; x < 500; ++x)
          if ((x * 7 + y * 13 + rep) % 97 == 0) grid.at(x, y) = grid.at(x, y) == kFree ? kOccupied : kFree;
      const double t0 = CpuMs();
      builder.update(grid);
      incremental_ms = std::min(incremental_ms, Ms(t0));
    }
    const Costmap& costmap = builder.costmap();
    Planner planner{PlannerOptions{}};
    const double extent = side * 0.05;
    const Eigen::Vector2d start(4.0, 4.0), goal(extent - 4.5, extent - 4.5), near_goal(20.0, 12.0);
    double plan_ms = 1e9, near_ms = 1e9, length = 0.0;
    for (int rep = 0; rep < 5; ++rep) {
      double t0 = CpuMs();
      const Plan p = planner.plan(costmap, start, goal);
      plan_ms = std::min(plan_ms, Ms(t0));
      if (!p.ok() || p.goal_moved) { std::fprintf(stderr, "bad plan: %s\n", p.reason.c_str()); return 1; }
      length = p.length_m;
      t0 = CpuMs();
      if (!planner.plan(costmap, start, near_goal).ok()) return 1;
      near_ms = std::min(near_ms, Ms(t0));
    }
    // The full wavefront (every reachable cell), as a strategy's distance map needs it: a reused
    // Wavefront, costs and labels only (set_grid once per costmap, not included).
    const std::vector<uint16_t> penalty = planner.carvedPenalty(costmap, start, {});
    Wavefront wavefront;
    wavefront.setGrid(costmap.geometry, penalty);
    WavefrontOptions lean;
    lean.record_parents = false;
    lean.record_order = false;
    WavefrontResult w;
    double wave_ms = 1e9;
    for (int rep = 0; rep < 5; ++rep) {
      const double t0 = CpuMs();
      wavefront.compute({{costmap.geometry.worldToIndex(start), 0, 0}}, lean, &w);
      wave_ms = std::min(wave_ms, Ms(t0));
      if (!w.reached(costmap.geometry.worldToIndex(goal))) return 1;
    }
    std::printf("%s{\"cells\": %d, \"costmap_build_ms\": %.2f, \"costmap_incremental_10m_patch_ms\": %.2f, "
                "\"full_wavefront_ms\": %.2f, \"plan_corner_to_corner_ms\": %.2f, "
                "\"plan_corner_to_corner_length_m\": %.1f, \"plan_20m_ms\": %.2f}",
                first ? "" : ", ", side * side, build_ms, incremental_ms, wave_ms, plan_ms, length, near_ms);
    first = false;
  }
  std::printf("], \"machine\": {\"cpu\": \"%s\", \"load_1min\": %.2f, "
              "\"timing\": \"best of repeats, process CPU time, one core\"}}\n",
              bench::CpuModel().c_str(), bench::LoadAverage1Min());
  return 0;
}
