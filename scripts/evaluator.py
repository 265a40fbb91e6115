#!/usr/bin/python3
"""evaluator node: measures a simulated exploration run from ground truth and the robots' maps.

Reads only (never feeds anything back): /sim/map, /sim/start_poses, per robot map, state,
base_pose_ground_truth, collision, mapper_status, and /team/links. Samples the explored area at a
fixed sim-time period, ends the run when every navigator reports FINISHED (or on the time limit),
writes the run's JSON (and <stem>.map.npz with the final maps) and publishes /eval/result. The
measures themselves live in coop_eval.metrics (ROS-free); this file only adapts messages.
"""

import json
import os
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402
import rosgraph  # noqa: E402
import rospy  # noqa: E402
from rospy.numpy_msg import numpy_msg  # noqa: E402
from nav_msgs.msg import OccupancyGrid, Odometry  # noqa: E402
from std_msgs.msg import Bool, Float64, String  # noqa: E402
from std_srvs.srv import Empty  # noqa: E402
from coop_explore.msg import LinkStatistics, MapperStatus, RobotState  # noqa: E402

from coop_eval import conversions, metrics, topics  # noqa: E402

NODE_PARAMS = ("robots", "robot_radius_m", "sample_period_s", "time_limit_s",
               "coverage_thresholds", "accuracy_tolerance_m", "trajectory_min_step_m",
               "finish_hold_s")
IO_PARAMS = ("output", "shutdown_on_finish", "run_info", "git_revision", "progress_period_s",
             "start_gate", "start_gate_topics", "start_gate_timeout_s")


def read_options():
    """Private params -> (EvaluatorOptions, io dict); refuses unknown names."""
    defaults = metrics.EvaluatorOptions()
    values = {}
    for name in NODE_PARAMS:
        values[name] = rospy.get_param("~" + name, getattr(defaults, name))
    if isinstance(values["robots"], float) and values["robots"].is_integer():
        values["robots"] = int(values["robots"])
    values["coverage_thresholds"] = list(values["coverage_thresholds"])
    options = metrics.EvaluatorOptions(**values)
    io = {
        "output": rospy.get_param("~output", ""),
        "shutdown_on_finish": bool(rospy.get_param("~shutdown_on_finish", True)),
        "run_info": rospy.get_param("~run_info", {}),
        "git_revision": rospy.get_param("~git_revision", ""),
        "progress_period_s": float(rospy.get_param("~progress_period_s", 2.0)),
        "start_gate": bool(rospy.get_param("~start_gate", False)),
        "start_gate_topics": list(rospy.get_param("~start_gate_topics",
                                                  ["state", "map", "cmd_vel"])),
        "start_gate_timeout_s": float(rospy.get_param("~start_gate_timeout_s", 120.0)),
    }
    private = rospy.get_name() + "/"
    unknown = sorted(n[len(private):] for n in rospy.get_param_names()
                     if n.startswith(private) and n[len(private):].split("/")[0]
                     not in NODE_PARAMS + IO_PARAMS)
    return options, io, unknown


