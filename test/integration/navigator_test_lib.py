"""Shared helpers of the navigator's rostests: ground-truth shortest paths, collision and travel
counters per robot, move_base goals. Imported by navigator_*_test.py (same folder)."""

import math
import threading
import time

import actionlib
import cv2
import numpy as np
import rospy
from actionlib.action_client import CommState
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Odometry
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from std_msgs.msg import Bool
from coop_explore.msg import RobotState

# 16-connected moves (one per undirected pair) and the cells each one crosses.
_MOVES = [((1, 0), []), ((0, 1), []), ((1, 1), [(1, 0), (0, 1)]), ((1, -1), [(1, 0), (0, -1)]),
          ((2, 1), [(1, 0), (1, 1)]), ((1, 2), [(0, 1), (1, 1)]),
          ((2, -1), [(1, 0), (1, -1)]), ((1, -2), [(0, -1), (1, -1)])]


class GroundTruth:
    """Shortest paths for the robot centre on the simulator's map: cells farther than
    `clearance_m` from every obstacle cell, 16-connected (within 3 % of the any-angle length)."""

    def __init__(self, msg, clearance_m):
        self.res = msg.info.resolution
        self.ox, self.oy = msg.info.origin.position.x, msg.info.origin.position.y
        self.w, self.h = msg.info.width, msg.info.height
        grid = np.array(msg.data, dtype=np.int16).reshape(self.h, self.w)
        not_obstacle = (grid < 50).astype(np.uint8)
        clearance = cv2.distanceTransform(not_obstacle, cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * self.res
        self.passable = (clearance > clearance_m) & (grid == 0)
        rows, cols, lengths = [], [], []
        index = np.arange(self.w * self.h).reshape(self.h, self.w)
        for (dx, dy), crossed in _MOVES:
            ok = self._shifted(self.passable, 0, 0, dx, dy) & self._shifted(self.passable, dx, dy, dx, dy)
            for cx, cy in crossed:
                ok &= self._shifted(self.passable, cx, cy, dx, dy)
            a = self._shifted(index, 0, 0, dx, dy)[ok]
            b = self._shifted(index, dx, dy, dx, dy)[ok]
            rows.append(a)
            cols.append(b)
            lengths.append(np.full(a.shape, math.hypot(dx, dy) * self.res))
        n = self.w * self.h
        self.graph = coo_matrix((np.concatenate(lengths), (np.concatenate(rows), np.concatenate(cols))),
                                shape=(n, n)).tocsr()

    def _shifted(self, array, sx, sy, dx, dy):
        """array[y + sy, x + sx] over the cells (x, y) for which both (x, y) and (x + dx, y + dy)
        and (x + sx, y + sy) lie in the grid (x0..x1 fixed by the move (dx, dy))."""
        x0, x1 = max(0, -dx), self.w - max(0, dx)
        y0, y1 = max(0, -dy), self.h - max(0, dy)
        return array[y0 + sy:y1 + sy, x0 + sx:x1 + sx]

    def cell(self, x, y):
        cx, cy = int(math.floor((x - self.ox) / self.res)), int(math.floor((y - self.oy) / self.res))
        return cy * self.w + cx

    def is_passable(self, x, y):
        c = self.cell(x, y)
        return bool(self.passable.flat[c])

    def shortest(self, start, goal):
        """Shortest path length (m) between two points, inf if not connected."""
        distances = dijkstra(self.graph, directed=False, indices=self.cell(*start))
        return float(distances[self.cell(*goal)])


def wait_ground_truth(clearance_m, timeout_s=60.0):
    msg = rospy.wait_for_message("/sim/map", OccupancyGrid, timeout=timeout_s)
    return GroundTruth(msg, clearance_m)


class RobotWatch:
    """Counts collisions and accumulates the ground-truth travel of one robot."""

    def __init__(self, robot_id):
        self.lock = threading.Lock()
        self.collisions = 0
        self.travelled_m = 0.0
        self.pose = None
        self.navigator_has_pose = False
        ns = "/robot_%d/" % robot_id
        rospy.Subscriber(ns + "collision", Bool, self._on_collision, queue_size=10)
        rospy.Subscriber(ns + "base_pose_ground_truth", Odometry, self._on_pose, queue_size=50)
        # The navigator publishes its state only once it has the robot's pose (tf map -> base).
        rospy.Subscriber(ns + "state", RobotState, self._on_state, queue_size=1)
        self.client = actionlib.SimpleActionClient(ns + "move_base", MoveBaseAction)

    def _on_state(self, _msg):
        self.navigator_has_pose = True

    def _on_collision(self, msg):
        if msg.data:
            with self.lock:
                self.collisions += 1

    def _on_pose(self, msg):
        p = (msg.pose.pose.position.x, msg.pose.pose.position.y)
        with self.lock:
            if self.pose is not None:
                self.travelled_m += math.hypot(p[0] - self.pose[0], p[1] - self.pose[1])
            self.pose = p

    def wait_ready(self, timeout_s=60.0):
        """Waits (in wall time: in lockstep the simulated clock may race ahead before the robot
        nodes have joined) for the ground truth, the navigator's pose (its `state`) and its
        move_base server: a goal sent before the navigator has a pose is refused."""
        end = time.time() + timeout_s
        while not rospy.is_shutdown() and time.time() < end:
            if (self.pose is not None and self.navigator_has_pose and
                    self.client.wait_for_server(rospy.Duration(0.2))):
                return True
            time.sleep(0.1)
        return False

    def reset_travel(self):
        with self.lock:
            self.travelled_m = 0.0

    def send(self, x, y, yaw=None):
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x = x
        goal.target_pose.pose.position.y = y
        if yaw is None:
            goal.target_pose.pose.orientation.w = 0.0  # all-zero quaternion: any heading
        else:
            goal.target_pose.pose.orientation.z = math.sin(yaw / 2)
            goal.target_pose.pose.orientation.w = math.cos(yaw / 2)
        self.client.send_goal(goal)

    def wait(self, timeout_s):
        """(state, text) of the goal after at most timeout_s of sim time. Read from the goal
        handle, not from SimpleActionClient's state: for a goal the server ends at once, the
        transition can arrive before send_goal has stored the handle, and SimpleActionClient then
        drops it ("Got a transition callback on a goal handle that we're not tracking",
        ros/actionlib#206) and its wait_for_result never returns (a refused goal timed out so)."""
        end = rospy.get_time() + timeout_s
        while not rospy.is_shutdown():
            handle = self.client.gh
            if handle is not None and handle.get_comm_state() == CommState.DONE:
                return handle.get_goal_status(), handle.get_goal_status_text()
            if rospy.get_time() >= end:
                break
            rospy.sleep(0.05)
        return GoalStatus.ACTIVE, "timeout"
