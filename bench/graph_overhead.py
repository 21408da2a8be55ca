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
    return float(summary["wall_seconds"]), int(summary["steps"]), series, float(summary["cpu_seconds"]), 0.0


def read_bag(path):
    import rosbag
    with rosbag.Bag(path) as bag:
        end = next(m for _, m, _ in bag.read_messages(topics=["/run_end"]))
        series = [(m.step, m.axial) for _, m, _ in bag.read_messages(topics=["/cap_force"])]
    if end.status != "done":
        raise RuntimeError("graph run %s: %s" % (end.status, end.reason))
    steps = int(end.summary.split("\nsteps: ")[1].split()[0])
    return end.wall_seconds, steps, series, end.cpu_seconds, end.graph_seconds / end.wall_seconds


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_once(mode, depth, tmp, rep):
    """(growth-loop wall s, steps, cap series, sim thread CPU s, whole command CPU s)."""
    cpu0 = children_cpu()
    wall, steps, series, thread, share = run_command(mode, depth, tmp, rep)
    return wall, steps, series, thread, children_cpu() - cpu0, share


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
    threads = {m: [] for m in MODES}
    shares = {m: [] for m in MODES}
    steps = None
    reference = None
    for rep in range(a.reps):
        # Each rep starts with another way, so no way always runs first.
        for mode in MODES[rep % 3:] + MODES[:rep % 3]:
            wall, n, series, thread, cpu, share = run_once(mode, a.depth, tmp, rep)
            if reference is None:
                reference, steps = series, n
            if series != reference or n != steps:
                sys.exit("graph_overhead: %s rep %d gave another cap-force series than the "
                         "first run (%d vs %d records)" % (mode, rep, len(series), len(reference)))
            walls[mode].append(wall)
            cpus[mode].append(cpu)
            threads[mode].append(thread)
            shares[mode].append(share)
            print("rep %d %-9s %8.2f s  %8.0f steps/s  sim thread %7.2f CPU s  command %7.2f CPU s"
                  "  publishing %.2f %%" % (rep, mode, wall, n / wall, thread, cpu, 100 * share),
                  flush=True)
    ratios = {m: [g / b for g, b in zip(walls[m], walls["batch"])] for m in MODES[1:]}
    overhead = {m: statistics.median(r) - 1 for m, r in ratios.items()}
    # The least-disturbed run of each way: on a shared machine the minimum is the
    # estimate least affected by other load.
    overhead_min = {m: min(walls[m]) / min(walls["batch"]) - 1 for m in MODES[1:]}
    thread_ratio = {m: statistics.median(t / b for t, b in zip(threads[m], threads["batch"])) - 1
                    for m in MODES[1:]}
    result = {
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "machine": "%s, %d CPUs, %s" % (platform.processor() or platform.machine(),
                                        os.cpu_count(), platform.platform()),
        "experiment": "reference sample (1500 disks), grow_default.yaml, max_depth %g m" % a.depth,
        "steps": steps, "cap_records": len(reference), "reps": a.reps,
        "wall_seconds": walls, "cpu_seconds": cpus, "ratio_to_batch": ratios,
        "sim_thread_cpu_seconds": threads, "publishing_share": shares, "overhead_median": overhead,
        "overhead_of_minima": overhead_min, "sim_thread_cpu_overhead_median": thread_ratio,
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
             "Wall time is the growth loop's (what a researcher waits for). The simulation "
             "thread's CPU time (CLOCK_THREAD_CPUTIME_ID over the growth loop: the batch run's "
             "main thread, soil_sim's worker) is the cost of publishing on the simulation "
             "itself, and the measure least moved by other load on a shared machine. The "
             "command's CPU time is all its processes together (master, rosout, roslaunch "
             "start-up and the recorder included for the graph): what a node-hour costs. "
             "'Publishing' is the share of soil_sim's growth loop spent building and publishing "
             "messages and waiting for root_growth's answers, timed inside the loop: the graph's "
             "own cost on the simulation, measured within each run, so machine noise cancels.", "",
             "| way | growth-loop wall time [s], per rep | median | min | wall: graph / batch, median of per-rep ratios | wall: ratio of minima | sim thread CPU [s], median | sim thread CPU: graph / batch, median of per-rep ratios | command CPU [s], median | publishing, median share of the loop |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for m in MODES:
        per = ", ".join("%.1f" % w for w in walls[m])
        ratio = "1" if m == "batch" else "%.3f (%+.1f %%)" % (1 + overhead[m], 100 * overhead[m])
        rmin = "1" if m == "batch" else "%.3f (%+.1f %%)" % (1 + overhead_min[m], 100 * overhead_min[m])
        rthread = "1" if m == "batch" else "%.3f (%+.1f %%)" % (1 + thread_ratio[m],
                                                                 100 * thread_ratio[m])
        pub = "–" if m == "batch" else "%.2f %%" % (100 * statistics.median(shares[m]))
        lines.append("| %s | %s | %.1f | %.1f | %s | %s | %.1f | %s | %.1f | %s |" % (
            m, per, statistics.median(walls[m]), min(walls[m]), ratio, rmin,
            statistics.median(threads[m]), rthread, statistics.median(cpus[m]), pub))
    for path in [os.path.join(a.out, "GRAPH_OVERHEAD.md")] + ([a.doc] if a.doc else []):
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print("graph_overhead nodelets=%+.1f%% processes=%+.1f%% (wall, of minima: %+.1f%%, %+.1f%%; "
          "sim thread CPU: %+.1f%%, %+.1f%%; publishing share: %.2f%%, %.2f%%)" %
          (100 * overhead["nodelets"], 100 * overhead["processes"],
           100 * overhead_min["nodelets"], 100 * overhead_min["processes"],
           100 * thread_ratio["nodelets"], 100 * thread_ratio["processes"],
           100 * statistics.median(shares["nodelets"]), 100 * statistics.median(shares["processes"])))


if __name__ == "__main__":
    main()
