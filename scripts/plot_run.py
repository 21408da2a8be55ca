#!/usr/bin/python3
"""Figures of one grow (or penetrometer) run made by `rhizodem_cli grow`.

usage: scripts/plot_run.py RUN_DIR [-o OUT_DIR] [--doc DOC.md] [--command "..."]

Reads RUN_DIR/{particles.csv, root_final.csv, cap_force.csv, summary.yaml} and
writes OUT_DIR/root_in_sample.png (particles and root drawn to scale) and
OUT_DIR/cap_force.png (F/<m>g against t/t_g and against depth). With --doc it
also writes a Markdown page with both figures and the run's summary numbers.
"""
import argparse
import csv
import os
import sys

import matplotlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study.machine import cpu_model  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402


def read_csv(path):
    if not os.path.exists(path):
        sys.exit(f"plot_run: missing {path} (is this the output folder of `rhizodem_cli grow`?)")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_run: {path} has no data rows")
    return rows


def read_summary(path):
    out = {}
    if not os.path.exists(path):
        return out
    with open(path) as f:
        for line in f:
            if line.startswith("#") or ":" not in line:
                continue
            key, val = line.split(":", 1)
            out[key.strip()] = val.split("#")[0].strip()
    return out


def spheroline(ax_, ay, bx, by, r, n=12):
    """Polygon of a segment with radius r (two half-disk caps)."""
    import math
    ang = math.atan2(by - ay, bx - ax_) if (bx, by) != (ax_, ay) else -math.pi / 2
    pts = []
    for k in range(n + 1):
        a = ang + math.pi / 2 + math.pi * k / n
        pts.append((ax_ + r * math.cos(a), ay + r * math.sin(a)))
    for k in range(n + 1):
        a = ang - math.pi / 2 + math.pi * k / n
        pts.append((bx + r * math.cos(a), by + r * math.sin(a)))
    return Polygon(pts, closed=True)


def plot_sample(run, out_png, summary):
    parts = read_csv(os.path.join(run, "particles.csv"))
    root = read_csv(os.path.join(run, "root_final.csv"))
    fig, ax = plt.subplots(figsize=(7.6, 7))
    circles = [Circle((float(p["x"]), float(p["y"])), float(p["r"])) for p in parts]
    mg = float(summary.get("mg", 1.0)) if summary else 1.0
    if "mean_fn" in parts[0]:
        # Particles coloured by the mean normal force they carry (docs/MODEL.md §8.3).
        coll = PatchCollection(circles, cmap="YlOrBr", edgecolor="#8a7550", linewidths=0.2)
        coll.set_array([float(p["mean_fn"]) / mg for p in parts])
        ax.add_collection(coll)
        fig.colorbar(coll, ax=ax, fraction=0.04, label="mean normal force / <m>g")
    else:
        ax.add_collection(PatchCollection(circles, facecolor="#d9c9a3", edgecolor="#8a7550", linewidths=0.3))
    chains = os.path.join(run, "contacts.csv")
    if os.path.exists(chains):
        # Force chains: lines between centres, width in classes of the normal force.
        cs = read_csv(chains)
        mean = sum(float(c["fn"]) for c in cs) / len(cs)
        for c in cs:
            fn = float(c["fn"])
            if fn < mean:
                continue
            a, b = parts[int(c["i"])], parts[int(c["j"])]
            ax.plot([float(a["x"]), float(b["x"])], [float(a["y"]), float(b["y"])], color="#5b2c06",
                    lw=0.4 * min(fn / mean, 6.0), solid_capstyle="round")
    bodies = [spheroline(float(b["ax"]), float(b["ay"]), float(b["bx"]), float(b["by"]), float(b["radius"]))
              for b in root]
    ax.add_collection(PatchCollection(bodies[1:], facecolor="#2e8b57", edgecolor="#1b5e3a", linewidths=0.3))
    ax.add_collection(PatchCollection(bodies[:1], facecolor="#6b4f2a", edgecolor="k", linewidths=0.3))
    xs = [float(p["x"]) for p in parts]
    ys = [float(p["y"]) + float(p["r"]) for p in parts]
    width = float(summary.get("box_width", max(xs) * 1.02)) if summary else max(xs)
    ax.set_xlim(0, max(max(xs) + 0.003, width))
    ax.set_ylim(0, max(ys) + 0.005)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"root after {summary.get('time_tg', '?')} t_g, depth {float(summary.get('depth', 0)) * 1e3:.1f} mm, "
                 f"{summary.get('elements', '?')} elements\n{len(parts)} particles, drawn to scale; "
                 f"force chains above the mean normal force")
    fig.tight_layout()
    fig.savefig(out_png, dpi=150)
    plt.close(fig)


