"""Runs one simulation run in its own roscore and records what came of it.

Each run: a free port from the configured range (checked by binding it, and never handed to two
runs of this process at once), `roslaunch -p <port>` (which starts the run's own master) of
sim_team.launch with the evaluator writing runs/<id>.json, ROS_HOME and ROS_LOG_DIR in
logs/<id>/. A run that outlives its wall-clock limit is interrupted (the evaluator then writes
what it has) and recorded as a timeout; a launch that ends without a result (a required node
died) is recorded as crashed, with the tail of its logs.
"""

import glob
import json
import os
import re
import signal
import socket
import subprocess
import threading
import time

from coop_eval import batch

_ports_lock = threading.Lock()
_ports_in_use = set()


def port_is_free(port):
    for family, addr in ((socket.AF_INET, "127.0.0.1"), (socket.AF_INET, "0.0.0.0")):
        s = socket.socket(family, socket.SOCK_STREAM)
        try:
            s.bind((addr, port))
        except OSError:
            return False
        finally:
            s.close()
    return True


def acquire_port(first, last):
    """A free port in [first, last] not held by another run of this process; None if none."""
    with _ports_lock:
        for p in range(first, last + 1):
            if p not in _ports_in_use and port_is_free(p):
                _ports_in_use.add(p)
                return p
    return None


def release_port(port):
    with _ports_lock:
        _ports_in_use.discard(port)


def launch_command(spec, port, cfg, json_path):
    """The roslaunch command line of a run."""
    args = {
        "world": spec.world,
        "robots": spec.robots,
        "strategy": spec.strategy,
        "seed": spec.seed,
        "speed": cfg["speed"],
        "explore": "true",
        "eval_output": json_path,
        "time_limit_s": cfg["time_limit_s"],
        "end_on_finish": "true",
        "required": "true",
        "run_id": spec.id,
    }
    for k, v in (cfg.get("launch_args") or {}).items():
        args[k] = v
    return ["roslaunch", "-p", str(port), "--skip-log-check", "coop_explore", "sim_team.launch"] + \
        ["%s:=%s" % (k, v) for k, v in args.items()]


ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]|\x1b\][^\x07]*\x07")
ERROR_WORDS = ("FATAL", "ERROR", "Traceback", "terminate", "Segmentation", "Aborted", "has died")


def clean(line):
    return ANSI.sub("", line).rstrip()


def log_tail(log_dir, lines=15):
    """The error lines and the last lines of the launch output, and the error lines of every
    node log."""
    out = []
    launch_log = os.path.join(log_dir, "launch.log")
    if os.path.exists(launch_log):
        with open(launch_log, errors="replace") as f:
            text = [clean(l) for l in f]
        out += ["[launch.log] " + l for l in text if any(w in l for w in ERROR_WORDS)][-20:]
        out += ["[launch.log] " + l for l in text[-lines:]]
    for path in sorted(glob.glob(os.path.join(log_dir, "**", "*.log"), recursive=True)):
        if path == launch_log or os.path.basename(path).startswith(("roslaunch", "master", "rosout")):
            continue
        try:
            with open(path, errors="replace") as f:
                text = f.readlines()
        except OSError:
            continue
        bad = [clean(l) for l in text if any(w in l for w in ERROR_WORDS)]
        if bad:
            out += ["[%s] %s" % (os.path.relpath(path, log_dir), l) for l in bad[-5:]]
    return out


def died_processes(log_dir):
    launch_log = os.path.join(log_dir, "launch.log")
    if not os.path.exists(launch_log):
        return []
    with open(launch_log, errors="replace") as f:
        return [clean(l).strip("=") for l in f if "has died" in l and "REQUIRED" in l]


