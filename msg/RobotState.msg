# A navigator's state, shared with the team (latest wins).
uint8 IDLE = 0
uint8 NAVIGATING = 1
uint8 EXPLORING = 2
uint8 WAITING = 3
uint8 FINISHED = 4
uint8 FAILED = 5
Header header                 # stamp of the pose; frame_id "map"
uint32 robot_id
geometry_msgs/Pose2D pose     # base_link in map
bool has_target
geometry_msgs/Pose2D target   # current target in map (valid if has_target)
uint8 status
string reason                 # why FAILED / WAITING, empty otherwise
bool yielding                 # giving way to a teammate (off to a refuge, or waiting there)
bool waives_right_of_way      # yielding to a teammate it has right of way over (one stuck in its
                              # way, yielding to it): the team ignores its right of way meanwhile
