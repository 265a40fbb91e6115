# Navigator parameters (issue 4): costmap, planner, path follower, goal handling. Loaded into each
# navigator's private namespace (robot_<id>/navigator). Defaults: Pioneer 3-AT (0.626 x 0.505 m,
# |v| <= 0.75 m/s, |w| <= 90 deg/s). robot_id, starts and strategy are given by the launch file;
# the exploration loop's parameters are in config/exploration.yaml (same private namespace).

# --- node ---
control_rate_hz: 10.0          # control cycle: pose, navigation update, cmd to the operator (Hz, sim time)
state_rate_hz: 4.0             # RobotState publication rate (Hz)
exploration_period_s: 0.5      # exploration loop update period (the loop decides when to re-run the strategy)
team_state_timeout_s: 5.0      # other robots heard from within this are carved out of the costmap when planning
teammate_body_radius_m: 0.45   # occupied map cells this close to a start pose, a teammate's fresh position or the own one are a robot's body: cleared (0: off); a parked (FINISHED / FAILED) teammate's disk is marked occupied instead; frontier cells this close to any robot are no exploration target (the robot turns on the spot to face its own ones when it would wait or finish)
stationary_teammate_s: 10.0    # a teammate on the move that stayed within 0.3 m of one place this long (stuck, or yielding with nowhere to go) is planned around like one with right of way (0: off)
pose_timeout_s: 1.0            # a map -> base_link transform older than this stops the robot
map_frame: map                 # the team's map frame
base_frame: ""                 # empty: robot_<robot_id>/base_link
explore_on_start: false        # start exploring with `strategy` at start-up

# --- costmap (from the `map` topic) ---
inscribed_radius_m: 0.2525     # cells this close to an obstacle are lethal (half the Pioneer 3-AT width) ...
lethal_margin_m: 0.15          # ... plus this margin (lethal 0.40 m = circumscribed radius: turn in place anywhere, doors centred)
penalty_band_m: 0.6            # beyond it the penalty falls linearly to 0 over this band
max_band_penalty: 300          # penalty just outside the lethal radius (100 doubles a cell's step cost)
occupied_threshold: 50         # map values >= this are obstacles, 0..this-1 free, -1 unknown
costmap_tile_size_cells: 64    # incremental rebuild: tiles around changed cells are recomputed ...
costmap_full_rebuild_fraction: 0.3  # ... unless more than this fraction of tiles changed

# --- goal handling ---
replan_period_s: 2.0           # replan the active goal this often (and at once when the path ahead is blocked)
blocked_check_distance_m: 3.0  # after a map update, the path this far ahead is checked for blocked cells
progress_timeout_s: 15.0       # no progress for this long starts a recovery ...
min_progress_m: 0.3            # ... progress = the remaining path shrank by this much
recovery_duration_s: 4.0       # a recovery backs off (first half, on while its cell is narrow; where it cannot, drives ahead over known free ground) and turns towards the path (second half)
recovery_backoff_fraction: 0.3 # reverse speed of the back-off, fraction of max_linear_velocity_mps
max_recoveries: 2              # after this many recoveries without progress the goal is aborted
recovery_half_width_m: 0.2525  # the back-off goes only over ground the map knows as free, this half width of the body (else ahead, or it only turns)
# right of way between teammates (the one that leaves the start first), from the team's states
yield_after_s: 3.0             # no progress this long with a teammate of right of way (the one that leaves the start first) within yield_radius_m on the way ahead: yield ...
yield_radius_m: 2.0            # ... to a refuge off the own path ahead, not in a narrow passage ...
yield_clearance_m: 1.5         # ... at least this far from those teammates (and on the way there, no forward drive while one is in front within this distance) ...
yield_search_m: 4.0            # ... within this distance; wait there until they are yield_radius_m off the way ahead ...
yield_max_s: 30.0              # ... at most this long, then replan to the goal
max_yields: 3                  # yields per goal at most that the teammates did not clear the way (one that worked does not count)
yield_stall_s: 5.0             # a yielding robot no closer to its refuge for this long (a teammate beside blocks its turn, or no refuge) backs straight off and looks again (where it cannot back off: looks again from where it is)
give_way_hold_s: 10.0          # holding off a teammate (the one with right of way: 1.3 m off one that gives way to it, ahead on its way; a yielding robot: no forward drive at the one it yields to) lasts at most this long per encounter
departure_clearance_m: 1.5     # robots packed together leave in turn, the least crowded start first: the first goal waits while a teammate that leaves before it is this close ...
departure_max_wait_s: 30.0     # ... at most this long (0 m: off)
narrow_penalty: 220            # narrow passage: a path cell within narrow_lookahead_m (or the robot's cell) has this penalty ...
narrow_lookahead_m: 1.5        # ... (220: 0.56 m from an obstacle, e.g. a 1 m door, with the default costmap)
parking_clearance_m: 1.15      # a FINISHED robot closer than this to an obstacle, a teammate or a teammate's target (a door, a corridor) drives to the nearest place this far from all of them (a room) and stays there (0: off) ...
parking_search_m: 20.0         # ... at most this far by travel (planner cost); none: it stays where it is

# --- planner ---
robot_clearance_radius_m: 0.45 # blocked cells this close to the robot become passable (its own cell is never blocked) ...
team_clearance_radius_m: 0.85  # ... and lethal cells this close to another robot (robots are no permanent obstacles)
carved_penalty: 1000           # ... at this penalty
teammate_penalty_radius_m: 1.0 # passable cells this close to a teammate that will not give way (right of way, still at its start) cost at least ...
teammate_penalty: 300          # ... this penalty: paths go around teammates where there is room (0: off)
goal_search_radius_m: 1.0      # a blocked / unknown / unreachable goal moves to the nearest reachable cell within this, else refused

# --- path follower ---
max_linear_velocity_mps: 0.75  # robot limit; cmd velocity is a fraction of it
max_angular_velocity_rps: 1.5707963267948966  # robot limit (90 deg/s); cmd turn is a fraction of it
cruise_velocity_fraction: 1.0  # cruise speed, fraction of max_linear_velocity_mps
lookahead_m: 0.8               # the carrot lies this far ahead along the path
turn_gain_per_s: 2.0           # angular velocity per radian of heading error to the carrot
turn_in_place_angle_rad: 0.6   # larger heading errors are turned in place
slowdown_distance_m: 1.0       # forward speed ramps down at constant deceleration over this distance before the goal tolerance ...
min_velocity_fraction: 0.15    # ... to this fraction at the tolerance ((1 - 0.15^2) x 0.75^2 / (2 x 1.0) = 0.275 m/s^2, within the Pioneer's 0.3)
goal_tolerance_m: 0.3          # goal reached within this distance ...
yaw_tolerance_rad: 0.2         # ... and (if the goal has a heading) this heading error
final_approach_distance_m: 0.8 # within this of the goal the operator stops at obstacles instead of avoiding them
projection_window_m: 2.0       # the robot's projection on the path advances at most this far per cycle
narrow_turn_in_place_angle_rad: 0.15  # in narrow passages larger heading errors are turned in place ...
narrow_velocity_fraction: 0.5  # ... and the speed is at most this fraction ...
narrow_carrot_m: 0.35          # ... and the carrot this close (tight tracking through doors)