def plot_force(run, out_png, summary):
    rows = read_csv(os.path.join(run, "cap_force.csv"))
    t = [float(r["time_tg"]) for r in rows]
    f = [float(r["force_mg"]) for r in rows]
    depth_d = float(summary.get("depth_d", 1)) / max(float(summary.get("depth", 1)), 1e-12)
    d = [float(r["depth"]) * depth_d for r in rows]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6))
    a1.plot(t, f, lw=0.4, color="#1f4e79")
    a1.set_xlabel("t / t_g")
    a1.set_ylabel("F / <m>g")
    mean = summary.get("mean_force_mg")
    if mean:
        a1.axhline(float(mean), color="#c0392b", lw=1, label=f"<F> = {float(mean):.2f} <m>g (tip below surface)")
        a1.legend(loc="upper left", fontsize=8)
    a1.set_title(f"axial force on the root cap: {len(rows)} records, every "
                 f"{int(rows[1]['step']) - int(rows[0]['step']) if len(rows) > 1 else '?'} steps")
    a2.plot(d, f, lw=0.4, color="#1f4e79")
    a2.set_xlabel("tip depth / <d>")
    a2.set_ylabel("F / <m>g")
    fig.tight_layout()
    fig.savefig(out_png, dpi=150)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("-o", "--out", default=None, help="folder for the PNGs (default: RUN_DIR)")
    ap.add_argument("--doc", default=None, help="also write this Markdown page")
    ap.add_argument("--command", default="", help="the command that made the run (for the page)")
    args = ap.parse_args()
    out = args.out or args.run
    os.makedirs(out, exist_ok=True)
    summary = read_summary(os.path.join(args.run, "summary.yaml"))
    sample_png = os.path.join(out, "root_in_sample.png")
    force_png = os.path.join(out, "cap_force.png")
    plot_sample(args.run, sample_png, summary)
    plot_force(args.run, force_png, summary)
    print(f"wrote {sample_png} and {force_png}")
    if args.doc:
        rel = os.path.relpath(out, os.path.dirname(os.path.abspath(args.doc)))
        nparts = len(read_csv(os.path.join(args.run, "particles.csv")))
        keys = ["stop_reason", "steps", "dt", "substeps", "time", "time_tg", "growth_rate", "depth", "depth_d",
                "elements", "records_below_surface", "mean_force_mg", "std_force_mg", "max_force_mg",
                "wall_seconds", "cpu_seconds", "steps_per_second", "code_version"]
        with open(args.doc, "w") as f:
            f.write("# A grown root and its cap force\n\n")
            f.write("Generated by `scripts/plot_run.py` from a real run; do not edit by hand.\n\n")
            if args.command:
                f.write(f"The run: `{args.command}`\n\n")
            f.write(f"Size of the run: {nparts} particles, {summary.get('steps', '?')} steps of "
                    f"{summary.get('dt', '?')} s, {summary.get('elements', '?')} root elements, "
                    f"{summary.get('wall_seconds', '?')} s of wall time on one core"
                    + (f" ({summary['cpu_seconds']} s of CPU time of the growth loop's thread: the wall "
                       "time also counts what else the machine ran)" if "cpu_seconds" in summary else "")
                    + f", on {cpu_model()}.\n\n")
            f.write(f"![root in the sample]({rel}/root_in_sample.png)\n\n")
            f.write(f"![cap force]({rel}/cap_force.png)\n\n")
            f.write("| quantity | value |\n|---|---|\n")
            for k in keys:
                if k in summary:
                    f.write(f"| {k} | {summary[k]} |\n")
            f.write("\nForces are per unit thickness, normalized by the mean particle weight <m>g; "
                    "statistics are over the records with the tip below the surface.\n")
        print(f"wrote {args.doc}")


if __name__ == "__main__":
    main()
