#ifndef COOP_EXPLORE_NAVIGATOR_NAVIGATOR_OPTIONS_H_
#define COOP_EXPLORE_NAVIGATOR_NAVIGATOR_OPTIONS_H_

#include <string>
#include <vector>

#include "coop_explore/navigator/costmap_builder.h"
#include "coop_explore/navigator/navigation.h"

namespace coop_explore {

// Everything the navigator node is configured with (config/navigator.yaml, private namespace),
// besides robot_id, starts, strategy and the exploration parameters (config/exploration.yaml).
struct NavigatorOptions {
  // Control cycle: pose lookup, navigation update and `cmd` (the operator stops without cmd).
  double control_rate_hz = 10.0;
  // `state` (RobotState) publication rate.
  double state_rate_hz = 4.0;
  // The exploration loop is updated this often (it decides itself when to re-run the strategy).
  double exploration_period_s = 0.5;
  // Team states older than this are not used to carve other robots out of the costmap.
  double team_state_timeout_s = 5.0;
  // Occupied map cells this close to a start pose (the own one too), a teammate's latest fresh
  // position or the own position are a robot's body as a teammate's laser saw it, not an
  // obstacle: they are cleared before the costmap is built (0: off). Default:
  // the Pioneer 3-AT's circumscribed radius 0.40 m plus a cell.
  double teammate_body_radius_m = 0.45;
  // A teammate on the move that has stayed within 0.3 m of one place for this long (stuck, or
  // yielding with nowhere to go) is planned around like one with right of way: a robot that
  // waits for it to clear the way would wait for ever (0: off).
  double stationary_teammate_s = 10.0;
  // A robot pose (tf) older than this stops the robot.
  double pose_timeout_s = 1.0;
  // Frames: map; empty base_frame = "robot_<robot_id>/base_link".
  std::string map_frame = "map";
  std::string base_frame;
  // Start exploring at once (as if an explore goal had been sent with the `strategy` parameter).
  bool explore_on_start = false;
  // Strategy used by an explore goal that names none (a built-in name or a pluginlib class).
  std::string strategy = "nearest_frontier";

  CostmapOptions costmap;
  NavigationOptions navigation;

  std::vector<std::string> Validate() const;
};

// Calls visit(name, field) for every parameter of config/navigator.yaml (field: double&, int&,
// bool& or std::string&), so the node and the config test read the same list.
template <typename Visitor>
void VisitParameters(NavigatorOptions& o, Visitor&& visit) {
  visit("control_rate_hz", o.control_rate_hz);
  visit("state_rate_hz", o.state_rate_hz);
  visit("exploration_period_s", o.exploration_period_s);
  visit("team_state_timeout_s", o.team_state_timeout_s);
  visit("teammate_body_radius_m", o.teammate_body_radius_m);
  visit("stationary_teammate_s", o.stationary_teammate_s);
  visit("pose_timeout_s", o.pose_timeout_s);
  visit("map_frame", o.map_frame);
  visit("base_frame", o.base_frame);
  visit("explore_on_start", o.explore_on_start);
  CostmapOptions& c = o.costmap;
  visit("inscribed_radius_m", c.inscribed_radius_m);
  visit("lethal_margin_m", c.lethal_margin_m);
  visit("penalty_band_m", c.penalty_band_m);
  visit("max_band_penalty", c.max_band_penalty);
  visit("occupied_threshold", c.occupied_threshold);
  visit("costmap_tile_size_cells", c.tile_size_cells);
  visit("costmap_full_rebuild_fraction", c.full_rebuild_fraction);
  NavigationOptions& n = o.navigation;
  visit("replan_period_s", n.replan_period_s);
  visit("blocked_check_distance_m", n.blocked_check_distance_m);
  visit("progress_timeout_s", n.progress_timeout_s);
  visit("min_progress_m", n.min_progress_m);
  visit("recovery_duration_s", n.recovery_duration_s);
  visit("recovery_backoff_fraction", n.recovery_backoff_fraction);
  visit("max_recoveries", n.max_recoveries);
  visit("recovery_half_width_m", n.recovery_half_width_m);
  visit("yield_after_s", n.yield_after_s);
  visit("yield_radius_m", n.yield_radius_m);
  visit("yield_clearance_m", n.yield_clearance_m);
  visit("yield_search_m", n.yield_search_m);
  visit("yield_max_s", n.yield_max_s);
  visit("max_yields", n.max_yields);
  visit("yield_stall_s", n.yield_stall_s);
  visit("give_way_hold_s", n.give_way_hold_s);
  visit("departure_clearance_m", n.departure_clearance_m);
  visit("departure_max_wait_s", n.departure_max_wait_s);
  visit("narrow_penalty", n.narrow_penalty);
  visit("narrow_lookahead_m", n.narrow_lookahead_m);
  visit("parking_clearance_m", n.parking.clearance_m);
  visit("parking_search_m", n.parking.search_m);
  PlannerOptions& p = n.planner;
  visit("robot_clearance_radius_m", p.robot_clearance_radius_m);
  visit("team_clearance_radius_m", p.team_clearance_radius_m);
  visit("carved_penalty", p.carved_penalty);
  visit("teammate_penalty_radius_m", p.teammate_penalty_radius_m);
  visit("teammate_penalty", p.teammate_penalty);
  visit("goal_search_radius_m", p.goal_search_radius_m);
  FollowerOptions& f = n.follower;
  visit("max_linear_velocity_mps", f.max_linear_velocity_mps);
  visit("max_angular_velocity_rps", f.max_angular_velocity_rps);
  visit("cruise_velocity_fraction", f.cruise_velocity_fraction);
  visit("lookahead_m", f.lookahead_m);
  visit("turn_gain_per_s", f.turn_gain_per_s);
  visit("turn_in_place_angle_rad", f.turn_in_place_angle_rad);
  visit("slowdown_distance_m", f.slowdown_distance_m);
  visit("min_velocity_fraction", f.min_velocity_fraction);
  visit("goal_tolerance_m", f.goal_tolerance_m);
  visit("yaw_tolerance_rad", f.yaw_tolerance_rad);
  visit("final_approach_distance_m", f.final_approach_distance_m);
  visit("projection_window_m", f.projection_window_m);
  visit("narrow_turn_in_place_angle_rad", f.narrow_turn_in_place_angle_rad);
  visit("narrow_velocity_fraction", f.narrow_velocity_fraction);
  visit("narrow_carrot_m", f.narrow_lookahead_m);
}

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_NAVIGATOR_OPTIONS_H_
