# Parameters of the mapper node (private namespace of robot_<id>/mapper), with their defaults.
# Besides these the node takes `robot_id` (int) and `starts` ("x y yaw; x y yaw; ...", all
# robots' start poses in map) from the launch file. Unknown names are refused at start-up.

# Keyframes (the paper's setup): the graph size measures the team's motion
min_travel_distance_m: 1.0  # [m] a scan becomes a keyframe after the robot moved this far since its last keyframe
min_travel_heading_rad: 0.52  # [rad] ... or turned this much

# Occupancy grid
resolution_m: 0.05  # [m] cell size of `map`
occupied_ratio: 0.3  # [1] a cell is occupied when hits / (hits + misses) reaches this
max_free_range_m: 30.0  # [m] free space is traced at most this far along a beam (also capped by the laser's range_max)
grow_margin_m: 5.0  # [m] the grid grows by at least this beyond the scans that need room
max_extent_m: 250.0  # [m] scan endpoints are clipped to this distance from the map origin
footprint_free_radius_m: 0.25  # [m] the cells within this radius of each keyframe's base_link are free (no laser sees under the robot), except where its own beams end; the Pioneer 3-AT's half width, 0 = off

# Scan matcher (correlative branch-and-bound search + Gauss-Newton refinement)
matcher_field_resolution_m: 0.05  # [m] cell size of the likelihood field scans are matched against
matcher_field_max_distance_m: 0.3  # [m] distances to the nearest map point are clamped here (farther points are outliers)
matcher_score_sigma_m: 0.05  # [m] width of the Gaussian turning a distance into a match score
matcher_coarse_cells: 4  # [cells] block size k of the branch-and-bound translation bounds (two levels: k^2, then k cells)
matcher_max_angular_step_rad: 0.01  # [rad] largest angular search step
matcher_min_angular_step_rad: 0.002  # [rad] smallest angular search step
matcher_refine_iterations: 10  # [1] Gauss-Newton iterations after the discrete search
matcher_point_refine_iterations: 5  # [1] then point-to-line Gauss-Newton on the map's points themselves (finer in heading than the field's cells; 0 = off)
matcher_refine_huber_m: 0.05  # [m] refinement residuals above this are down-weighted (Huber)
matcher_degeneracy_min_eigenvalue: 0.06  # [1] a match is degenerate along a direction whose normalised information is below this (corridors); the odometry is kept along it
matcher_min_inliers: 20  # [points] a match with fewer inlier points (or points on lines) fails
matcher_normal_max_chord_m: 0.4  # [m] a scan point's normal comes from its two neighbours if they are closer than this

# Pose graph (sparse pose adjustment with Ceres)
graph_max_iterations: 30  # [1] Levenberg-Marquardt iterations per optimisation
graph_loop_closure_loss_scale: 1.0  # [sigma] scale of the Cauchy loss on loop-closure edges
graph_function_tolerance: 0.0001  # [1] relative cost change at which an optimisation stops (1e-4: 2-3 iterations after a small closure on a 3,000-keyframe graph)
graph_large_graph_free_nodes: 1500  # [keyframes] solves freeing at least this many poses stop after the first step that lowered the cost by less than graph_large_graph_step_tolerance
graph_large_graph_step_tolerance: 0.005  # [1] relative cost decrease of such a step; the step is kept (the function tolerance computes one more step, about 13 ms at 3,000 keyframes, and discards it); 0 = off

