#!/usr/bin/python3
"""Test helper standing in for the mappers in the navigator's rostests: republishes the
simulator's ground-truth map (/sim/map, frame `world`) as every robot's `robot_<i>/map` (frame
`map`, which coincides with `world` in simulation), latched, and localizes each robot perfectly as
a mapper would: `map -> robot_<i>/odom` = ground truth x (odom -> base_link)^-1 at the ground-truth
stamp (with odometry noise on, a static start-pose transform would let the robot drift off its
plan). Before the first ground truth, the start pose (odometry starts at identity there).
In lockstep (/sim/lockstep) it reports its progress on /sim/progress like the robot nodes, so the
clock waits for the localization (include/coop_explore/common/ros/sim_progress.h).
Params: ~robots (int), ~starts ("x y yaw; ..." as the simulator's; empty: /sim/starts)."""

import math

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from coop_explore.msg import SimProgress

ODOM_PERIOD_S = 0.05  # the simulator's ground truth rate (config/simulator.yaml odom_rate_hz)


def parse_starts(text):
    poses = []
    for part in text.split(";"):
        if part.strip():
            x, y, yaw = (float(v) for v in part.split())
            poses.append((x, y, yaw))
    return poses


def main():
    rospy.init_node("navigator_fake_mapper")
    robots = rospy.get_param("~robots", 1)
    starts_text = rospy.get_param("~starts", "")
    while not starts_text and not rospy.is_shutdown():
        starts_text = rospy.get_param("/sim/starts", "")
        if not starts_text:
            rospy.sleep(0.1)
    starts = parse_starts(starts_text)
    if len(starts) < robots:
        rospy.logfatal("navigator_fake_mapper: %d start poses for %d robots", len(starts), robots)
        return
    transforms = []
    for i in range(robots):
        x, y, yaw = starts[i]
        t = TransformStamped()
        t.header.stamp = rospy.Time(0)
        t.header.frame_id = "map"
        t.child_frame_id = "robot_%d/odom" % i
        t.transform.translation.x = x
        t.transform.translation.y = y
        t.transform.rotation.z = math.sin(yaw / 2)
        t.transform.rotation.w = math.cos(yaw / 2)
        transforms.append(t)
    broadcaster = tf2_ros.TransformBroadcaster()
    for t in transforms:
        t.header.stamp = rospy.Time.now()
    broadcaster.sendTransform(transforms)
    buffer = tf2_ros.Buffer(rospy.Duration(10.0))
    tf2_ros.TransformListener(buffer)

    def localize(msg, i):
        try:
            odom = buffer.lookup_transform("robot_%d/odom" % i, "robot_%d/base_link" % i,
                                           msg.header.stamp, rospy.Duration(0.5))
        except (tf2_ros.LookupException, tf2_ros.ExtrapolationException,
                tf2_ros.ConnectivityException) as e:
            rospy.logwarn_throttle(5.0, "fake_mapper: robot %d: no odometry at %.2f s: %s",
                                   i, msg.header.stamp.to_sec(), e)
            return
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        truth = (p.x, p.y, 2.0 * math.atan2(q.z, q.w))
        o = odom.transform
        odom_pose = (o.translation.x, o.translation.y, 2.0 * math.atan2(o.rotation.z, o.rotation.w))
        # map->odom = truth * odom^-1
        yaw = truth[2] - odom_pose[2]
        c, s_ = math.cos(yaw), math.sin(yaw)
        t = TransformStamped()
        t.header.stamp = msg.header.stamp
        t.header.frame_id = "map"
        t.child_frame_id = "robot_%d/odom" % i
        t.transform.translation.x = truth[0] - (c * odom_pose[0] - s_ * odom_pose[1])
        t.transform.translation.y = truth[1] - (s_ * odom_pose[0] + c * odom_pose[1])
        t.transform.rotation.z = math.sin(yaw / 2)
        t.transform.rotation.w = math.cos(yaw / 2)
        broadcaster.sendTransform(t)

    lockstep = rospy.get_param("/use_sim_time", False) and rospy.get_param("/sim/lockstep", False)
    progress_pub = rospy.Publisher("/sim/progress", SimProgress, queue_size=10, latch=True)
    localized = [None] * robots

    def localize_and_report(msg, i):
        localize(msg, i)
        localized[i] = msg.header.stamp
        if lockstep and all(s is not None for s in localized):
            progress_pub.publish(SimProgress(node=rospy.get_name(),
                                             until=min(localized) + rospy.Duration(ODOM_PERIOD_S)))

    for i in range(robots):
        rospy.Subscriber("/robot_%d/base_pose_ground_truth" % i, Odometry, localize_and_report, i,
                         queue_size=5)
    pubs = [rospy.Publisher("/robot_%d/map" % i, OccupancyGrid, queue_size=1, latch=True)
            for i in range(robots)]

    def relay(msg):
        msg.header.frame_id = "map"
        for pub in pubs:
            pub.publish(msg)

    rospy.Subscriber("/sim/map", OccupancyGrid, relay, queue_size=1)
    rospy.spin()


if __name__ == "__main__":
    main()