def stop(proc, grace_s=20.0):
    """SIGINT to the launch's process group (nodes shut down cleanly, the evaluator writes its
    partial result), then SIGTERM, then SIGKILL."""
    for sig, wait in ((signal.SIGINT, grace_s), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        if proc.poll() is not None:
            return
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            pass


def reap_group(pgid):
    """Stops whatever of a run's process group outlived its roslaunch (a rosmaster or a node left
    behind when the launch died at start-up would hold the port and the CPU): SIGTERM, then
    SIGKILL. Returns the number of signals that reached a process."""
    reached = 0
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(pgid, sig)
            reached += 1
        except ProcessLookupError:
            return reached
        for _ in range(20):
            try:
                os.killpg(pgid, 0)
            except ProcessLookupError:
                return reached
            time.sleep(0.1)
    return reached


def run_one(spec, out_dir, cfg, stop_event=None, progress=None):
    """Runs `spec`; returns its runs.jsonl record. `cfg`: speed, time_limit_s, wall_limit_s,
    port_range (first, last), launch_args. `progress(spec, dict)` is called with the evaluator's
    progress lines while the run goes."""
    run_dir = os.path.join(out_dir, "runs")
    log_dir = os.path.join(out_dir, "logs", spec.id)
    os.makedirs(run_dir, exist_ok=True)
    os.makedirs(log_dir, exist_ok=True)
    json_path = os.path.join(run_dir, spec.id + ".json")
    for stale in (json_path, json_path + ".progress"):
        if os.path.exists(stale):
            os.remove(stale)
    record = {"id": spec.id, "spec": spec.to_dict(), "started": time.time(),
              "files": {"json": os.path.relpath(json_path, out_dir),
                        "logs": os.path.relpath(log_dir, out_dir)}}
    port = None
    for _attempt in range(3):
        port = acquire_port(*cfg["port_range"])
        if port is not None:
            break
        time.sleep(2.0)
    if port is None:
        record.update(status=batch.CRASHED, reason="no free port in %d-%d" % cfg["port_range"])
        return record
    env = dict(os.environ)
    env.update(ROS_MASTER_URI="http://localhost:%d" % port, ROS_HOME=log_dir, ROS_LOG_DIR=log_dir)
    env.pop("ROS_IP", None)
    cmd = launch_command(spec, port, cfg, os.path.abspath(json_path))
    record["command"] = " ".join(cmd)
    record["port"] = port
    wall_limit = cfg["wall_limit_s"]
    stall_limit = cfg.get("stall_limit_s", 0)
    t_start = time.time()
    last_sim, last_advance = None, t_start
    interrupted = None
    stalled = False
    try:
        with open(os.path.join(log_dir, "launch.log"), "w") as log:
            proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                    start_new_session=True, cwd=log_dir)
            while proc.poll() is None:
                time.sleep(0.5)
                try:
                    with open(json_path + ".progress") as f:
                        p = json.loads(f.read())
                    if p.get("sim_time_s") != last_sim:
                        last_sim, last_advance = p.get("sim_time_s"), time.time()
                    if progress is not None:
                        progress(spec, p)
                except (OSError, ValueError):
                    pass
                if stop_event is not None and stop_event.is_set():
                    interrupted = "batch interrupted"
                elif wall_limit > 0 and time.time() - t_start > wall_limit:
                    interrupted = "wall-clock limit of %g s reached" % wall_limit
                elif stall_limit > 0 and time.time() - last_advance > stall_limit:
                    interrupted = "sim time stalled at %s s for %g s wall" % (last_sim, stall_limit)
                    stalled = True
                if interrupted:
                    stop(proc)
                    break
            returncode = proc.wait()
            if reap_group(proc.pid):
                record["reaped_leftovers"] = True
    finally:
        release_port(port)
    record["wall_time_s"] = round(time.time() - t_start, 2)
    record["returncode"] = returncode
    result = None
    if os.path.exists(json_path):
        try:
            with open(json_path) as f:
                result = json.load(f)
        except ValueError:
            result = None
    if result is not None:
        record["result"] = batch.summarize_result(result)
        outcome = result.get("outcome")
        npz = json_path[:-5] + ".map.npz"
        if os.path.exists(npz):
            record["files"]["npz"] = os.path.relpath(npz, out_dir)
    else:
        outcome = None
    if interrupted == "batch interrupted" or stalled:
        record.update(status=batch.CRASHED, reason=interrupted)
        record["log_tail"] = log_tail(log_dir)
    elif interrupted:
        record.update(status=batch.TIMEOUT, reason=interrupted)
    elif outcome in (batch.FINISHED, batch.FAILED, batch.TIMEOUT):
        record.update(status=outcome, reason=result.get("reason", ""))
    else:
        died = died_processes(log_dir)
        said = (result or {}).get("reason")  # e.g. the evaluator's start gate: a node did not start
        record.update(status=batch.CRASHED,
                      reason=("; ".join(died) if died else said if said else
                              "launch exited (code %s) without a result" % returncode))
        record["log_tail"] = log_tail(log_dir)
    return record