def git_revision():
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    try:
        rev = subprocess.run(["git", "-C", repo, "rev-parse", "HEAD"], capture_output=True,
                             text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", repo, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return (rev + ("+dirty" if dirty else "")) if rev else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


class EvaluatorNode:
    def __init__(self, options, io):
        self.io = io
        self.lock = threading.Lock()
        self.core = metrics.RunEvaluator(options)
        self.n = options.robots
        self.gt_msg = None
        self.starts = None
        self.have_truth = False
        self.done = False
        self.wall_start = time.time()
        self.sim_start = None
        self.last_progress_wall = 0.0
        self.pub_coverage = rospy.Publisher(topics.EVAL_COVERAGE, Float64, queue_size=1)
        self.pub_progress = rospy.Publisher(topics.EVAL_PROGRESS, String, queue_size=1)
        self.pub_result = rospy.Publisher(topics.EVAL_RESULT, String, queue_size=1, latch=True)
        self.subs = [
            rospy.Subscriber(topics.SIM_MAP, numpy_msg(OccupancyGrid), self.on_truth_map,
                             queue_size=1),
            rospy.Subscriber(topics.SIM_START_POSES, String, self.on_starts, queue_size=1),
            rospy.Subscriber(topics.TEAM_LINKS, LinkStatistics, self.on_links, queue_size=50),
        ]
        for r in range(self.n):
            t = lambda name, r=r: topics.robot_topic(r, name)  # noqa: E731
            self.subs += [
                rospy.Subscriber(t(topics.ROBOT_MAP), numpy_msg(OccupancyGrid),
                                 self.on_map, r, queue_size=1),
                rospy.Subscriber(t(topics.ROBOT_STATE), RobotState, self.on_state, r,
                                 queue_size=20),
                rospy.Subscriber(t(topics.ROBOT_GROUND_TRUTH), Odometry, self.on_pose, r,
                                 queue_size=20),
                rospy.Subscriber(t(topics.ROBOT_COLLISION), Bool, self.on_collision, r,
                                 queue_size=20),
                rospy.Subscriber(t(topics.ROBOT_MAPPER_STATUS), MapperStatus,
                                 self.on_mapper_status, r, queue_size=5),
            ]
        self.timer = rospy.Timer(rospy.Duration(options.sample_period_s), self.on_sample)
        rospy.on_shutdown(self.on_shutdown)
        self.start_gate = "off"
        if io["start_gate"]:
            threading.Thread(target=self.open_start_gate, daemon=True).start()

    # -- start gate -----------------------------------------------------------------------------

    def open_start_gate(self):
        """The simulator starts paused; resume it once every robot's nodes publish their topics
        (and the ground truth is in), so no robot loses sim time to a slow start. The run starts
        then."""
        wanted = {topics.robot_topic(r, name) for r in range(self.n)
                  for name in self.io["start_gate_topics"]}
        master = rosgraph.Master(rospy.get_name())
        deadline = time.time() + self.io["start_gate_timeout_s"]
        missing = wanted
        while not rospy.is_shutdown() and time.time() < deadline:
            try:
                published = {t for t, _ in master.getSystemState()[0]}
            except Exception as e:  # noqa: BLE001 (master unreachable: retry)
                rospy.logwarn_throttle(10, "evaluator: start gate: %s" % e)
                published = set()
            missing = wanted - published
            with self.lock:
                ready = self.have_truth
            if not missing and ready:
                break
            time.sleep(0.25)
        if rospy.is_shutdown():
            return
        if missing:
            # A node that never came up (e.g. one that refused a parameter and exited) would
            # leave its robot idle until the time limit: end the run now, saying which.
            reason = ("start gate: after %.0f s (wall) still no publisher of %s: a node did not "
                      "start (see its log)" % (self.io["start_gate_timeout_s"], sorted(missing)))
            rospy.logerr("evaluator: %s", reason)
            self.start_gate = "timeout, missing %s" % sorted(missing)
            with self.lock:
                self.core.abort(rospy.get_time(), reason)
            self.finish()
            return
        else:
            time.sleep(1.0)  # let the subscriptions of the new publishers connect
            self.start_gate = "opened"
        try:
            rospy.wait_for_service(topics.SIM_RESUME, timeout=30.0)
            rospy.ServiceProxy(topics.SIM_RESUME, Empty)()
        except (rospy.ROSException, rospy.ServiceException) as e:
            rospy.logerr("evaluator: cannot resume the simulation: %s", e)
            self.start_gate = "resume failed: %s" % e
            return
        t = rospy.get_time()
        with self.lock:
            self.core.set_start_time(t)
        self.wall_start = time.time()
        self.sim_start = t
        rospy.loginfo("evaluator: every node is up, simulation resumed at %.2f s", t)

    # -- ground truth ---------------------------------------------------------------------------

    def on_truth_map(self, msg):
        with self.lock:
            self.gt_msg = msg
            self.try_set_truth()

    def on_starts(self, msg):
        starts, why = conversions.starts_from_msg(msg)
        if starts is None:
            rospy.logerr_throttle(10, "evaluator: bad %s: %s" % (topics.SIM_START_POSES, why))
            return
        with self.lock:
            self.starts = starts
            self.try_set_truth()

    def try_set_truth(self):
        if self.gt_msg is None or self.starts is None or self.have_truth:
            return
        grid, why = conversions.grid_from_msg(self.gt_msg)
        if grid is None:
            rospy.logerr_throttle(10, "evaluator: bad %s: %s" % (topics.SIM_MAP, why))
            return
        try:
            self.core.set_ground_truth(grid, self.starts)
        except ValueError as e:
            rospy.logerr_throttle(10, "evaluator: cannot use the ground truth: %s" % e)
            return
        self.have_truth = True
        r = self.core.reachable
        rospy.loginfo("evaluator: reachable free area %.1f m^2 (%d cells) from %d starts",
                      r.area_m2, int(r.mask.sum()), self.n)
        if r.unreachable_starts:
            rospy.logwarn("evaluator: start poses %s have no free space around them",
                          r.unreachable_starts)

    # -- robots ---------------------------------------------------------------------------------

    def guarded(self, what, fn, *args):
        try:
            with self.lock:
                fn(*args)
        except ValueError as e:
            rospy.logwarn_throttle(10, "evaluator: dropped %s: %s" % (what, e))

    def on_map(self, msg, robot):
        grid, why = conversions.grid_from_msg(msg)
        if grid is None:
            rospy.logwarn_throttle(10, "evaluator: dropped map of robot %d: %s" % (robot, why))
            return
        self.guarded("map", self.core.on_map, robot, grid, rospy.get_time())

    def on_state(self, msg, robot):
        t = conversions.stamp_or(msg.header.stamp, rospy.get_time())
        if msg.robot_id != robot:
            rospy.logwarn_throttle(10, "evaluator: state on robot_%d's topic says robot_id %d"
                                   % (robot, msg.robot_id))
        self.guarded("state", self.core.on_state, robot, int(msg.status), t)
        self.check_end(t)

    def on_pose(self, msg, robot):
        p = msg.pose.pose.position
        t = conversions.stamp_or(msg.header.stamp, rospy.get_time())
        self.guarded("ground-truth pose", self.core.on_pose, robot, p.x, p.y, t)

    def on_collision(self, msg, robot):
        if msg.data:
            self.guarded("collision", self.core.on_collision, robot, rospy.get_time())

    def on_mapper_status(self, msg, robot):
        self.guarded("mapper status", self.core.on_mapper_status, robot, msg.total_keyframes,
                     list(msg.keyframes_per_robot), msg.loop_closures, msg.optimizations)

    def on_links(self, msg):
        (a, b, stats), _ = conversions.link_stats_from_msg(msg)
        self.guarded("link statistics", self.core.on_link_statistics, a, b, stats)

    # -- sampling and the end -------------------------------------------------------------------

    def on_sample(self, event):
        if self.done or (self.io["start_gate"] and self.start_gate == "off"):
            return
        t = rospy.get_time()
        if self.sim_start is None:
            self.sim_start = t
        with self.lock:
            if not self.have_truth:
                rospy.logwarn_throttle(30, "evaluator: waiting for %s and %s"
                                       % (topics.SIM_MAP, topics.SIM_START_POSES))
                return
            coverage = self.core.sample(t)
        self.pub_coverage.publish(Float64(coverage))
        wall = time.time()
        if wall - self.last_progress_wall >= self.io["progress_period_s"]:
            self.last_progress_wall = wall
            self.publish_progress(t, coverage, wall)
        self.check_end(t)

    def progress(self, t, coverage, wall):
        elapsed = wall - self.wall_start
        sim = t - (t if self.sim_start is None else self.sim_start)
        return {"sim_time_s": round(t, 2), "coverage": round(coverage, 4),
                "real_time_factor": round(sim / elapsed, 2) if elapsed > 0 else None,
                "wall_s": round(elapsed, 1), "status": [None if s is None else
                                                        metrics.STATUS_NAMES[s]
                                                        for s in self.core.status]}

    def publish_progress(self, t, coverage, wall):
        p = self.progress(t, coverage, wall)
        self.pub_progress.publish(String(json.dumps(p)))
        if self.io["output"]:
            try:
                write_atomic(self.io["output"] + ".progress", json.dumps(p) + "\n")
            except OSError:
                pass

    def check_end(self, t):
        with self.lock:
            if self.done or not self.have_truth or not self.core.check_end(t):
                return
        self.finish()

    def finish(self):
        with self.lock:
            if self.done:
                return
            self.done = True
            if self.core.outcome == "finished" or self.core.outcome == "failed":
                self.core.sample(self.core.end_time_s)   # the coverage at the finish
            result = self.core.result()
            union, _ = self.core.final_values()
            gt = self.core.ground_truth
            starts = self.core.starts
        wall = time.time() - self.wall_start
        sim = (result["end_time_s"] or 0) - (self.sim_start or 0)
        result.update({
            "run": self.io["run_info"],
            "git_revision": self.io["git_revision"] or git_revision(),
            "parameters": self.io["parameters"],
            "wall_time_s": round(wall, 2),
            "start_gate": self.start_gate,
            "real_time_factor": round(sim / wall, 2) if wall > 0 else None,
        })
        text = json.dumps(result, sort_keys=True, default=float)
        if self.io["output"]:
            out = self.io["output"]
            os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
            write_atomic(out, text + "\n")
            if gt is not None:
                stem = out[:-5] if out.endswith(".json") else out
                np.savez_compressed(stem + ".map.npz", ground_truth=gt.data, union=union,
                                    resolution_m=gt.resolution_m,
                                    origin=np.array([gt.origin_x, gt.origin_y]),
                                    starts=np.array(starts))
            rospy.loginfo("evaluator: %s after %.1f s sim (coverage %.1f %%): wrote %s",
                          result["outcome"], result["duration_s"] or 0,
                          100 * result["coverage_at_end"], out)
        self.pub_result.publish(String(text))
        if self.io["shutdown_on_finish"] and not rospy.is_shutdown():
            # Wall-clock timer: sim time may stop with the simulator.
            threading.Timer(0.5, rospy.signal_shutdown, args=("run ended",)).start()

    def on_shutdown(self):
        if not self.done:
            with self.lock:
                self.core.abort(rospy.get_time(), "evaluator shut down before the run ended")
            try:
                self.finish()
            except Exception as e:  # noqa: BLE001 (a best-effort record at shutdown)
                sys.stderr.write("evaluator: could not write the partial result: %s\n" % e)


def main():
    rospy.init_node("evaluator")
    options, io, unknown = read_options()
    problems = options.validate()
    if unknown:
        problems.append("unknown parameters: %s" % ", ".join(unknown))
    if problems:
        rospy.logfatal("evaluator: refusing to start: %s", "; ".join(problems))
        sys.exit(2)
    # Every parameter of the run (all nodes'), read now: roslaunch set them before starting us.
    io["parameters"] = {k: v for k, v in rospy.get_param("/", {}).items()
                        if k not in ("roslaunch", "run_id")}
    EvaluatorNode(options, io)
    rospy.spin()


if __name__ == "__main__":
    main()
