#!/usr/bin/python3
"""rostest of the simulator's lockstep (test/integration/sim_lockstep.test).

Participants: robot_2's operator and the deliberately slow wanderer (real nodes, reporting through
include/coop_explore/common/ros/sim_progress.h), and a participant of this test that reports once
and then goes silent, as a crashed node would.

The simulator may show a clock t only while every active node's last report u satisfies
t <= u + lag. This test sees the clock and the reports on separate connections, so a report may
reach it a little after a clock it allowed: a clock is a violation only if it is beyond the
node's latest report seen here by more than the lag plus a slack of a few report periods. Were
the simulator not waiting, it would run ahead of the slow wanderer by seconds.
"""

import threading
import time
import unittest

import rospy
import rostest
from coop_explore.msg import SimProgress
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Empty

SLACK_S = 0.3          # reports in flight to this test (the nodes report every 0.1 s)
DEAD = "/sim_lockstep_test/silent_node"
DEAD_UNTIL_S = 8.0     # the silent participant's report: the clock stops at 8.0 + lag
RUN_TO_S = 12.0
WAIT_S = 90.0


class Watcher:
    def __init__(self, lag_s):
        self.lag_s = lag_s
        self.lock = threading.Lock()
        self.latest = {}        # node -> latest until seen [s]
        self.first_seen = {}    # node -> clock when first seen
        self.clock = 0.0
        self.clock_wall = []    # (wall, clock)
        self.violations = []    # (clock, node, until)
        self.holds = {}         # node -> number of clocks beyond its until (within the lag)
        self.subs = [rospy.Subscriber("/sim/progress", SimProgress, self.on_progress,
                                      queue_size=500, tcp_nodelay=True),
                     rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=500,
                                      tcp_nodelay=True)]

    def on_progress(self, msg):
        with self.lock:
            self.latest[msg.node] = max(self.latest.get(msg.node, 0.0), msg.until.to_sec())
            self.first_seen.setdefault(msg.node, self.clock)

    def on_clock(self, msg):
        t = msg.clock.to_sec()
        with self.lock:
            self.clock = t
            self.clock_wall.append((time.time(), t))
            for node, until in self.latest.items():
                if node == DEAD:
                    continue  # checked on its own: it is dropped after the timeout
                if t > until + self.lag_s + SLACK_S:
                    self.violations.append((t, node, until))
                elif t > until:
                    self.holds[node] = self.holds.get(node, 0) + 1

    def now(self):
        with self.lock:
            return self.clock

    def wait_clock(self, t, wall_s):
        end = time.time() + wall_s
        while self.now() < t and time.time() < end and not rospy.is_shutdown():
            time.sleep(0.01)
        return self.now()


class LockstepTest(unittest.TestCase):
    def test_lockstep(self):
        lag_s = float(rospy.get_param("/simulator/lockstep_lag_s"))
        timeout_s = float(rospy.get_param("/simulator/lockstep_timeout_s"))
        self.assertTrue(rospy.get_param("/simulator/lockstep"))
        w = Watcher(lag_s)
        dead = rospy.Publisher("/sim/progress", SimProgress, queue_size=1, latch=True)
        report = SimProgress(node=DEAD, until=rospy.Time.from_sec(DEAD_UNTIL_S))
        dead.publish(report)
        rospy.wait_for_service("/sim/resume", 30.0)
        # Every participant is up (their start-up reports are latched) and the simulator hears us.
        end = time.time() + 30.0
        while time.time() < end and not (
                dead.get_num_connections() > 0 and
                {"/wander", "/robot_2/operator", DEAD} <= set(w.latest)):
            time.sleep(0.1)
        self.assertIn("/wander", w.latest)
        self.assertIn("/robot_2/operator", w.latest)
        time.sleep(1.0)
        rospy.ServiceProxy("/sim/resume", Empty)()

        # 1. The silent participant holds the clock at DEAD_UNTIL_S + lag ...
        reached = w.wait_clock(DEAD_UNTIL_S + lag_s - 0.05, WAIT_S)
        self.assertGreaterEqual(reached, DEAD_UNTIL_S + lag_s - 0.05)
        held_wall = time.time()
        time.sleep(0.5 * timeout_s)
        self.assertLessEqual(w.now(), DEAD_UNTIL_S + lag_s + 1e-6,
                             "the clock did not wait for the silent participant")
        # ... until it is dropped after the timeout: then the clock goes on.
        after = w.wait_clock(DEAD_UNTIL_S + lag_s + 0.5, 3.0 * timeout_s + 10.0)
        self.assertGreater(after, DEAD_UNTIL_S + lag_s + 0.4,
                           "the silent participant was never dropped")
        self.assertGreaterEqual(time.time() - held_wall, 0.9 * timeout_s,
                                "dropped before the timeout")

        def holds(node, hold_s, message):
            """`node` reports 1 s ahead of the clock: the clock gets there (less the lag) and
            stays for hold_s of wall time; then a report far ahead releases it."""
            until = w.now() + 1.0
            dead.publish(SimProgress(node=node, until=rospy.Time.from_sec(until)))
            self.assertGreaterEqual(w.wait_clock(until + lag_s - 0.05, WAIT_S), until + lag_s - 0.05)
            time.sleep(hold_s)
            self.assertLessEqual(w.now(), until + lag_s + 1e-6, message)
            dead.publish(SimProgress(node=node, until=rospy.Time.from_sec(1e6)))
            time.sleep(0.5)

        # 2. It reports again: it is back and holds the clock again.
        holds(DEAD, 0.5 * timeout_s, "the rejoined participant does not hold the clock")
        # 2b. A participant that holds the clock beyond the timeout but still runs (this test
        # node: the master knows it and it answers on its API) is waited for, not dropped.
        holds(rospy.get_name(), 1.5 * timeout_s, "a slow participant that still runs was dropped")

        # 3. The run goes on at the slow wanderer's pace, never ahead of anyone by more than the lag.
        self.assertGreaterEqual(w.wait_clock(RUN_TO_S, WAIT_S), RUN_TO_S)
        with w.lock:
            violations = list(w.violations)
            holds = dict(w.holds)
            latest = dict(w.latest)
        self.assertEqual(violations[:5], [], "clock ahead of a node's progress (clock, node, "
                         "latest report)")
        # Not vacuous: both real nodes moved on with the clock, and the slow wanderer did hold it.
        for node in ("/wander", "/robot_2/operator"):
            self.assertGreater(latest[node], RUN_TO_S - 1.0, node)
        self.assertGreater(holds.get("/wander", 0), 10, holds)


if __name__ == "__main__":
    rospy.init_node("sim_lockstep_test")
    rostest.rosrun("coop_explore", "sim_lockstep", LockstepTest)
