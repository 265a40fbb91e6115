# Parameters of the simulator node (private, ~name). world, robots, starts, speed, seed and
# start_paused come from launch/simulator.launch arguments; the robot, laser and odometry models
# come from the world YAML (worlds/README.md), the entries below override them for all robots.

# Fixed simulation step [s].
step_s: 0.01
# /clock is published every this much sim time [s] (whole steps, at most 0.1) and whenever the
# simulator pauses or waits for the nodes. Every node wakes for each /clock message, and a timer
# on sim time fires only when a message passes its time: the period adds up to itself to every
# reaction of the nodes, which a robot on hardware does not have (operator_head_on.test: contacts
# in 4 of 40 runs at 0.05, 2 of 39 at 0.01). Its CPU cost is within the demo runs' spread.
# The node's default and the README's table have the same value (test/python/test_parameter_docs.py).
clock_period_s: 0.01
# Rate of odom, tf odom->base_link and base_pose_ground_truth [Hz] (rounded to whole steps).
odom_rate_hz: 20.0
# Largest motion of a footprint corner per collision check, in cells (< 1: no tunnelling).
collision_substep_cells: 0.5
# Robot model preset for every robot ("" = the world's; pioneer3at, pioneer3dx).
robot_model: ""
# Seconds without cmd_vel after which a robot brakes to a stop (< 0 = the model's, 0.5 s).
watchdog_timeout_s: -1.0
# Gaussian laser range noise std [m] (< 0 = the world's, default 0.01 m).
laser_range_noise_std_m: -1.0
# Multiplies every odometry noise parameter of the world (0 = perfect odometry).
odometry_noise_scale: 1.0
# A contact ends (and the next one counts again) once the robot is this far clear of every
# obstacle [m].
contact_release_m: 0.02
# Lockstep (launch argument `lockstep`, on by default with speed 0): the clock never runs more
# than lockstep_lag_s [s, sim] past the slowest node's progress on /sim/progress (the operators,
# mappers and navigators report it). At least the odometry period (a scan waits that long for its
# tf), better two (room for a tf that arrives late), below the robots' watchdog_timeout_s.
lockstep_lag_s: 0.1
# ... and a node that makes no progress for this long [s, wall clock] while the clock waits for it
# is no longer waited for if it does not run any more (a crashed node never hangs the run), until
# it reports again; one that still runs (answers on its ROS API) is waited for up to
# lockstep_live_timeout_s [s, wall clock] (a deadlock does not hang the run for ever).
lockstep_timeout_s: 3.0
lockstep_live_timeout_s: 10.0
# ... and the clock holds at its start until this many nodes joined (their first report; launch
# argument `lockstep_participants`, 0 = does not wait: the clock runs free until the first joins),
# for at most lockstep_join_timeout_s [s, wall clock].
lockstep_participants: 0
lockstep_join_timeout_s: 120.0
