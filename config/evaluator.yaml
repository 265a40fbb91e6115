# evaluator node (scripts/evaluator.py): measures a simulated run from the simulator's ground
# truth and the robots' maps; never feeds anything back. Loaded with rosparam into ~.
# sim_team.launch sets robots, output and run_info from its arguments.

# Number of robots (namespaces robot_0 .. robot_<robots-1>).
robots: 5
# Radius of the robot for the reachable-area flood fill [m]: a free cell counts if a robot of
# this radius, driving from a start pose, sweeps it. Pioneer 3-AT half width is 0.2525 m.
robot_radius_m: 0.3
# Sim-time period of the explored-area samples (area-over-time curves, 90/95/99 % times) [s].
sample_period_s: 1.0
# Sim-time limit of a run, counted from the first navigator leaving IDLE; a run that reaches it
# ends with outcome "timeout" [s]; 0 = no limit.
time_limit_s: 3600.0
# Coverage fractions of the reachable area whose first sim time is reported.
coverage_thresholds: [0.90, 0.95, 0.99]
# Map accuracy: a known occupied cell is correct if a ground-truth wall lies within this
# distance [m]; a known free cell only if the ground truth is free in that cell.
accuracy_tolerance_m: 0.1
# Ground-truth trajectories are stored with points at least this far apart [m].
trajectory_min_step_m: 0.25
# Every navigator must report FINISHED (or FAILED) for this long before the run ends [s].
finish_hold_s: 0.0
# Where the run's JSON goes ("" = only published on /eval/result); <stem>.map.npz next to it holds
# the final union map and the ground truth, <output>.progress the latest progress line.
output: ""
# Shut the node down after the result is written (with required="true" this ends the launch).
shutdown_on_finish: true
# Wall-clock period of /eval/progress and the progress file [s].
progress_period_s: 2.0
# Start gate: the simulator starts paused (sim_team.launch start_paused); the evaluator resumes it
# once every robot publishes the topics below (relative to robot_i), and the run starts then.
start_gate: false
start_gate_topics: [state, map, cmd_vel]
# Wall-clock limit of the wait; then the run ends at once as incomplete, naming the topics that
# still have no publisher (a node that did not start, e.g. one that refused a parameter) [s].
start_gate_timeout_s: 120.0
# Free-form description of the run (world, strategy, seed, speed, run id) copied into the JSON.
run_info: {}
# Git revision written into the JSON ("" = ask git in the package's source folder).
git_revision: ""
