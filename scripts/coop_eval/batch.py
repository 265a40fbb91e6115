"""A batch of runs: the plan (worlds x robots x strategies x runs, seeds, shards), the results
file (runs.jsonl) and merging result folders. ROS-free."""

import json
import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, asdict

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# Statuses of a recorded run. A run with a result is never repeated by --resume; a crashed one is.
FINISHED, FAILED, TIMEOUT, CRASHED = "finished", "failed", "timeout", "crashed"
DONE_STATUSES = (FINISHED, FAILED, TIMEOUT)

DISPLAY_NAMES = {
    "nearest_frontier": "Nearest Frontier",
    "multiwave": "MultiWave",
    "multiwave_wait": "MultiWave+Wait",
    "minpos": "MinPos",
    "local_utility": "Local Utility",
    "global_utility": "Global Utility",
}


def display_name(strategy, robots=None):
    name = DISPLAY_NAMES.get(strategy, strategy.replace("_", " ").title())
    if robots == 1:
        return "Single robot (%s)" % name
    return name


def known_strategies(plugins_xml=os.path.join(REPO, "strategy_plugins.xml")):
    """The strategies exported by the package's pluginlib manifest, in its order (short names:
    'coop_explore/minpos' -> 'minpos')."""
    try:
        root = ET.parse(plugins_xml).getroot()
    except (OSError, ET.ParseError):
        return []
    libs = [root] if root.tag == "library" else root.findall("library")
    names = []
    for lib in libs:
        for c in lib.findall("class"):
            n = c.get("name", "")
            names.append(n.split("/", 1)[1] if "/" in n else n)
    return names


def known_worlds(worlds_dir=os.path.join(REPO, "worlds")):
    try:
        return sorted(f[:-5] for f in os.listdir(worlds_dir) if f.endswith(".yaml"))
    except OSError:
        return []


@dataclass(frozen=True)
class RunSpec:
    world: str
    strategy: str
    robots: int
    index: int      # 0-based repetition
    seed: int

    @property
    def id(self):
        world = re.sub(r"[^A-Za-z0-9_]+", "_", os.path.splitext(os.path.basename(self.world))[0])
        return "%s-%s-r%d-%03d" % (world, self.strategy, self.robots, self.index)

    def to_dict(self):
        d = asdict(self)
        d["id"] = self.id
        return d


def world_label(world):
    return os.path.splitext(os.path.basename(world))[0]


def plan(worlds, strategies, robots, runs, base_seed=0, single_robot_strategies=None):
    """Every run of a batch, in an order that keeps a partial batch balanced (repetition-major).

    Repetition i of every configuration uses seed base_seed + i, so strategies are compared on the
    same seeds. With one robot every strategy is the same search, so only
    `single_robot_strategies` (default: the first strategy) run, as the paper's reference case.
    """
    if runs < 1:
        raise ValueError("runs must be >= 1")
    if not worlds or not strategies or not robots:
        raise ValueError("worlds, strategies and robots must not be empty")
    if any(r < 1 for r in robots):
        raise ValueError("robots must be >= 1")
    single = list(single_robot_strategies) if single_robot_strategies else [strategies[0]]
    specs = []
    for i in range(runs):
        for world in worlds:
            for n in robots:
                for s in (single if n == 1 else strategies):
                    specs.append(RunSpec(world, s, n, i, base_seed + i))
    return specs


def parse_shard(text):
    """'K/N' (1 <= K <= N) -> (K, N); raises ValueError."""
    m = re.fullmatch(r"\s*(\d+)\s*/\s*(\d+)\s*", text or "")
    if not m:
        raise ValueError("shard '%s' is not K/N" % text)
    k, n = int(m.group(1)), int(m.group(2))
    if not (1 <= k <= n):
        raise ValueError("shard %d/%d: K must be in 1..N" % (k, n))
    return k, n


def shard(specs, k, n):
    """Every n-th run of the batch starting with the k-th (1-based): shards 1/n .. n/n partition
    the batch."""
    return [s for i, s in enumerate(specs) if i % n == k - 1]


# -- runs.jsonl --------------------------------------------------------------------------------

def read_records(path):
    """The records of a runs.jsonl; a later record of the same run id replaces an earlier one.
    Lines that are not valid JSON (e.g. cut off by a crash) are skipped and counted."""
    records = {}
    bad = 0
    try:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if not line:
                    continue
                try:
                    r = json.loads(line)
                    records[r["id"]] = r
                except (ValueError, KeyError, TypeError):
                    bad += 1
    except FileNotFoundError:
        pass
    return records, bad


def append_record(path, record):
    line = json.dumps(record, sort_keys=True) + "\n"
    with open(path, "a") as f:
        f.write(line)
        f.flush()
        os.fsync(f.fileno())


def pending(specs, records):
    """The specs without a result in `records` (crashed runs count as pending)."""
    return [s for s in specs if records.get(s.id, {}).get("status") not in DONE_STATUSES]


# Fields of a run's JSON kept in runs.jsonl (the full JSON stays in runs/<id>.json).
SUMMARY_FIELDS = (
    "outcome", "reason", "exploration_time_s", "duration_s", "start_time_s", "end_time_s",
    "time_to_coverage_s", "coverage_at_end", "coverage_per_robot_at_end", "reachable_area_m2",
    "explored_area_m2", "pose_graph_size", "pose_graph", "distance_m", "distance_total_m",
    "collisions", "collisions_total", "collision_events", "waiting_time_s", "final_status", "radio", "map_accuracy",
    "wall_time_s", "real_time_factor", "git_revision", "seed",
)


def summarize_result(result):
    """The part of a run's JSON that goes into runs.jsonl: headline figures and the coverage
    samples (for the area-over-time figure)."""
    out = {k: result.get(k) for k in SUMMARY_FIELDS if k in result}
    samples = result.get("samples", {})
    out["samples"] = {"t_s": samples.get("t_s", []), "coverage": samples.get("coverage", []),
                      "pose_graph_size": samples.get("pose_graph_size", [])}
    return out
