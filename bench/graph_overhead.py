#!/usr/bin/python3
"""What the ROS node graph costs over the ROS-free batch run of the same experiment.

Runs the same root experiment (the bundled reference sample, config/grow_default.yaml
with root.max_depth = DEPTH, default 6 mm) three ways, alternating them rep by
rep, each rep starting with the next way (default 5 reps):

  batch      rhizodem_cli grow (CSV files, no ROS)
  nodelets   experiment.launch nodelets:=true  (one process, zero-copy, recorder on)
  processes  experiment.launch nodelets:=false (three processes, TCP, recorder on)

and compares the wall time of the growth loop (batch: summary.yaml wall_seconds;
graph: soil_sim's RunEnd.wall_seconds, from the first step to the last, the
recorder writing the bag meanwhile). The graph publishes at the launch file's
default decimation (cap force every 10 steps, particles and contacts every
20000, root state every 1000). Every run is checked: the graph's cap-force
series must equal the batch run's.

Writes OUT/graph_overhead.json and OUT/GRAPH_OVERHEAD.md, and ends with

    graph_overhead nodelets=<+x.x%> processes=<+y.y%>

(medians of the per-rep ratios graph/batch − 1, then the same from the fastest
run of each way). Needs a built workspace
(scripts/rhizodem build); do not rebuild while it runs.
"""
import argparse
import csv
import datetime
import json
import os
import platform
import resource
import socket
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
WS = os.path.join(REPO, ".ws")
CLI = os.path.join(WS, "devel", "lib", "rhizodem", "rhizodem_cli")
SAMPLE = os.path.join(REPO, "config", "samples", "reference.sample")
SCENE = os.path.join(REPO, "config", "grow_default.yaml")
MODES = ("batch", "nodelets", "processes")


def ros_env(port):
    env = dict(os.environ)
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
    env.update(ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1",
               ROS_MASTER_URI="http://127.0.0.1:%d" % port, PYENV_VERSION="system")
    return env


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def read_batch(out):
    summary = {}
    with open(os.path.join(out, "summary.yaml")) as f:
        for line in f:
            if ":" in line and not line.startswith("#"):
                k, v = line.split(":", 1)
                summary[k.strip()] = v.split("#")[0].strip()
    with open(os.path.join(out, "cap_force.csv")) as f:
        series = [(int(r["step"]), float(r["axial"])) for r in csv.DictReader(f)]
    return float(summary["wall_seconds"]), int(summary["steps"]), series


def read_bag(path):
    import rosbag
    with rosbag.Bag(path) as bag:
        end = next(m for _, m, _ in bag.read_messages(topics=["/run_end"]))
        series = [(m.step, m.axial) for _, m, _ in bag.read_messages(topics=["/cap_force"])]
    if end.status != "done":
        raise RuntimeError("graph run %s: %s" % (end.status, end.reason))
    steps = int(end.summary.split("\nsteps: ")[1].split()[0])
    return end.wall_seconds, steps, series


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_once(mode, depth, tmp, rep):
    """(growth-loop wall seconds, steps, cap series, CPU seconds of the whole command)."""
    cpu0 = children_cpu()
    wall, steps, series = run_command(mode, depth, tmp, rep)
    return wall, steps, series, children_cpu() - cpu0


