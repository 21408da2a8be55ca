#!/usr/bin/python3
"""How the cost per particle-step grows with the size of the data alone.

Copies of the bench's settled N = 1500 bed side by side (k = 1, 2, 4, ... 64 copies, every
other one mirrored, as the bench's control does: bench/scaling.py) have the same contacts
per disk at every N; only the arrays a step streams through grow, from well inside the
core's L2 cache to far beyond it. They are stepped in turn in one process by
`rhizodem_cli bench-ab` with the bench's real settled beds, so every size meets the same
spells of the machine. The curve parts the per-particle cost of issue #11's target
(N = 96000 against 1500) into what the larger data costs the code and what the larger
bed's own packing adds.

Needs the bench's beds (bench/out/bed*.data and bed*.sample: `scripts/rhizodem bench`) and
a built workspace; do not rebuild while it runs. Writes OUT/data_scaling.json and, with
--doc, a markdown page with the table and a figure (--figure).
"""
import argparse
import datetime
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from beds import read_lammps_data  # noqa: E402
from machine import code_version, machine_info  # noqa: E402
from runner import DEFAULT_CLI, DT, say  # noqa: E402
from scaling import bench_ab, copies_sample, tile_copies  # noqa: E402

# Bytes per disk and per list entry of the arrays one soil-only step reads or writes
# (include/rhizodem/core/particles.h: x, v, f (2 doubles each), theta, omega, torque, radius,
# mass, inv_mass, inv_inertia; the pair pass's packed (R, omega); neighbor_list.h per entry:
# nb, pair_i (int), sqrt_meff, hist, hist_trial (double)).
DISK_BYTES = 13 * 8 + 2 * 8
ENTRY_BYTES = 2 * 4 + 3 * 8


def cache_bytes(level):
    try:
        out = subprocess.run(["getconf", f"LEVEL{level}_CACHE_SIZE"], capture_output=True,
                             text=True).stdout.strip()
        return int(out) if out else None
    except (OSError, ValueError):
        return None


def parse_copies(text):
    try:
        ks = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        sys.exit(f"data_scaling: --copies {text!r}: a comma list of integers 1 to 256 is allowed")
    if not ks or any(k < 1 or k > 256 for k in ks):
        sys.exit(f"data_scaling: --copies {text!r}: a comma list of integers 1 to 256 is allowed")
    return sorted(set(ks))


def copies_samples(cli, bed_data, ks, out):
    """The samples of k copies of the 1500 bed for each k, made as the bench's control makes
    its copies (bench/scaling.py)."""
    W0, pts0 = read_lammps_data(bed_data)
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    samples = []
    for k in ks:
        n = len(pts0) * k
        tile = os.path.join(out, f"tile{n}_from{len(pts0)}.txt")
        width = tile_copies(pts0, W0, k, tile)
        c = {"tile_file": tile, "tile_width": width, "from_n": len(pts0)}
        samples.append(("copies", k, n, copies_sample(cli, c, n, out)))
    return samples


def run_ab(cli, samples, work, rounds, out, rep):
    """One bench-ab of every bed (in the given order); {path: its line}."""
    lines = bench_ab(cli, [s[3] for s in samples], work, rounds,
                     os.path.join(out, f"bench_ab_rep{rep}.log"), f"bench-ab rep {rep}: ",
                     "data_scaling")
    for (_, _, n, path), l in zip(samples, lines):
        if l["n"] != n:
            sys.exit(f"data_scaling: {path} has {l['n']} disks, expected {n}")
    return {s[3]: l for s, l in zip(samples, lines)}


