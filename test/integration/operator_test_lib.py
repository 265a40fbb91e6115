"""Shared pieces of the operator rostests: ground truth and collision recording, a `cmd` publisher
driving robots at 10 Hz of simulated time, clocked by robot_0's ground truth (its stamps, not the
test's own /clock, which reaches a rospy node late). In lockstep (/sim/lockstep) the publisher
takes part like the robot nodes (/sim/progress), so the clock never runs ahead of the test's
commands, however fast the simulator and the operators are."""

import math
import threading
import time

import rospy
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool
from coop_explore.msg import Command, SimProgress

HALF_LENGTH = 0.313
COMMAND_PERIOD_S = 0.1  # simulated time


def yaw_of(q):
    return 2.0 * math.atan2(q.z, q.w)


class Robots:
    """Ground truth, collisions and stuck reports of robots 0..n-1; drives them through `cmd`."""

    def __init__(self, n):
        self.lock = threading.Lock()
        self.n = n
        self.truth = {}
        self.path = {i: 0.0 for i in range(n)}
        self.collisions = {i: 0 for i in range(n)}
        self.contacts = []  # (sim time, robot, poses of all robots) of every new contact
        self.stuck = {i: [] for i in range(n)}
        self.closest = float("inf")  # closest centre distance of any two robots so far
        self.commands = {i: None for i in range(n)}
        self.next_command = None  # sim time the next `cmd` is due
        self.subs, self.pubs = [], []
        self.lockstep = bool(rospy.get_param("/use_sim_time", False) and
                             rospy.get_param("/sim/lockstep", False))
        self.progress_pub = rospy.Publisher("/sim/progress", SimProgress, queue_size=10, latch=True)
        for i in range(n):
            ns = "/robot_%d/" % i
            self.subs.append(rospy.Subscriber(ns + "base_pose_ground_truth", Odometry, self.on_truth, i,
                                              tcp_nodelay=True))
            self.subs.append(rospy.Subscriber(ns + "collision", Bool, self.on_collision, i))
            self.subs.append(rospy.Subscriber(ns + "stuck", Bool, self.on_stuck, i))
            self.pubs.append(rospy.Publisher(ns + "cmd", Command, queue_size=1))
        self.report(rospy.Time.now() + rospy.Duration(1.0))  # joins the lockstep

    def on_truth(self, msg, i):
        with self.lock:
            p = msg.pose.pose.position
            if i in self.truth:
                q = self.truth[i].pose.pose.position
                self.path[i] += math.hypot(p.x - q.x, p.y - q.y)
            self.truth[i] = msg
            for j, other in self.truth.items():
                if j != i:
                    o = other.pose.pose.position
                    self.closest = min(self.closest, math.hypot(p.x - o.x, p.y - o.y))
        if i == 0:
            self.tick(msg.header.stamp)

    def on_collision(self, msg, i):
        with self.lock:
            if msg.data:
                self.collisions[i] += 1
                poses = {}
                for j, m in self.truth.items():
                    poses[j] = (round(m.pose.pose.position.x, 3), round(m.pose.pose.position.y, 3),
                                round(yaw_of(m.pose.pose.orientation), 3))
                self.contacts.append((round(rospy.Time.now().to_sec(), 2), i, poses))

    def on_stuck(self, msg, i):
        with self.lock:
            self.stuck[i].append(msg.data)

    def pose(self, i):
        with self.lock:
            m = self.truth.get(i)
        if m is None:
            return None
        return (m.pose.pose.position.x, m.pose.pose.position.y, yaw_of(m.pose.pose.orientation))

    def speed(self, i):
        with self.lock:
            m = self.truth.get(i)
        return None if m is None else math.hypot(m.twist.twist.linear.x, m.twist.twist.linear.y)

    def command(self, i, velocity, turn, mode):
        with self.lock:
            self.commands[i] = (velocity, turn, mode)

    def tick(self, stamp):
        """Publishes the commands every COMMAND_PERIOD_S of sim time; in lockstep reports when."""
        if self.next_command is not None and stamp < self.next_command:
            return
        with self.lock:
            commands = dict(self.commands)
        for i, c in commands.items():
            if c is None:
                continue
            msg = Command()
            msg.header.stamp = stamp
            msg.velocity, msg.turn, msg.mode = c
            try:
                self.pubs[i].publish(msg)
            except rospy.ROSException:  # shutting down
                return
        self.next_command = stamp + rospy.Duration(COMMAND_PERIOD_S)
        self.report(self.next_command)

    def report(self, until):
        if self.lockstep:
            try:
                self.progress_pub.publish(SimProgress(node=rospy.get_name(), until=until))
            except rospy.ROSException:  # shutting down
                pass


def wait_for(condition, timeout_s):
    """Polls `condition` for up to timeout_s of wall time."""
    start = time.time()
    while not rospy.is_shutdown() and time.time() - start < timeout_s:
        if condition():
            return True
        time.sleep(0.05)
    return condition()


def sim_now():
    return rospy.Time.now().to_sec()


def run_for_sim(seconds, timeout_s, check=None):
    """Waits `seconds` of simulated time (at most timeout_s of wall time), calling `check` often."""
    end = sim_now() + seconds
    start = time.time()
    while not rospy.is_shutdown() and sim_now() < end and time.time() - start < timeout_s:
        if check is not None:
            check()
        time.sleep(0.05)
    return sim_now() >= end
