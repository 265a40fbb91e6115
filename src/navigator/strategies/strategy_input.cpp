#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include "coop_explore/navigator/strategies/builtin_strategies.h"
#include "coop_explore/navigator/strategies/strategy.h"

namespace coop_explore {
namespace {

// A wave on the grid prepared in `wavefront` into *result: costs (and labels if asked) only.
// `settle_bounds`: empty or one per settle cell (WavefrontOptions::settle_bounds).
// `stop_before`: WavefrontOptions::stop_before.
void Wave(Wavefront* wavefront, const std::vector<WavefrontSource>& sources,
          const std::vector<int>& settle_cells, uint32_t max_cost, WavefrontResult* result,
          bool labels = false, const std::vector<uint32_t>& settle_bounds = {},
          std::function<bool(uint64_t)> stop_before = {}) {
  WavefrontOptions options;
  options.stop_before = std::move(stop_before);
  options.record_parents = false;
  options.record_order = false;
  options.record_labels = labels;
  options.max_cost = max_cost;
  options.settle_cells = settle_cells;
  options.settle_bounds = settle_bounds;
  // Only these waves write into the workspace's results: each resets what the last one settled.
  wavefront->recompute(sources, options, result);
}

// Each flattened frontier cell's value in a per-grid-cell array.
template <typename T>
std::vector<T> AtFrontierCells(const StrategyInput& in, const std::vector<T>& grid_values) {
  std::vector<T> values;
  values.reserve(static_cast<size_t>(in.frontier_cell_count));
  for (const Frontier& f : in.frontiers)
    for (const int cell : f.cells) values.push_back(grid_values[static_cast<size_t>(cell)]);
  return values;
}

bool Blacklisted(const GridGeometry& g, const std::vector<BlacklistedPoint>& blacklist, int cell) {
  const Eigen::Vector2d p = g.indexToWorld(cell);
  for (const BlacklistedPoint& b : blacklist)
    if ((p - b.point).norm() <= b.radius_m) return true;
  return false;
}

// Removes frontier cells near blacklisted points; keeps the remaining order and fixes the
// derived fields. Returns how many cells were removed.
int ApplyBlacklist(const GridGeometry& g, const std::vector<BlacklistedPoint>& blacklist,
                   const WavefrontResult& own, std::vector<Frontier>* frontiers) {
  if (blacklist.empty()) return 0;
  int removed = 0;
  std::vector<Frontier> kept;
  for (Frontier& f : *frontiers) {
    const size_t before = f.cells.size();
    f.cells.erase(std::remove_if(f.cells.begin(), f.cells.end(),
                                 [&](int cell) { return Blacklisted(g, blacklist, cell); }),
                  f.cells.end());
    removed += static_cast<int>(before - f.cells.size());
    if (f.cells.empty()) continue;
    if (f.cells.size() != before) {
      f.closest_cell = f.cells.front();
      f.travel_cost = own.cost[static_cast<size_t>(f.closest_cell)];
      f.travel_distance_m = own.costToMetres(f.travel_cost);
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (const int cell : f.cells) sum += g.indexToWorld(cell);
      f.centroid = sum / static_cast<double>(f.cells.size());
    }
    kept.push_back(std::move(f));
  }
  std::sort(kept.begin(), kept.end(), [](const Frontier& a, const Frontier& b) {
    return a.travel_cost != b.travel_cost ? a.travel_cost < b.travel_cost
                                          : a.closest_cell < b.closest_cell;
  });
  *frontiers = std::move(kept);
  return removed;
}

// A source of a wave of several team members at once, costs only: a member's source costs 1 more
// when its id is larger than this robot's, so a member is CloserThanThisRobot to a cell exactly
// when the wave arrives there at a cost <= this robot's (costs are integers).
WavefrontSource ClaimSource(int cell, int member_id, int robot_id) {
  return {cell, member_id, member_id > robot_id ? 1u : 0u};
}

// MinPos's rank of every frontier (needs.until_decided, no frontier of rank 0 found).
// A member is closer than this robot to a frontier when it is closer to some cell of this robot's
// least-cost path to the frontier's closest cell: from there on it can follow that path, which
// costs it what it costs this robot. A small wave from each member (out to a little beyond this
// robot) finds such cells for a team that stands together, as at the start; only for the frontiers
// it settles nothing about does a member need its wave up to the frontiers' travel costs.
// Sets in->frontier_ranks and counts the waves of the second kind in in->full_team_waves.
void RankFrontiers(const std::vector<int>& team_cells, StrategyWorkspace* ws, StrategyInput* out) {
  const StrategyInput& in = *out;
  constexpr uint32_t kNearCap = 100 * kStraightStep;    // 5 m at 0.05 m cells
  constexpr uint32_t kNearMargin = 20 * kStraightStep;  // 1 m
  const WavefrontResult& own = ws->own;
  WavefrontResult& other = ws->other;
  std::vector<std::vector<int>> paths;
  paths.reserve(in.frontiers.size());
  for (const Frontier& f : in.frontiers) paths.push_back(ws->wavefront.pathTo(own, f.closest_cell));
  std::vector<int> ranks(in.frontiers.size(), 0);
  for (size_t i = 0; i < in.team.size(); ++i) {
    if (team_cells[i] < 0) continue;
    const int id = in.team[i].robot_id;
    const uint32_t to_member = own.cost[static_cast<size_t>(team_cells[i])];
    Wave(&ws->wavefront, {{team_cells[i], id, 0}}, {}, std::min(to_member, kNearCap) + kNearMargin,
         &other);
    std::vector<uint8_t> closer(in.frontiers.size(), 0);
    std::vector<int> open_cells;  // of the frontiers the near wave does not decide
    std::vector<uint32_t> open_bounds;
    uint32_t open_bound = 0;
    for (size_t f = 0; f < in.frontiers.size(); ++f) {
      for (const int q : paths[f]) {
        const uint32_t theirs = other.cost[static_cast<size_t>(q)];
        if (theirs != kUnreached &&
            CloserThanThisRobot(theirs, id, own.cost[static_cast<size_t>(q)], in.robot_id)) {
          closer[f] = 1;
          break;
        }
      }
      if (closer[f]) continue;
      const Frontier& frontier = in.frontiers[f];
      open_cells.insert(open_cells.end(), frontier.cells.begin(), frontier.cells.end());
      open_bounds.insert(open_bounds.end(), frontier.cells.size(), frontier.travel_cost);
      open_bound = std::max(open_bound, frontier.travel_cost);
    }
    if (!open_cells.empty()) {
      ++out->full_team_waves;
      Wave(&ws->wavefront, {{team_cells[i], id, 0}}, open_cells, open_bound, &other, false,
           open_bounds);
      for (size_t f = 0; f < in.frontiers.size(); ++f)
        for (size_t k = 0; k < in.frontiers[f].cells.size() && !closer[f]; ++k)
          closer[f] = CloserThanThisRobot(other.cost[static_cast<size_t>(in.frontiers[f].cells[k])],
                                          id, in.frontiers[f].travel_cost, in.robot_id);
    }
    for (size_t f = 0; f < ranks.size(); ++f) ranks[f] += closer[f];
  }
  out->frontier_ranks = std::move(ranks);
}

}  // namespace

int StrategyInput::cellAt(int flat_index) const {
  auto it = std::upper_bound(frontiers.begin(), frontiers.end(), flat_index,
                             [](int index, const Frontier& f) { return index < f.first; });
  if (it == frontiers.begin()) return -1;
  --it;
  const int k = flat_index - it->first;
  return k < static_cast<int>(it->cells.size()) ? it->cells[static_cast<size_t>(k)] : -1;
}

int SnapToPassable(const Costmap& costmap, const Eigen::Vector2d& point, double radius_m) {
  const GridGeometry& g = costmap.geometry;
  if (!point.allFinite() || g.size() == 0) return -1;
  const int direct = g.worldToIndex(point);
  if (direct >= 0 && costmap.isPassable(direct)) return direct;
  const Eigen::Vector2i centre = g.worldToCell(point);
  const int r = static_cast<int>(std::ceil(radius_m / g.resolution_m));
  int best = -1;
  double best_d2 = radius_m * radius_m * (1.0 + 1e-12);  // radius inclusive
  // Rows and cells by increasing index, so strict < keeps the smaller index on ties.
  for (int cy = std::max(0, centre.y() - r); cy <= std::min(g.height - 1, centre.y() + r); ++cy)
    for (int cx = std::max(0, centre.x() - r); cx <= std::min(g.width - 1, centre.x() + r); ++cx) {
      const int cell = g.index(cx, cy);
      if (!costmap.isPassable(cell)) continue;
      const double d2 = (g.cellToWorld(cx, cy) - point).squaredNorm();
      if (d2 < best_d2 || (best < 0 && d2 == best_d2)) {
        best_d2 = d2;
        best = cell;
      }
    }
  return best;
}

StrategyInput BuildStrategyInput(const Costmap& costmap, int robot_id, const Pose2D& pose,
                                 const std::vector<TeamMemberState>& team, double now_s,
                                 const StrategyNeeds& needs, const StrategyInputOptions& options,
                                 const std::vector<BlacklistedPoint>& blacklist,
                                 StrategyWorkspace* workspace) {
  StrategyInput in;
  in.costmap = &costmap;
  in.robot_id = robot_id;
  in.pose = pose;
  in.team = team;
  in.now_s = now_s;
  in.resolution_m = costmap.geometry.resolution_m;
  in.robot_cell = SnapToPassable(costmap, pose.translation(), options.snap_radius_m);
  if (in.robot_cell < 0) return in;

  StrategyWorkspace local;
  StrategyWorkspace& ws = workspace != nullptr ? *workspace : local;
  ws.wavefront.setGrid(costmap.geometry, costmap.penalty);
  // The frontier cells are known before the own wave runs (the cells it would reach are the
  // passable cells connected to the robot, found by a fill several times cheaper than the
  // wave), so the own wave stops once it has settled them all, not at the far end of the map.
  ws.wavefront.markReachable(in.robot_cell, &ws.reachable);
  const std::vector<int> candidates =
      FindFrontierCells(costmap, ws.reachable, options.frontier_search.map_border_is_frontier);
  const WavefrontResult& own = ws.own;
  std::vector<std::vector<int>> groups =
      ConnectFrontierCells(costmap, candidates, options.frontier_search);
  if (candidates.empty()) {
    ws.own.geometry = costmap.geometry;  // no frontier cell to group: the wave is not read
  } else if (needs.all_frontier_costs) {
    Wave(&ws.wavefront, {{in.robot_cell, robot_id, 0}}, candidates, kUnreached - 1, &ws.own);
  } else {
    // Only the first frontier: the wave stops once every cell cheaper than some frontier cell
    // that counts (in a frontier, not blacklisted) is settled. That cell's frontier is then the
    // first, with its closest cell (least cost, then index) and cost exact.
    std::vector<int> counted;
    for (const std::vector<int>& cells : groups)
      for (const int cell : cells)
        if (!Blacklisted(costmap.geometry, blacklist, cell)) counted.push_back(cell);
    const auto reached_one = [&](uint64_t bound) {
      for (const int cell : counted)
        if (ws.own.cost[static_cast<size_t>(cell)] < bound) return true;
      return false;
    };
    if (!counted.empty())
      Wave(&ws.wavefront, {{in.robot_cell, robot_id, 0}}, counted, kUnreached - 1, &ws.own, false,
           {}, reached_one);
    else
      Wave(&ws.wavefront, {{in.robot_cell, robot_id, 0}}, candidates, kUnreached - 1, &ws.own);
  }
  in.frontiers = OrderFrontiers(costmap, own, std::move(groups));
  in.blacklisted_cell_count = ApplyBlacklist(costmap.geometry, blacklist, own, &in.frontiers);
  int first = 0;
  for (Frontier& f : in.frontiers) {
    f.first = first;
    first += static_cast<int>(f.cells.size());
  }
  in.frontier_cell_count = first;
  in.own_cost = AtFrontierCells(in, own.cost);
  if (in.frontiers.empty()) {  // nothing for the other waves to measure
    if (in.blacklisted_cell_count == 0)
      for (int cell = 0; cell < costmap.geometry.size(); ++cell)
        if (!ws.reachable[static_cast<size_t>(cell)] &&
            IsFrontierCell(costmap, cell, options.frontier_search.map_border_is_frontier))
          ++in.unreachable_frontier_cell_count;
    return in;
  }

  std::vector<int> team_cells(team.size(), -1);
  for (size_t i = 0; i < team.size(); ++i)
    team_cells[i] = SnapToPassable(costmap, team[i].pose.translation(), options.snap_radius_m);
  // The other waves are read at the frontier cells only: each stops once it has settled them all.
  std::vector<int> frontier_cells;
  frontier_cells.reserve(static_cast<size_t>(in.frontier_cell_count));
  for (const Frontier& f : in.frontiers)
    frontier_cells.insert(frontier_cells.end(), f.cells.begin(), f.cells.end());
  WavefrontResult& other = ws.other;

  if (needs.multiwave) {
    // Sources by robot id, so every robot of the team computes the same partition (equal travel:
    // the smaller id). A WAITING teammate claims no region: it pursues no frontier, and if it
    // did, two robots could each leave the last frontiers to the other and wait forever (one of
    // them has it blacklisted, or it lies under the other's body).
    //
    // The MultiWave's owner of a cell is, among the sources of least travel cost to it, the one
    // listed first (wavefront.h), i.e. the smallest robot id; the own cost is known from the own
    // wave, so only the teammates' wave runs (a multi-source wave of the teammates alone), and
    // only as far as it can still beat the own cost of a frontier cell: a cell it has not
    // reached by then is this robot's.
    std::vector<std::pair<int, int>> robots;
    for (size_t i = 0; i < team.size(); ++i)
      if (team_cells[i] >= 0 && team[i].status != robot_status::kWaiting)
        robots.emplace_back(team[i].robot_id, team_cells[i]);
    std::sort(robots.begin(), robots.end());
    in.multiwave_owner.assign(static_cast<size_t>(in.frontier_cell_count), robot_id);
    if (!robots.empty() && !needs.until_decided) {
      // The owners: a labelled wave.
      std::vector<WavefrontSource> sources;
      for (const auto& [id, cell] : robots) sources.push_back({cell, id, 0});
      const bool multi = sources.size() > 1;
      Wave(&ws.wavefront, sources, frontier_cells, kUnreached - 1, &other, multi, in.own_cost);
      for (int j = 0; j < in.frontier_cell_count; ++j) {
        const size_t cell = static_cast<size_t>(frontier_cells[static_cast<size_t>(j)]);
        const uint32_t theirs = other.cost[cell], mine = in.own_cost[static_cast<size_t>(j)];
        if (theirs == kUnreached) continue;
        const int owner = multi ? other.label[cell] : sources.front().label;
        if (CloserThanThisRobot(theirs, owner, mine, robot_id))
          in.multiwave_owner[static_cast<size_t>(j)] = owner;
      }
    } else if (!robots.empty()) {
      // The decision needs only which cells are this robot's: a wave of costs only, which stops
      // once MultiWave's choice is certain.
      std::vector<WavefrontSource> sources;
      for (const auto& [id, cell] : robots) sources.push_back(ClaimSource(cell, id, robot_id));
      std::vector<int> by_own_cost(frontier_cells.size());  // the order MultiWave tries cells in
      std::iota(by_own_cost.begin(), by_own_cost.end(), 0);
      std::sort(by_own_cost.begin(), by_own_cost.end(), [&](int a, int b) {
        return in.own_cost[a] != in.own_cost[b] ? in.own_cost[a] < in.own_cost[b]
                                                : frontier_cells[a] < frontier_cells[b];
      });
      // Once every cell cheaper than `bound` is settled, a frontier cell of own cost below it
      // that no teammate claims is this robot's: the first such cell is MultiWave's choice.
      size_t next = 0;
      const auto decided = [&](uint64_t bound) {
        for (; next < by_own_cost.size() && in.own_cost[by_own_cost[next]] < bound; ++next) {
          const size_t j = static_cast<size_t>(by_own_cost[next]);
          if (other.cost[static_cast<size_t>(frontier_cells[j])] > in.own_cost[j]) return true;
        }
        return false;
      };
      Wave(&ws.wavefront, sources, frontier_cells, kUnreached - 1, &other, false, in.own_cost,
           decided);
      for (int j = 0; j < in.frontier_cell_count; ++j)
        if (other.cost[static_cast<size_t>(frontier_cells[static_cast<size_t>(j)])] <=
            in.own_cost[static_cast<size_t>(j)])
          in.multiwave_owner[static_cast<size_t>(j)] = kAnotherRobot;
    }
  }
  const std::vector<uint32_t> unreached(static_cast<size_t>(in.frontier_cell_count), kUnreached);
  if (needs.team_waves) {
    // A team member only counts at a frontier it is at least as close to as this robot, so its
    // wave need not settle a frontier's cells beyond the frontier's travel cost, nor any cell
    // beyond the largest one (cells beyond stay kUnreached).
    uint32_t bound = 0;
    std::vector<uint32_t> cell_bounds;
    cell_bounds.reserve(frontier_cells.size());
    for (const Frontier& f : in.frontiers) {
      bound = std::max(bound, f.travel_cost);
      cell_bounds.insert(cell_bounds.end(), f.cells.size(), f.travel_cost);
    }
    if (needs.until_decided && !ws.team_was_closer_everywhere) {
      // MinPos's answer, if some frontier has rank 0, is the first such: one wave from all
      // members together (ClaimSource) finds it.
      std::vector<WavefrontSource> sources;
      for (size_t i = 0; i < team.size(); ++i)
        if (team_cells[i] >= 0) sources.push_back(ClaimSource(team_cells[i], team[i].robot_id, robot_id));
      // Read once every cell of cost <= the frontier's travel_cost is settled.
      const auto claimed = [&](const Frontier& f) {
        for (const int cell : f.cells)
          if (other.cost[static_cast<size_t>(cell)] <= f.travel_cost) return true;
        return false;
      };
      size_t next = 0;  // the frontiers before it are claimed
      const auto first_unclaimed = [&](uint64_t settled_below) {
        for (; next < in.frontiers.size() && in.frontiers[next].travel_cost < settled_below; ++next)
          if (!claimed(in.frontiers[next])) return true;
        return false;
      };
      if (!sources.empty()) {
        Wave(&ws.wavefront, sources, frontier_cells, bound, &other, false, cell_bounds,
             first_unclaimed);
        // After the stop `next` is unclaimed; a wave that ran out has settled every cell read.
        while (next < in.frontiers.size() && claimed(in.frontiers[next])) ++next;
      }
      if (next < in.frontiers.size()) in.rank_zero_frontier = static_cast<int>(next);
    }
    if (needs.until_decided && in.rank_zero_frontier < 0) {
      RankFrontiers(team_cells, &ws, &in);
    } else {
      for (size_t i = 0; i < team.size() && in.rank_zero_frontier < 0; ++i) {
        if (team_cells[i] < 0) {
          in.team_cost.push_back(unreached);
          continue;
        }
        Wave(&ws.wavefront, {{team_cells[i], team[i].robot_id, 0}}, frontier_cells, bound, &other,
             false, cell_bounds);
        in.team_cost.push_back(AtFrontierCells(in, other.cost));
        ++in.full_team_waves;
      }
    }
    if (needs.until_decided) {
      // Some frontier with no member closer than this robot?
      const bool rank_zero = in.rank_zero_frontier >= 0 ||
                             std::find(in.frontier_ranks.begin(), in.frontier_ranks.end(), 0) !=
                                 in.frontier_ranks.end();
      ws.team_was_closer_everywhere = !rank_zero;
    }
  }
  if (needs.target_waves) {
    for (const TeamMemberState& member : team)
      in.target_start_cells.push_back(
          member.has_target ? SnapToPassable(costmap, member.target, options.snap_radius_m) : -1);
    // The cells the strategy needs target costs at (all, unless it says fewer): each target wave
    // stops once it has settled them, heading for their bounding box.
    WavefrontOptions wave;
    wave.settle_cells = frontier_cells;
    wave.record_parents = false;
    wave.record_order = false;
    wave.record_labels = false;
    if (needs.until_decided && needs.target_cells) {
      in.target_cost_cells = needs.target_cells(in);
      if (in.target_cost_cells.size() != frontier_cells.size()) in.target_cost_cells.clear();
    }
    if (!in.target_cost_cells.empty()) {
      wave.settle_cells.clear();
      const GridGeometry& g = costmap.geometry;
      for (size_t j = 0; j < frontier_cells.size(); ++j) {
        if (!in.target_cost_cells[j]) continue;
        const int cell = frontier_cells[j];
        wave.settle_cells.push_back(cell);
        const int x = g.cellX(cell), y = g.cellY(cell);
        if (wave.goal_box.empty()) wave.goal_box = {x, y, x, y};
        wave.goal_box = {std::min(wave.goal_box.min_x, x), std::min(wave.goal_box.min_y, y),
                         std::max(wave.goal_box.max_x, x), std::max(wave.goal_box.max_y, y)};
      }
    }
    for (size_t i = 0; i < team.size(); ++i) {
      const int cell = in.target_start_cells[i];
      const size_t same = static_cast<size_t>(
          std::find(in.target_start_cells.begin(), in.target_start_cells.end(), cell) -
          in.target_start_cells.begin());
      if (cell < 0 || wave.settle_cells.empty()) {
        in.target_cost.push_back(unreached);
      } else if (same < i) {  // two members share a target cell: one wave
        in.target_cost.push_back(in.target_cost[same]);
      } else {
        ws.wavefront.recompute({{cell, team[i].robot_id, 0}}, wave, &other);
        in.target_cost.push_back(AtFrontierCells(in, other.cost));
        if (!in.target_cost_cells.empty())  // beyond the cells asked for: not computed
          for (size_t j = 0; j < frontier_cells.size(); ++j)
            if (!in.target_cost_cells[j]) in.target_cost.back()[j] = kUnreached;
      }
    }
  }
  return in;
}

std::vector<std::string> StrategyOptions::Validate() const {
  std::vector<std::string> problems;
  const auto check = [&](bool ok, const std::string& name, double value, const char* rule) {
    if (!ok) problems.push_back(name + " must be " + rule + " (got " + std::to_string(value) + ")");
  };
  check(std::isfinite(initial_utility), "initial_utility", initial_utility, "finite");
  check(utility_radius_m > 0.0 && std::isfinite(utility_radius_m), "utility_radius_m",
        utility_radius_m, "> 0");
  check(utility_reduction >= 0.0 && std::isfinite(utility_reduction), "utility_reduction",
        utility_reduction, ">= 0");
  check(global_utility_scale_m > 0.0 && std::isfinite(global_utility_scale_m),
        "global_utility_scale_m", global_utility_scale_m, "> 0");
  check(travel_cost_weight_per_m >= 0.0 && std::isfinite(travel_cost_weight_per_m),
        "travel_cost_weight_per_m", travel_cost_weight_per_m, ">= 0");
  return problems;
}

}  // namespace coop_explore