def run_command(mode, depth, tmp, rep):
    if mode == "batch":
        out = os.path.join(tmp, "batch%d" % rep)
        subprocess.run([CLI, "grow", SCENE, "--sample", SAMPLE, "-o", out, "--quiet",
                        "--set", "root.max_depth=%r" % depth], check=True,
                       stdout=subprocess.DEVNULL)
        return read_batch(out)
    bag = os.path.join(tmp, "%s%d.bag" % (mode, rep))
    port = free_port()
    cmd = ["bash", "-c", 'source "%s/devel/setup.bash" && exec roslaunch -p %d rhizodem '
           'experiment.launch nodelets:=%s max_depth:=%r bag:=%s progress_period:=1000'
           % (WS, port, "true" if mode == "nodelets" else "false", depth, bag)]
    with open(os.path.join(tmp, "%s%d.log" % (mode, rep)), "w") as log:
        subprocess.run(cmd, check=True, env=ros_env(port), stdout=log, stderr=subprocess.STDOUT)
    return read_bag(bag)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--depth", type=float, default=0.006, help="root.max_depth [m] (default 0.006)")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="depth 4 mm, 1 rep")
    ap.add_argument("--out", default=os.path.join(HERE, "out"))
    ap.add_argument("--doc", help="also write the report there (e.g. docs/GRAPH_OVERHEAD.md)")
    a = ap.parse_args()
    if a.quick:
        a.depth, a.reps = 0.004, 1
    if not os.access(CLI, os.X_OK):
        sys.exit("graph_overhead: %s missing: run scripts/rhizodem build first" % CLI)
    os.makedirs(a.out, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="rhizodem_graph_bench_")
    walls = {m: [] for m in MODES}
    cpus = {m: [] for m in MODES}
    steps = None
    reference = None
    for rep in range(a.reps):
        # Each rep starts with another way, so no way always runs first.
        for mode in MODES[rep % 3:] + MODES[:rep % 3]:
            wall, n, series, cpu = run_once(mode, a.depth, tmp, rep)
            if reference is None:
                reference, steps = series, n
            if series != reference or n != steps:
                sys.exit("graph_overhead: %s rep %d gave another cap-force series than the "
                         "first run (%d vs %d records)" % (mode, rep, len(series), len(reference)))
            walls[mode].append(wall)
            cpus[mode].append(cpu)
            print("rep %d %-9s %8.2f s  %8.0f steps/s  %8.2f CPU s" % (rep, mode, wall, n / wall, cpu),
                  flush=True)
    ratios = {m: [g / b for g, b in zip(walls[m], walls["batch"])] for m in MODES[1:]}
    overhead = {m: statistics.median(r) - 1 for m, r in ratios.items()}
    # The least-disturbed run of each way: on a shared machine the minimum is the
    # estimate least affected by other load.
    overhead_min = {m: min(walls[m]) / min(walls["batch"]) - 1 for m in MODES[1:]}
    result = {
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "machine": "%s, %d CPUs, %s" % (platform.processor() or platform.machine(),
                                        os.cpu_count(), platform.platform()),
        "experiment": "reference sample (1500 disks), grow_default.yaml, max_depth %g m" % a.depth,
        "steps": steps, "cap_records": len(reference), "reps": a.reps,
        "wall_seconds": walls, "cpu_seconds": cpus, "ratio_to_batch": ratios,
        "overhead_median": overhead, "overhead_of_minima": overhead_min,
    }
    with open(os.path.join(a.out, "graph_overhead.json"), "w") as f:
        json.dump(result, f, indent=1)
    lines = ["# Node graph overhead (bench/graph_overhead.py)", "",
             "Generated by `bench/graph_overhead.py` from real runs; do not edit by hand.", "",
             "Made by `bench/graph_overhead.py --depth %g --reps %d` on %s, %s." %
             (a.depth, a.reps, result["date"], result["machine"]), "",
             "Experiment: %s: %d steps, %d cap-force records; the graph also records the bag "
             "(particles and contacts every 20000 steps, root state every 1000). The three ways "
             "alternate rep by rep, each rep starting with the next one; every run gave the "
             "same cap-force series." %
             (result["experiment"], steps, len(reference)), "",
             "Wall time is the growth loop's (what a researcher waits for); CPU time is the whole "
             "command's, all its processes together (master, rosout and roslaunch start-up "
             "included for the graph), which is what a node-hour on a cluster costs.", "",
             "| way | growth-loop wall time [s], per rep | median | min | graph / batch: median of per-rep ratios | graph / batch: ratio of minima | CPU time of the command [s], median |",
             "|---|---|---|---|---|---|---|"]
    for m in MODES:
        per = ", ".join("%.1f" % w for w in walls[m])
        ratio = "1" if m == "batch" else "%.3f (%+.1f %%)" % (1 + overhead[m], 100 * overhead[m])
        rmin = "1" if m == "batch" else "%.3f (%+.1f %%)" % (1 + overhead_min[m], 100 * overhead_min[m])
        lines.append("| %s | %s | %.1f | %.1f | %s | %s | %.1f |" % (
            m, per, statistics.median(walls[m]), min(walls[m]), ratio, rmin,
            statistics.median(cpus[m])))
    for path in [os.path.join(a.out, "GRAPH_OVERHEAD.md")] + ([a.doc] if a.doc else []):
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print("graph_overhead nodelets=%+.1f%% processes=%+.1f%% (of minima: %+.1f%%, %+.1f%%)" %
          (100 * overhead["nodelets"], 100 * overhead["processes"],
           100 * overhead_min["nodelets"], 100 * overhead_min["processes"]))


if __name__ == "__main__":
    main()