def measure(cli, samples, work, rounds, repeats, out):
    """`repeats` runs of bench-ab, every other one with the beds in reverse order; per bed
    the median over the repeats of each run's median round, and the range of them."""
    runs = []
    for rep in range(1, repeats + 1):
        order = samples if rep % 2 else samples[::-1]
        runs.append(run_ab(cli, order, work, rounds, out, rep))
    rows = []
    for kind, k, n, path in samples:
        ls = [r[path] for r in runs]
        ns = sorted(l["median_ns_per_particle_step"] for l in ls)
        last = ls[-1]
        rows.append({"kind": kind, "copies": k, "n": n, "ns": ns[len(ns) // 2],
                     "ns_repeats": [l["median_ns_per_particle_step"] for l in ls],
                     "z": 2.0 * last["contacts"] / n, "entries_per_disk": last["active_entries"] / n,
                     "bytes": n * DISK_BYTES + last["active_entries"] * ENTRY_BYTES})
    return rows


def figure(rows, l2, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    cp = [r for r in rows if r["kind"] == "copies"]
    bd = [r for r in rows if r["kind"] == "bed"]
    for group, fmt, label in ((cp, "o-", "copies of the N = 1500 bed"),
                              (bd, "s", "the bench's settled beds")):
        ax.errorbar([r["bytes"] / 2**20 for r in group], [r["ratio"] for r in group],
                    yerr=[[r["ratio"] - r["ratio_range"][0] for r in group],
                          [r["ratio_range"][1] - r["ratio"] for r in group]],
                    fmt=fmt, capsize=3, label=label)
    for r in bd:
        ax.annotate(f"N={r['n']}", (r["bytes"] / 2**20, r["ratio"]), fontsize=8,
                    xytext=(4, -10), textcoords="offset points")
    ax.set_xscale("log")
    if l2:
        ax.axvline(l2 / 2**20, color="grey", ls="--", lw=1)
        ax.text(l2 / 2**20, 0.98, " L2 (one core)", va="top", fontsize=8, color="grey",
                transform=ax.get_xaxis_transform())
    ax.axhline(1.15, color="tab:red", ls=":", lw=1)
    ax.text(0.01, 1.15, " 1.15 (issue #11)", ha="left", va="bottom", fontsize=8,
            color="tab:red", transform=ax.get_yaxis_transform())
    ax.set_xlabel("arrays one step streams through [MiB]")
    ax.set_ylabel("cost per particle-step ÷ 1 copy (range: repeats)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, 0.92))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def ratios(rows):
    """Per bed, its cost over the single copy's in each repeat (the same bench-ab run)."""
    base = next(r for r in rows if r["kind"] == "copies" and r["copies"] == 1)["ns_repeats"]
    for r in rows:
        q = sorted(x / b for x, b in zip(r["ns_repeats"], base))
        r["ratio"], r["ratio_range"] = q[len(q) // 2], (q[0], q[-1])
    return rows


def page(meta, rows, fig_rel):
    L = ["# The cost of the data alone: copies of the N = 1500 bed", "",
         f"Made by `{meta['command']}` on {meta['date']} ({meta['machine']['model']}, "
         f"{meta['machine']['cores']} CPUs; L2 {meta['l2_bytes'] and meta['l2_bytes'] // 1024} KiB "
         f"per core, L3 as the system reports it {meta['l3_bytes'] and meta['l3_bytes'] // 2**20} MiB); "
         f"code {meta['code']}; {meta['wall_s']:.0f} s. Every bed below is stepped in turn in one "
         f"process (`rhizodem_cli bench-ab`, δt {DT:g} s, about {meta['work']:.3g} particle-steps per "
         f"bed per round, {meta['rounds']} rounds, thread CPU time; the median round), so all "
         f"sizes meet the same spells of the machine; that {meta['repeats']} times, every other "
         "time with the beds in reverse order. The cost is the median over the repeats, its ratio "
         "to the single copy's is taken within each repeat (median and range).", "",
         "k copies of the bench's settled N = 1500 bed side by side (every other one mirrored; "
         "from their positions, without velocities or spring histories) keep nearly the contacts "
         "per disk of the 1500 bed (the column says how nearly): what changes with k is how much "
         "data a step streams through (the disks' arrays and the pair list with its springs, "
         f"{DISK_BYTES} B per disk and {ENTRY_BYTES} B per list entry). The bench's real beds "
         "(settled at their own size, deeper and more compressed) are stepped beside them.", "",
         "| bed | N | contacts per disk | list entries per disk | step's arrays [MiB] | "
         "ns per particle-step | ÷ 1 copy (range) |",
         "|---|---|---|---|---|---|---|"]
    for r in rows:
        name = f"{r['copies']} cop{'y' if r['copies'] == 1 else 'ies'}" if r["kind"] == "copies" \
            else "settled bed"
        lo, hi = r["ratio_range"]
        L.append(f"| {name} | {r['n']} | {r['z']:.3f} | {r['entries_per_disk']:.2f} | "
                 f"{r['bytes'] / 2**20:.2f} | {r['ns']:.2f} | {r['ratio']:.3f} ({lo:.3f}–{hi:.3f}) |")
    L += ["", f"![cost against data size]({fig_rel})", ""]
    P = []
    cp = {r["n"]: r for r in rows if r["kind"] == "copies"}
    bd = {r["n"]: r for r in rows if r["kind"] == "bed"}
    big = max(cp)
    P.append(f"At N = {big} the copies cost {cp[big]['ratio']:.3f}× the single copy per "
             f"particle-step ({cp[big]['ratio_range'][0]:.3f}–{cp[big]['ratio_range'][1]:.3f}): "
             "that is what the larger data costs this code on this machine.")
    if big in bd:
        P.append(f"The settled N = {big} bed costs {bd[big]['ratio']:.3f}× the single copy "
                 f"({bd[big]['ratio_range'][0]:.3f}–{bd[big]['ratio_range'][1]:.3f}), "
                 f"{bd[big]['ns'] / cp[big]['ns']:.3f}× its copies ({bd[big]['z']:.3f} contacts per "
                 f"disk against {cp[big]['z']:.3f}).")
    inside = [r for r in rows if r["kind"] == "copies" and meta["l2_bytes"]
              and r["bytes"] <= meta["l2_bytes"]]
    if inside:
        s = max(inside, key=lambda r: r["bytes"])
        P.append(f"Up to {s['copies']} copies ({s['bytes'] / 2**20:.2f} MiB, within L2) the "
                 f"cost is within {max(abs(r['ratio'] - 1) for r in inside) * 100:.1f} % "
                 "of the single copy's.")
    L += [" ".join(P), ""]
    return "\n".join(L)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default=DEFAULT_CLI)
    ap.add_argument("--beds", default=os.path.join(HERE, "out"),
                    help="folder of the bench's beds (default bench/out)")
    ap.add_argument("--copies", default="1,2,4,8,16,32,64",
                    help="numbers of copies of the N = 1500 bed (default 1,2,4,8,16,32,64)")
    ap.add_argument("--work", type=float, default=4.8e6,
                    help="particle-steps per bed per round (default 4.8e6, as the bench)")
    ap.add_argument("--rounds", type=int, default=25, help="rounds (default 25)")
    ap.add_argument("--repeats", type=int, default=5,
                    help="runs of bench-ab, alternating the order of the beds (default 5)")
    ap.add_argument("-o", "--out", default=os.path.join(HERE, "out", "data_scaling"))
    ap.add_argument("--doc", help="write the markdown page here")
    ap.add_argument("--figure", help="the figure (default next to --doc, figures/data_scaling.png)")
    ap.add_argument("--reuse", action="store_true",
                    help="measure nothing: write the page from OUT/data_scaling.json")
    a = ap.parse_args()
    if a.reuse:
        rows, meta = reuse(a.out)
    else:
        rows, meta = measure_all(a)
    for r in rows:
        print(f"data_scaling {r['kind']} N={r['n']} ns={r['ns']:.3f} ratio={r['ratio']:.3f} "
              f"z={r['z']:.3f} MiB={r['bytes'] / 2**20:.2f}")
    if a.doc:
        fig = a.figure or os.path.join(os.path.dirname(os.path.abspath(a.doc)), "figures",
                                       "data_scaling.png")
        os.makedirs(os.path.dirname(fig), exist_ok=True)
        figure(rows, meta["l2_bytes"], fig)
        with open(a.doc, "w") as f:
            f.write(page(meta, rows, os.path.relpath(fig, os.path.dirname(os.path.abspath(a.doc)))))
        say(f"data_scaling: wrote {a.doc} and {fig}")


def reuse(out):
    path = os.path.join(out, "data_scaling.json")
    try:
        with open(path) as f:
            d = json.load(f)
        return d["rows"], d["meta"]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"data_scaling: --reuse: cannot read {path} ({e}); run without --reuse first")


def measure_all(a):
    if a.rounds < 1:
        sys.exit(f"data_scaling: --rounds {a.rounds}: must be >= 1")
    if a.repeats < 1:
        sys.exit(f"data_scaling: --repeats {a.repeats}: must be >= 1")
    if not (1 <= a.work <= 1e12):
        sys.exit(f"data_scaling: --work {a.work}: must be 1 to 1e12 particle-steps")
    ks = parse_copies(a.copies)
    if not os.access(a.cli, os.X_OK):
        sys.exit(f"data_scaling: no rhizodem_cli at {a.cli} (scripts/rhizodem build, or --cli)")
    bed0 = os.path.join(a.beds, "bed1500.data")
    if not os.path.exists(bed0):
        sys.exit(f"data_scaling: {bed0} is missing: the bench's settled N = 1500 bed "
                 "(scripts/rhizodem bench makes it)")
    os.makedirs(a.out, exist_ok=True)
    t0 = datetime.datetime.now()
    samples = copies_samples(a.cli, bed0, ks, a.out)
    for n in (6000, 24000, 96000):
        s = os.path.join(a.beds, f"bed{n}.sample")
        if os.path.exists(s):
            samples.append(("bed", None, n, s))
    say(f"data_scaling: {len(samples)} beds, {a.repeats} x {a.rounds} rounds of {a.work:.3g} "
        "particle-steps each")
    rows = ratios(measure(a.cli, samples, a.work, a.rounds, a.repeats, a.out))
    meta = {"date": t0.date().isoformat(), "machine": machine_info(), "code": code_version(),
            "l2_bytes": cache_bytes(2), "l3_bytes": cache_bytes(3), "work": a.work,
            "rounds": a.rounds, "repeats": a.repeats, "wall_s": (datetime.datetime.now() - t0).total_seconds(),
            "command": "bench/data_scaling.py" + "".join(f" {x}" for x in sys.argv[1:]
                                                         if x != "--reuse")}
    with open(os.path.join(a.out, "data_scaling.json"), "w") as f:
        json.dump({"meta": meta, "rows": rows}, f, indent=1)
    return rows, meta


if __name__ == "__main__":
    main()
