// scripts/bench strategies: decision time of every strategy with 5 robots on the largest world
// (worlds/moon.*, 0.05 m cells; a synthetic cluttered 80 m x 80 m map if it is missing), on
// partially explored maps. Per strategy: input_ms = BuildStrategyInput with the waves the
// strategy needs (own wave + frontier search + its extra waves), decide_ms = decide() on that
// input, total_ms = both (what the exploration loop spends per decision), with one
// StrategyWorkspace reused across the runs as the exploration loop reuses it; total_cpu_ms = the
// process CPU time of the same (what it costs on one core, whatever else runs); for strategies
// whose waves stop once the decision is certain (StrategyNeeds::until_decided),
// full_waves_total_cpu_ms = the same decision from full waves. Median of 5 runs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "bench_machine.h"
#include "coop_explore/navigator/strategies/builtin_strategies.h"

using namespace coop_explore;

namespace {

constexpr int kRuns = 5;

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
using bench::CpuMs;
double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The ground truth: 255 free, 0 wall, row 0 at the top.
struct World {
  std::string name;
  cv::Mat image;
  double resolution_m = 0.05;
  std::vector<Pose2D> starts;
};

World LoadWorld() {
  World w;
  const std::string dir = std::string(COOP_SOURCE_DIR) + "/worlds/";
  try {
    const YAML::Node yaml = YAML::LoadFile(dir + "moon.yaml");
    w.image = cv::imread(dir + yaml["image"].as<std::string>(), cv::IMREAD_GRAYSCALE);
    w.resolution_m = yaml["resolution"].as<double>();
    for (const auto& robot : yaml["robots"]) {
      const auto s = robot["start"].as<std::vector<double>>();
      w.starts.push_back({s.at(0), s.at(1), s.at(2)});
    }
    w.name = "moon";
  } catch (const std::exception&) {
    w.image.release();
  }
  if (w.image.empty() || w.starts.size() < 5) {
    // Synthetic: 1600 x 1600 cells, random walls, a free start corner.
    w = World();
    w.name = "synthetic";
    w.image = cv::Mat(1600, 1600, CV_8UC1, cv::Scalar(255));
    cv::rectangle(w.image, {0, 0}, {1599, 1599}, cv::Scalar(0), 4);
    std::mt19937 rng(1);
    for (int i = 0; i < 400; ++i) {
      const int x = rng() % 1600, y = rng() % 1600;
      cv::rectangle(w.image, {x, y}, {x + 10 + int(rng() % 120), y + 4 + int(rng() % 10)},
                    cv::Scalar(0), cv::FILLED);
    }
    cv::rectangle(w.image, {150, 1300}, {300, 1450}, cv::Scalar(255), cv::FILLED);
    for (int r = 0; r < 5; ++r) w.starts.push_back({10.0 + 1.2 * (r % 2), 10.0 + 1.2 * r, 0.0});
  }
  return w;
}

// Known = within known_radius_m of the first start (straight line); a costmap with cells
// lethal within 0.25 m of a wall and a penalty band of 0.6 m (as the navigator's defaults).
Costmap PartialCostmap(const World& w, double known_radius_m) {
  Costmap c;
  c.geometry.resolution_m = w.resolution_m;
  c.geometry.width = w.image.cols;
  c.geometry.height = w.image.rows;
  c.occupancy.assign(static_cast<size_t>(c.geometry.size()), kUnknown);
  c.penalty.assign(static_cast<size_t>(c.geometry.size()), kBlocked);
  cv::Mat distance;
  cv::distanceTransform(w.image > 127, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const Eigen::Vector2d centre = w.starts.front().translation();
  for (int row = 0; row < w.image.rows; ++row)
    for (int cx = 0; cx < w.image.cols; ++cx) {
      const int cy = w.image.rows - 1 - row;
      const int i = c.geometry.index(cx, cy);
      if ((c.geometry.cellToWorld(cx, cy) - centre).norm() > known_radius_m) continue;
      if (w.image.at<uint8_t>(row, cx) <= 127) {
        c.occupancy[i] = kOccupied;
        continue;
      }
      c.occupancy[i] = kFree;
      const double d = distance.at<float>(row, cx) * w.resolution_m;
      if (d < 0.2525) continue;
      c.penalty[i] = static_cast<uint16_t>(std::max(0.0, 300.0 * (1.0 - (d - 0.2525) / 0.6)));
    }
  return c;
}

std::string Machine() {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "{\"cpu\": \"%s\", \"cores\": %u, \"load_1min\": %.2f}",
                bench::CpuModel().c_str(), std::thread::hardware_concurrency(),
                bench::LoadAverage1Min());
  return buffer;
}

}  // namespace

