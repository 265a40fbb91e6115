# Operator (low-level obstacle avoidance), one per robot: private parameters of node `operator`.
# Load with <rosparam file="$(find coop_explore)/config/operator.yaml" command="load"/> inside the
# node tag. Every key is read; an unknown key is reported at start-up. The node also reads
# `robot_id` (frames robot_<id>/odom and robot_<id>/base_link), see docs/parameters/operator.md.

# Robot: Pioneer 3-AT (the paper's Stage setup; accelerations: ARIA firmware defaults, as the
# simulator's robot model). Keep these equal to the base's real limits: braking relies on them.
footprint_length_m: 0.626             # rectangle along base_link x
footprint_width_m: 0.505              # rectangle along base_link y
footprint_center_x_m: 0.0             # rectangle centre ahead of base_link
max_linear_velocity_mps: 0.75         # Command.velocity = 1 means this
max_angular_velocity_rps: 1.5707963   # Command.turn = 1 means this (90 deg/s)
max_linear_acceleration_mps2: 0.3     # also the deceleration used for braking
max_angular_acceleration_rps2: 1.7453293  # 100 deg/s^2

# Rolling local obstacle map in robot_<id>/odom.
local_map_size_m: 6.0                 # side of the square window
local_map_resolution_m: 0.05          # cell side
local_map_recenter_distance_m: 0.25   # window moves when the robot is this far off-centre
local_map_clear_on_no_return: true    # +inf beams clear their ray up to range_max
local_map_moving_hold_scans: 10       # a return out of free space (no static cell next to it) is a
                                      # moving obstacle for this many scans (0: no tracking)

# Candidate arcs and their precomputed collision lookup.
arc_count: 72                         # directions around the (velocity, turn) square, multiple of 4
lookahead_distance_m: 2.3             # collision horizon along the path ...
lookahead_angle_rad: 3.1415927        # ... or in heading change, whichever comes first
table_resolution_m: 0.02              # lookup cell side (its half-diagonal is added to the footprint)
sample_step_m: 0.01                   # sweep sampling (half of it is added to the footprint)
safety_margin_m: 0.02                 # clearance kept to every obstacle cell
selection_margin_m: 0.03              # extra clearance needed to switch to another arc (hysteresis)
moving_obstacle_margin_m: 0.25        # extra clearance to moving cells (other robots, people; not on a teammate its state shows standing still)
moving_obstacle_prediction_s: 1.0     # moving obstacles block where they go: cells extrapolated this far
moving_obstacle_min_speed_mps: 0.1    # slower velocity estimates are not extrapolated
moving_obstacle_assumed_speed_mps: 0.75  # a moving obstacle ahead without a velocity yet: extrapolated coming straight at the robot this fast
moving_cluster_distance_m: 0.15       # consecutive scan hits this close form one surface ...
moving_min_fraction: 0.3              # ... a moving obstacle when this share of its cells is flagged moving
moving_gate_distance_m: 0.4           # a cluster continues the track whose extrapolated centroid is this close
moving_history_s: 0.6                 # velocity: least-squares slope of the centroid over this window ...
moving_min_history_s: 0.25            # ... once the track is this old
moving_max_speed_mps: 1.0             # velocity estimates are clamped to this
# Teammates known from their shared states (team_states): where the laser cannot see them.
use_team_states: true                 # teammates known from their shared states (the rows below)
teammate_margin_m: 0.05               # a teammate's outline (out of the laser's view) is grown by this
teammate_timeout_s: 1.0               # states older than this are ignored (navigators publish at 4 Hz)
teammate_velocity_window_s: 1.0       # a teammate's velocity: its pose change over this window ...
teammate_min_velocity_span_s: 0.4     # ... once the states in it span this long
teammate_max_speed_mps: 1.0           # velocity estimates are clamped to this

# Speed selection.
control_period_s: 0.1                 # time between steps (the scan period)
reaction_time_s: 0.2                  # a command holds this long before a new one can brake
braking_distance_factor: 2.0          # free path >= factor x stopping path (2: head-on robots)
slow_clearance_m: 0.8                 # below this clearance the linear speed is reduced ...
min_slow_fraction: 0.05               # ... proportionally, down to this fraction of the maximum
weight_closeness: 1.0                 # score: squared distance to the requested (velocity, turn)
weight_safety: 0.3                    # score: unused fraction of the lookahead, times the scale
weight_continuity: 0.05               # score: direction change from the last command (/ pi)
weight_keep_right: 0.5                # score: turning further left than asked (head-on: both pass right) ...
weight_keep_right_oncoming: 1.0       # ... this weight while a moving obstacle comes towards the robot from ahead

# Stuck detection and escape.
stuck_time_s: 3.0                     # asked to move, no progress this long: stuck
progress_distance_m: 0.05             # progress means moving this far ...
progress_angle_rad: 0.15              # ... or turning this much
escape_time_s: 2.5                    # duration of the escape manoeuvre (backing off, else the freest nearly straight arc ahead)
escape_over_seen_ground_only: true    # the escape backs off only over ground the laser has seen
reverse_over_seen_ground_only: false  # every reverse arc (the navigator's requests too) keeps off ground the laser has not seen

# Node.
cmd_timeout_s: 0.5                    # no `cmd` for this long: stop
scan_timeout_s: 0.5                   # no usable scan for this long: brake blind
command_latency_s: 0.02               # cmd_vel transport time added to the scan age for prediction
publish_markers: false                # chosen arc and footprint on `operator_markers`
