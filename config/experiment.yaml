# scripts/experiment defaults (every key is also a command-line option; the command line wins).

# Worlds: names of worlds/ or paths to world YAMLs. The paper's three environments.
worlds: [moon, hospital, parking]
# Strategies: names, or "all" (every class of strategy_plugins.xml).
strategies: all
# Team sizes; 1 is the paper's single-robot reference case (run with single_robot_strategies).
robots: [5]
single_robot_strategies: [nearest_frontier]
# Repetitions per configuration (the paper: 20). Repetition i uses seed `seed + i`.
runs: 20
seed: 0
# Simulator speed (sim time / wall time). 0 = lockstep: the simulator's clock waits for every
# operator, mapper and navigator (it never runs more than lockstep_lag_s, config/simulator.yaml,
# past the slowest), so the results do not depend on how fast the machine is; the run goes as
# fast as the nodes keep up. A speed > 0 paces the clock without waiting for the nodes (as real
# robots live): above what the machine sustains, mappers drop stale scans and operators brake.
# `scripts/bench team` compares speed 0 with speed 1 on the same seeds (docs/experiments.md).
speed: 0
# Sim-time limit of a run [s]: it is stopped and recorded as a timeout.
time_limit_s: 3600
# Wall-clock limit of a run [s]; 0 = 2 x time_limit_s / max(speed, 1) + 300.
wall_limit_s: 0
# A run whose sim time does not advance for this long (wall) is stopped and recorded as crashed [s].
stall_limit_s: 180
# Runs side by side, each with its own roscore.
jobs: 1
# Ports the runs' masters may use.
port_range: [20000, 29999]
# Extra sim_team.launch arguments for every run (e.g. radio: true, radio_range_m: 30).
launch_args: {}