# Front end
local_map_keyframes: 8  # [keyframes] a new keyframe is matched against this many neighbouring keyframes (by seq) of its robot
local_team_keyframes: 8  # [keyframes] ... and against up to this many keyframes of the other robots near it (a robot whose view teammates block sees too little alone; robots start packed and travel in queues)
local_team_keyframes_per_robot: 2  # [keyframes] at most this many of them from one robot (nearest first)
local_team_radius_m: 3.0  # [m] those keyframes are within this distance of the new one (current estimates)
local_search_window_m: 0.3  # [m] translation search window around the odometry / sender estimate
local_search_window_rad: 0.2  # [rad] rotation search window
match_max_range_m: 20.0  # [m] returns farther than this are not used for matching (long ranges keep the heading in open terrain)
match_seen_side_only: 1  # [0/1] match only against map points whose surface faces the scan's sensor (the far face of a thin wall, seen from the other side, would pull the match through it)
match_point_spacing_m: 0.1  # [m] scan points used for matching are thinned to this spacing
min_match_score: 0.35  # [1] a front-end match scoring below this keeps the odometry estimate
teammate_body_radius_m: 0.45  # [m] returns within this of where another robot was at the scan's time (its keyframes: between the two around that time, or ahead of its newest) are not used for matching nor drawn as obstacles; the Pioneer 3-AT's half diagonal (0.40) plus estimate error, 0 = off
teammate_max_speed_mps: 0.75  # [m/s] a robot is at most this fast (and at most min_travel_distance_m) ahead of its newest keyframe
front_end_max_correction_m: 0.15  # [m] a front-end match moving the keyframe further than this from its odometry prediction (previous keyframe + odometry) is refused as a wrong match (thin walls seen from both sides)
front_end_max_correction_rad: 0.15  # [rad] ... or turning it more than this
odom_sigma_xy_m: 0.02  # [m] odometry edge noise: sigma_xy = this + odom_sigma_xy_per_m * distance
odom_sigma_xy_per_m: 0.1  # [m/m] odometry translation noise per metre travelled
odom_sigma_theta_rad: 0.01  # [rad] odometry heading noise: sigma = this + per_rad * turn + per_m * distance
odom_sigma_theta_per_rad: 0.1  # [rad/rad] odometry heading noise per radian turned
odom_sigma_theta_per_m: 0.05  # [rad/m] odometry heading noise per metre travelled
match_sigma_xy_m: 0.02  # [m] translation sigma of a well-constrained match edge
match_sigma_theta_rad: 0.01  # [rad] rotation sigma of a match edge
gap_prior_sigma_xy_m: 0.5  # [m] prior on the first keyframe of a robot whose keyframe 0 has not arrived
gap_prior_sigma_theta_rad: 0.2  # [rad] heading sigma of that prior

# Loop closures
loop_search_radius_m: 3.0  # [m] candidates are keyframes within this distance (current estimates)
loop_min_seq_gap: 15  # [keyframes] same-robot candidates must be at least this many keyframes back
loop_max_candidates: 2  # [1] closure attempts per new keyframe (nearest first, one per robot)
loop_local_map_keyframes: 7  # [keyframes] keyframes around a candidate making its local map
loop_search_window_m: 0.6  # [m] translation search window of a closure
loop_search_window_rad: 0.25  # [rad] rotation search window of a closure
loop_min_score: 0.55  # [1] closures scoring below this are rejected
loop_closure_spacing_keyframes: 5  # [keyframes] after a closure between robots a and b, a's next closure with b waits this many keyframes
loop_direct_accept_m: 0.3  # [m] consistency check: a closure moving the keyframe by at most this is accepted alone ...
loop_direct_accept_rad: 0.1  # [rad] ... and turning it by at most this
loop_agreement_m: 0.2  # [m] larger closures need a second closure implying the same correction within this ...
loop_agreement_rad: 0.05  # [rad] ... and this
loop_pending_keyframes: 10  # [keyframes] an unconfirmed closure waits this long for confirmation
optimize_min_keyframes: 5  # [keyframes] optimise after a closure once this many keyframes were added since the last optimisation
team_prior_max_disagreement_m: 0.5  # [m] another robot's keyframe starts from its sender's estimate unless that is further than this from where this graph's estimate of its previous keyframe and the odometry put it
team_prior_max_disagreement_rad: 0.3  # [rad] the same, in heading
region_radius_m: 6.0  # [m] the optimisation after closures first frees only the keyframes added since the last one and those within this radius of the closures (0 = always the whole graph)
region_max_boundary_chi2: 9.0  # [-] if the region's solve raised the chi2 of an odometry or match edge between it and the rest by more than this, the whole graph is optimised after it
region_min_keyframes: 1500  # [keyframes] smaller graphs are always optimised whole (cheap; regions alone made small graphs' intermediate estimates, and so the final map, worse)
regrid_tolerance_m: 0.05  # [m] keyframes an optimisation moved by less than this (translation + turn x longest beam) keep their cells; the others are redrawn, batched, when the map is next asked for
regrid_rebuild_fraction: 0.5  # [-] when more than this fraction of the keyframes moved, the grid is rebuilt instead of redrawn (a redraw renders a keyframe twice, a rebuild once; 1 = never)
max_invalid_beam_fraction: 0.5  # [1] scans with more NaN / negative beams than this fraction are dropped

# Node timing and input checks (sim time)
map_publish_period_s: 2.0  # [s] `map` is published when it changed, at most this often
tf_publish_period_s: 0.05  # [s] period of `map -> robot_i/odom`
status_period_s: 1.0  # [s] `mapper_status` at each change and at least this often
graph_publish_period_s: 2.0  # [s] period of the `graph` markers (when changed)
max_scan_age_s: 5.0  # [s] scans older than this are dropped as stale
max_scan_future_s: 0.5  # [s] scans stamped further ahead than this are dropped
clock_jump_back_s: 1.0  # [s] a clock jump back by more than this (simulator reset) resets the mapper
tf_timeout_s: 1.0  # [s] how long a scan waits for its odom -> laser transform
