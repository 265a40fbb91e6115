#!/usr/bin/python3
"""Checks a running sim_team.launch: nodes per namespace (processes, or nodelets of one
team_manager), frames, start poses, no extra robot."""

import time
import unittest

import rosgraph
import rosnode
import rospy
import rostest
import tf2_ros
from nodelet.srv import NodeletList
from std_msgs.msg import String


class TeamLaunchTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("team_launch_test")
        cls.n = int(rospy.get_param("~robots"))
        cls.modules = [m for m in ("operator", "mapper", "navigator", "gateway")
                       if rospy.get_param("~with_" + m)]
        cls.single_process = bool(rospy.get_param("~single_process"))
        cls.tf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.tf)

    def wait_for(self, predicate, timeout_s=30.0):
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            if predicate():
                return True
            time.sleep(0.2)
        return predicate()

    def test_every_node_in_its_namespace(self):
        robot_nodes = {"/robot_%d/%s" % (r, m) for r in range(self.n) for m in self.modules}
        processes = {"/simulator", "/evaluator"}
        processes |= {"/team_manager"} if self.single_process else robot_nodes
        self.assertTrue(self.wait_for(lambda: processes <= set(rosnode.get_node_names())),
                        "missing nodes: %s" % sorted(processes - set(rosnode.get_node_names())))
        running = set(rosnode.get_node_names())
        if self.single_process:
            self.assertFalse(robot_nodes & running, "single_process:=true must start no node process")
            rospy.wait_for_service("/team_manager/list", timeout=30)
            listed = rospy.ServiceProxy("/team_manager/list", NodeletList)

            def loaded():
                return set(listed().nodelets)
            self.assertTrue(self.wait_for(lambda: robot_nodes <= loaded()),
                            "nodelets not loaded: %s" % sorted(robot_nodes - loaded()))
            running |= loaded()
        extra = [n for n in running if n.startswith("/robot_%d/" % self.n)]
        self.assertEqual(extra, [], "robots:=%d must start no robot_%d" % (self.n, self.n))

    def test_robot_params_and_start_poses(self):
        starts = rospy.wait_for_message("/sim/start_poses", String, timeout=30).data
        poses = [p for p in starts.split(";") if p.strip()]
        self.assertEqual(len(poses), self.n, starts)
        for r in range(self.n):
            for m in self.modules:
                ns = "/robot_%d/%s/" % (r, m)
                self.assertEqual(int(rospy.get_param(ns + "robot_id")), r)
                if m == "operator":
                    continue   # needs no start poses (and refuses parameters it does not read)
                mine = [tuple(float(v) for v in p.split())
                        for p in rospy.get_param(ns + "starts").split(";") if p.strip()]
                theirs = [tuple(float(v) for v in p.split()) for p in poses]
                self.assertEqual(mine, theirs, "%s starts differ from the simulator's" % ns)

    def test_frames(self):
        master = rosgraph.Master("/team_launch_test")
        for r in range(self.n):
            base, odom, laser = ("robot_%d/%s" % (r, f) for f in ("base_link", "odom", "laser"))
            pairs = [(odom, base), (base, laser)]
            if "mapper" in self.modules:
                pairs.append(("map", odom))
            for parent, child in pairs:
                ok = self.wait_for(lambda: self.tf.can_transform(parent, child, rospy.Time(0)))
                self.assertTrue(ok, "no transform %s -> %s" % (parent, child))
            topics = {t for t, _ in master.getPublishedTopics("")}
            for t in ("base_scan", "odom", "base_pose_ground_truth"):
                self.assertIn("/robot_%d/%s" % (r, t), topics)


if __name__ == "__main__":
    rostest.rosrun("coop_explore", "team_launch", TeamLaunchTest)
