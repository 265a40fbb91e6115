# Lockstep handshake (simulation only, on /sim/progress): the sending node has done all its work
# due before `until` (sim time), and expects no new work before then. The simulator in lockstep
# mode does not advance the clock more than its lag past the smallest `until` of the nodes it
# waits for (include/coop_explore/common/ros/sim_progress.h, include/coop_explore/sim/progress_sync.h).
string node     # the sender's name, unique in the team: its private namespace ("/robot_0/mapper")
string process  # the ROS node (process) it runs in: the same as `node`, or the nodelet manager's
time until
