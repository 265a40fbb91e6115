# Exploration parameters of the navigator (issue 5): the exploration loop, frontier search and
# the strategies. Load into each navigator's private namespace. Defaults follow the paper
# (Kasperski et al. 2013, sec. V) where it gives a number. robot_id is the navigator's own param.

# Strategy: nearest_frontier | multiwave | multiwave_wait | minpos | local_utility | global_utility
# (or any pluginlib class name of base coop_explore::ExplorationStrategy, e.g. coop_explore/minpos).
strategy: minpos

# --- exploration loop ---
goal_distance_m: 3.0           # look for a new frontier when closer than this to the target (paper: 3 m)
recheck_period_s: 3.0          # repetitive rechecking: re-run the strategy this often (paper: 3 s)
min_decision_interval_s: 1.0   # never run the strategy more often (waiting, near the target)
team_state_timeout_s: 5.0      # ignore team states older than this: a silent robot stops claiming
only_exploring_teammates: true # only EXPLORING / WAITING teammates claim frontiers and share targets
blacklist_duration_s: 30.0     # a failed target blocks frontier cells near it for this long
blacklist_radius_m: 0.5        # ... within this radius of the failed target
max_target_failures: 3         # failures at one place after which it stays blacklisted
blacklist_failed_frontier: true  # a failed target also blocks the rest of its frontier for blacklist_duration_s (never for good)
target_reached_m: 0.5          # a target this close ...
target_reached_timeout_s: 10.0 # ... for this long that is still chosen counts as failed
target_change_tolerance_m: 0.5 # a new target this close to the current one keeps the current one
failure_patience_s: 10.0       # report FAILED only if the strategy keeps failing this long
finish_confirmation_s: 15.0    # no reachable frontier but unreachable ones (boxed in by teammates): wait this long before FINISHED
snap_radius_m: 0.6             # a robot/target on a blocked (inflated) cell starts from the nearest passable cell within this

# --- frontier search ---
min_frontier_size_m: 0.3       # frontiers shorter than this are specks and ignored (their unreachable frontier cells count: a doorway into an unseen room is no speck)
map_border_is_frontier: true   # free cells on the edge of the map count as frontier cells
frontier_connectivity: 8       # 4 or 8: how frontier cells join into frontiers

# --- strategies (local_utility, global_utility; after Burgard et al. 2005) ---
initial_utility: 1.0           # utility every frontier cell starts with
utility_radius_m: 5.0          # local: cells closer than this (straight line) to a shared target ...
utility_reduction: 1.0         # ... lose this much utility (global: the reduction at distance 0)
global_utility_scale_m: 5.0    # global: reduction / (1 + (travel distance / scale)^2), summed over targets
travel_cost_weight_per_m: 0.05 # score = utility - weight * travel distance (m)
