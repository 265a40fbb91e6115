"""The runner's clean-up: nothing of a run outlives it."""

import os
import subprocess
import time
import unittest

import sys  # noqa: E402
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))  # nosetests -P adds no path
import helpers  # noqa: F401
from coop_eval import runner


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie (exited, not yet reaped by its parent) is gone for our purpose.
    with open("/proc/%d/stat" % pid) as f:
        return f.read().split(")")[-1].split()[0] != "Z"


class ReapGroupTest(unittest.TestCase):
    def test_a_process_left_behind_by_the_launch_is_stopped(self):
        # The "launch" exits at once and leaves a child behind (as a rosmaster is when roslaunch
        # dies at start-up), even one that ignores SIGTERM.
        proc = subprocess.Popen(["bash", "-c", "(trap '' TERM; sleep 60) & echo $!; exit 3"],
                                stdout=subprocess.PIPE, start_new_session=True)
        child = int(proc.stdout.readline())
        self.assertEqual(proc.wait(), 3)
        self.assertTrue(alive(child))
        self.assertGreaterEqual(runner.reap_group(proc.pid), 1)
        deadline = time.time() + 5.0
        while alive(child) and time.time() < deadline:
            time.sleep(0.05)
        self.assertFalse(alive(child))

    def test_nothing_left_nothing_signalled(self):
        proc = subprocess.Popen(["true"], start_new_session=True)
        proc.wait()
        self.assertEqual(runner.reap_group(proc.pid), 0)


if __name__ == "__main__":
    unittest.main()