int main() {
  const World world = LoadWorld();
  std::printf("{\"benchmark\": \"strategies\", \"world\": \"%s\", \"cells\": %d, "
              "\"resolution_m\": %.3f, \"robots\": 5, \"runs\": %d, \"machine\": %s, "
              "\"scenarios\": [",
              world.name.c_str(), world.image.cols * world.image.rows, world.resolution_m, kRuns,
              Machine().c_str());
  struct Scenario {
    const char* name;
    double known_radius_m;
    bool spread;
  };
  const Scenario scenarios[] = {{"starts_known_40m", 40.0, false},
                                {"spread_known_40m", 40.0, true},
                                {"spread_known_80m", 80.0, true}};
  bool first_scenario = true;
  for (const Scenario& scenario : scenarios) {
    const Costmap costmap = PartialCostmap(world, scenario.known_radius_m);
    std::vector<Pose2D> poses = world.starts;
    if (scenario.spread) {
      // Five random passable known cells (seeded), as in mid-exploration.
      std::mt19937 rng(2);
      std::vector<int> passable;
      for (int i = 0; i < costmap.geometry.size(); ++i)
        if (costmap.isPassable(i)) passable.push_back(i);
      for (Pose2D& p : poses) {
        const Eigen::Vector2d x = costmap.geometry.indexToWorld(passable[rng() % passable.size()]);
        p = {x.x(), x.y(), 0.0};
      }
    }
    // Robot 0 decides; the others are its team, each with a shared target at a frontier of its own.
    StrategyInputOptions options;
    std::vector<TeamMemberState> team;
    for (int r = 1; r < 5; ++r) {
      TeamMemberState m;
      m.robot_id = r;
      m.pose = poses[r];
      m.status = robot_status::kExploring;
      const StrategyInput own = BuildStrategyInput(costmap, r, poses[r], {}, 0.0, {}, options);
      m.has_target = !own.frontiers.empty();
      if (m.has_target)
        m.target = costmap.geometry.indexToWorld(
            own.frontiers[std::min<size_t>(r, own.frontiers.size() - 1)].closest_cell);
      team.push_back(m);
    }
    std::vector<double> search_ms, search_cpu_ms;
    StrategyInput plain;
    StrategyWorkspace workspace;
    for (int run = 0; run < kRuns; ++run) {
      const double c0 = CpuMs();
      const auto t0 = std::chrono::steady_clock::now();
      plain = BuildStrategyInput(costmap, 0, poses[0], team, 0.0, {}, options, {}, &workspace);
      search_ms.push_back(Ms(t0));
      search_cpu_ms.push_back(CpuMs() - c0);
    }
    int reachable = 0, known = 0;
    for (int i = 0; i < costmap.geometry.size(); ++i) {
      known += !costmap.isUnknown(i);
      reachable += costmap.isPassable(i);
    }
    std::printf("%s{\"name\": \"%s\", \"known_cells\": %d, \"passable_cells\": %d, "
                "\"frontiers\": %zu, \"frontier_cells\": %d, \"frontier_search_ms\": %.1f, "
                "\"frontier_search_cpu_ms\": %.1f, "
                "\"strategies\": [",
                first_scenario ? "" : ", ", scenario.name, known, reachable,
                plain.frontiers.size(), plain.frontier_cell_count, Median(search_ms),
                Median(search_cpu_ms));
    first_scenario = false;
    bool first = true;
    for (const std::string& name : BuiltinStrategyNames()) {
      std::unique_ptr<ExplorationStrategy> strategy = CreateStrategy(name);
      strategy->configure(StrategyOptions());
      std::vector<double> input_ms, decide_ms, total_ms, cpu_ms;
      StrategyDecision decision;
      StrategyWorkspace workspace;
      for (int run = 0; run < kRuns; ++run) {
        const double c0 = CpuMs();
        const auto t0 = std::chrono::steady_clock::now();
        const StrategyInput input = BuildStrategyInput(costmap, 0, poses[0], team, 0.0,
                                                       strategy->needs(), options, {}, &workspace);
        const double built = Ms(t0);
        const auto t1 = std::chrono::steady_clock::now();
        decision = strategy->decide(input);
        const double decided = Ms(t1);
        input_ms.push_back(built);
        decide_ms.push_back(decided);
        total_ms.push_back(built + decided);
        cpu_ms.push_back(CpuMs() - c0);
      }
      // The same decision with waves that run to their full extent (no branch and bound).
      std::vector<double> full_cpu_ms;
      StrategyNeeds full_needs = strategy->needs();
      if (full_needs.until_decided) {
        full_needs.until_decided = false;
        for (int run = 0; run < kRuns; ++run) {
          const double c0 = CpuMs();
          const StrategyInput input = BuildStrategyInput(costmap, 0, poses[0], team, 0.0,
                                                         full_needs, options, {}, &workspace);
          if (strategy->decide(input).target_cell != decision.target_cell) return 1;
          full_cpu_ms.push_back(CpuMs() - c0);
        }
      }
      static const char* kKinds[] = {"target", "wait", "finished", "failed"};
      std::printf("%s{\"name\": \"%s\", \"input_ms\": %.1f, \"decide_ms\": %.2f, "
                  "\"total_ms\": %.1f, \"total_cpu_ms\": %.1f, ",
                  first ? "" : ", ", name.c_str(), Median(input_ms), Median(decide_ms),
                  Median(total_ms), Median(cpu_ms));
      if (!full_cpu_ms.empty())
        std::printf("\"full_waves_total_cpu_ms\": %.1f, ", Median(full_cpu_ms));
      std::printf("\"decision\": \"%s\", \"target_cell\": %d, \"reason\": \"%s\"}",
                  kKinds[static_cast<int>(decision.kind)], decision.target_cell,
                  decision.reason.c_str());
      first = false;
    }
    std::printf("]}");
  }
  std::printf("]}\n");
  return 0;
}
