#!/usr/bin/python3
"""Test helper standing in for the mappers in the navigator's rostests: republishes the simulator's
ground-truth map (/sim/map, frame `world`) as every robot's `robot_<i>/map` (frame `map`, which
coincides with `world` in simulation), latched (and again to a late subscriber), and localizes
each robot perfectly as a mapper would: `map -> robot_<i>/odom` = ground truth x odometry^-1,
from the simulator's `robot_<i>/base_pose_ground_truth` and `robot_<i>/odom` of the same stamp
(the odometry message carries the pose of the `odom -> base_link` tf of that stamp; with odometry
noise on, a static start-pose transform would let the robot drift off its plan). Before the first
ground truth, the start pose (odometry starts at identity there).

The correction is stamped CORRECTION_HORIZON_S after the ground truth it comes from, as the
mapper stamps its latest correction `now`: a lookup of `map -> base_link` at the latest time then
ends at the simulator's latest odometry, not at the last ground truth this (Python) node got
through (with the ground truth's own stamp the navigator's pose lagged the ground truth by up to
1 s of sim time at speed 8 on a loaded machine). map -> odom changes only by the odometry's drift:
millimetres over the horizon.

Nothing here waits in sim time (an earlier version waited for the odometry tf with a timeout in
sim time, which in lockstep stalled the clock until the simulator gave up waiting for this node).
In lockstep (/sim/lockstep) it reports its progress on /sim/progress like the robot nodes, so the
clock waits for the localization (include/coop_explore/common/ros/sim_progress.h); it joins at its
start, so a test counts it in lockstep_participants.
Params: ~robots (int), ~starts ("x y yaw; ..." as the simulator's; empty: /sim/starts)."""

import math
import threading
import time

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from coop_explore.msg import SimProgress

ODOM_PERIOD_S = 0.05  # the simulator's ground truth rate (config/simulator.yaml odom_rate_hz)
# In lockstep the clock runs at most ODOM_PERIOD_S + lockstep_lag_s (config/simulator.yaml, 0.1 s)
# past the last ground truth localized here: the horizon covers that, with one period to spare.
CORRECTION_HORIZON_S = 0.2
# Unpaired messages kept per robot and topic (a few odometry periods).
PENDING_MAX = 20
CONNECTION_POLL_S = 0.5  # wall time


def parse_starts(text):
    poses = []
    for part in text.split(";"):
        if part.strip():
            x, y, yaw = (float(v) for v in part.split())
            poses.append((x, y, yaw))
    return poses


def pose_of(msg):
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    return (p.x, p.y, 2.0 * math.atan2(q.z, q.w))


def map_to_odom(truth, odom, stamp, i):
    """map -> robot_<i>/odom = truth * odom^-1 (2D poses), stamped `stamp`."""
    yaw = truth[2] - odom[2]
    c, s = math.cos(yaw), math.sin(yaw)
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = "map"
    t.child_frame_id = "robot_%d/odom" % i
    t.transform.translation.x = truth[0] - (c * odom[0] - s * odom[1])
    t.transform.translation.y = truth[1] - (s * odom[0] + c * odom[1])
    t.transform.rotation.z = math.sin(yaw / 2)
    t.transform.rotation.w = math.cos(yaw / 2)
    return t


class Localizer:
    """Pairs the ground truth and odometry of each robot by stamp and broadcasts the correction;
    in lockstep reports progress once every robot is localized up to a stamp."""

    def __init__(self, robots, starts, lockstep):
        self.lock = threading.Lock()
        self.broadcaster = tf2_ros.TransformBroadcaster()
        self.lockstep = lockstep
        self.progress_pub = rospy.Publisher("/sim/progress", SimProgress, queue_size=10, latch=True)
        if lockstep:
            # Joins the lockstep now (done until the clock's start), so that a test's
            # lockstep_participants can count this node and the clock waits for it: joining with
            # its first localization, this (Python) node joined at 10 s of sim time on a loaded
            # machine, and until then the navigators' poses were over 1 s old (navigator_door: a
            # goal refused with "the robot pose is not available").
            self.progress_pub.publish(SimProgress(node=rospy.get_name(), until=rospy.Time.now()))
        self.truth = [dict() for _ in range(robots)]  # stamp (ns) -> pose
        self.odom = [dict() for _ in range(robots)]
        self.localized = [None] * robots
        now = rospy.Time.now()
        self.broadcaster.sendTransform([map_to_odom(starts[i], (0.0, 0.0, 0.0), now, i) for i in range(robots)])
        for i in range(robots):
            rospy.Subscriber("/robot_%d/base_pose_ground_truth" % i, Odometry, self.on_message,
                             (i, self.truth, self.odom), queue_size=20)
            rospy.Subscriber("/robot_%d/odom" % i, Odometry, self.on_message, (i, self.odom, self.truth),
                             queue_size=20)

    def on_message(self, msg, args):
        i, mine, other = args
        stamp = msg.header.stamp
        with self.lock:
            key = stamp.to_nsec()
            mine[i][key] = pose_of(msg)
            if key not in other[i]:
                for old in sorted(mine[i])[:-PENDING_MAX]:
                    del mine[i][old]
                return
            truth, odom = self.truth[i].pop(key), self.odom[i].pop(key)
            # Older unpaired messages will not be paired any more.
            for pending in (self.truth[i], self.odom[i]):
                for old in [k for k in pending if k < key]:
                    del pending[old]
            self.broadcaster.sendTransform(map_to_odom(truth, odom, stamp + rospy.Duration(CORRECTION_HORIZON_S), i))
            self.localized[i] = stamp
            if self.lockstep and all(s is not None for s in self.localized):
                self.progress_pub.publish(SimProgress(node=rospy.get_name(),
                                                      until=min(self.localized) + rospy.Duration(ODOM_PERIOD_S)))


def main():
    rospy.init_node("navigator_fake_mapper")
    robots = rospy.get_param("~robots", 1)
    starts_text = rospy.get_param("~starts", "")
    while not starts_text and not rospy.is_shutdown():
        starts_text = rospy.get_param("/sim/starts", "")
        if not starts_text:
            time.sleep(0.1)  # wall time: in lockstep the clock holds until this node joined
    starts = parse_starts(starts_text)
    if len(starts) < robots:
        rospy.logfatal("navigator_fake_mapper: %d start poses for %d robots", len(starts), robots)
        return
    lockstep = rospy.get_param("/use_sim_time", False) and rospy.get_param("/sim/lockstep", False)
    Localizer(robots, starts, lockstep)
    pubs = [rospy.Publisher("/robot_%d/map" % i, OccupancyGrid, queue_size=1, latch=True)
            for i in range(robots)]

    latest = []

    def relay(msg):
        msg.header.frame_id = "map"
        latest[:] = [msg]
        for pub in pubs:
            pub.publish(msg)

    rospy.Subscriber("/sim/map", OccupancyGrid, relay, queue_size=1)
    # A latched message can miss a subscriber that connects while it is being published
    # (navigator_door: robot 2's navigator, the last to connect, never got the map and refused its
    # goal with "no map received yet"), so each robot's map goes out once more when its topic has
    # gained a connection. Only then: the navigators clear the map around the robots' positions
    # (a teammate's body is no wall) and ground truth has walls there.
    connections = [0] * robots
    while not rospy.is_shutdown():
        time.sleep(CONNECTION_POLL_S)
        for i, pub in enumerate(pubs):
            n = pub.get_num_connections()
            if latest and n > connections[i]:
                pub.publish(latest[0])
            if latest:
                connections[i] = n


if __name__ == "__main__":
    main()
