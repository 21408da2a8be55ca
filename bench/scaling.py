"""The bench's controls of the scaling in N (bench/run_bench.py, rhizodem alone): the copies
of the smallest bed side by side at a larger N, timed size by size against the real bed, and
every bed (with the copies) stepped in turn in one process by `bench-ab`."""
import json
import os
import sys

from runner import DT, FULL_SCENE, median, run_rhizodem, run_streaming, say


def copies_sample(cli, c, n, out):
    """The control's copies of the smallest bed at N = n (control entry c) as a sample for
    bench-ab, renumbered in strips there as the settled beds are (`:strips`). It is read
    from the copies' lattice file (zero velocities); bench-ab starts every bed without
    spring histories."""
    path = os.path.join(out, f"tile{n}_from{c['from_n']}.sample")
    cmd = [cli, "bench-run", "--scene", FULL_SCENE, "--lattice", c["tile_file"], "--width",
           repr(c["tile_width"]), "--steps", "0", "--save", path]
    log = os.path.join(out, "logs", f"copies_sample_{n}.log")
    rc, _ = run_streaming(cmd, log, "copies sample: ")
    if rc != 0:
        sys.exit(f"run_bench: writing the copies' sample {path} failed (rc {rc}); see {log}")
    return path + ":strips"


def bench_ab(cli, samples, work, rounds, log, prefix, who):
    """One `rhizodem_cli bench-ab` of the samples (in that order, about `work` particle-steps
    each per round): its JSON lines, one per sample; exits naming `who` and the log if it
    failed or gave another number of lines."""
    cmd = [cli, "bench-ab", "--samples", ",".join(samples), "--dt", repr(DT),
           "--work", repr(work), "--rounds", str(rounds)]
    rc, text = run_streaming(cmd, log, prefix)
    if rc != 0:
        sys.exit(f"{who}: bench-ab failed (rc {rc}); see {log}")
    lines = [json.loads(l) for l in text.splitlines() if l.strip().startswith("{")]
    if len(lines) != len(samples):
        sys.exit(f"{who}: bench-ab gave {len(lines)} lines for {len(samples)} beds; see {log}")
    return lines


def scaling_in_process(cli, sizes, out, work, rounds, copies=None):
    """The settled beds of every size stepped in turn in one process (bench-ab,
    about `work` particle-steps each per round): the per-particle cost of each
    size under the same spells of the machine. With copies = (sample, control entry)
    the control's copies of the smallest bed at the largest N are stepped with them:
    the largest N with the smallest bed's contacts, which parts the cost of the larger
    data (copies ÷ small bed) from the larger bed's own work (real bed ÷ copies)."""
    samples = [os.path.join(out, f"bed{n}.sample") for n in sizes]
    if copies:
        samples.append(copies[0])
    lines = bench_ab(cli, samples, work, rounds, os.path.join(out, "logs", "in_process.log"),
                     "bench-ab: ", "run_bench")
    n0, n1 = min(sizes), max(sizes)
    ns = {str(n): l["median_ns_per_particle_step"] for n, l in zip(sizes, lines)}
    z = {str(n): 2.0 * l["contacts"] / l["n"] for n, l in zip(sizes, lines)}
    result = {"sizes": list(sizes), "work": work, "rounds": rounds, "ns": ns, "z": z,
              "steps_per_round": {str(n): l["steps_per_round"] for n, l in zip(sizes, lines)},
              "n_small": n0, "n_large": n1, "rhizodem": ns[str(n1)] / ns[str(n0)]}
    if copies:
        c, l = copies[1], lines[-1]
        ns_c = l["median_ns_per_particle_step"]
        result["copies"] = {"n": l["n"], "copies": c["copies"], "from_n": c["from_n"], "ns": ns_c,
                            "z": 2.0 * l["contacts"] / l["n"], "over_small": ns_c / ns[str(n0)],
                            "bed_over_copies": ns[str(n1)] / ns_c}
    return result


def tile_copies(pts0, W0, copies, path):
    """`copies` copies of the smallest bed (points (x, y, r), width W0) side by side, every
    other one mirrored so that the side-wall contacts become contacts between copies (lines
    `x y theta r`); returns the width."""
    with open(path, "w") as f:
        for c in range(copies):
            for x, y, r in pts0:
                xx = c * W0 + (W0 - x if c % 2 else x)
                f.write(f"{xx!r} {y!r} 0.0 {r!r}\n")
    return copies * W0


def control(cli, n, small, bed, steps, small_steps, reps, out, runs):
    """The size-by-size control at N = n: the real bed, copies of the smallest bed
    (small = (N0, bed file, width, points)) at the same N, and the smallest bed itself,
    alternating rep by rep. Same memory footprint and contacts per particle in bed and
    copies; only the number of distinct contacts differs. Appends each run to `runs`."""
    n0, txt0, W0, pts0 = small
    bed_txt, Wb = bed
    copies = n // n0
    tile = os.path.join(out, f"tile{n}_from{n0}.txt")
    Wt = tile_copies(pts0, W0, copies, tile)
    srcs = {"bed": ["--lattice", bed_txt, "--width", repr(Wb)],
            "tiled": ["--lattice", tile, "--width", repr(Wt)],
            "small": ["--lattice", txt0, "--width", repr(W0)]}
    nsteps = {"bed": steps, "tiled": steps, "small": small_steps}
    res = {"bed": [], "tiled": [], "small": []}
    for k in range(1, reps + 1):
        for name in (("bed", "tiled", "small") if k % 2 else ("small", "tiled", "bed")):
            say(f"control  N={n:<6d} {name:5s} ({copies} copies of N={n0} for 'tiled', "
                f"N={n0} for 'small') rep {k}/{reps}: {nsteps[name]} steps ...")
            log = os.path.join(out, "logs", f"control_{name}_{n}_rep{k}.log")
            r = run_rhizodem(cli, FULL_SCENE, srcs[name], nsteps[name], log)
            r.update({"code": "rhizodem", "case": "control:" + name, "rep": k})
            runs.append(r)
            res[name].append(r)
            say(f"control  N={n:<6d} {name:5s} rep {k}/{reps}: {r['seconds']:.3f} s, "
                f"{r['ns_per_particle_step']:.1f} ns/particle-step, contacts {r['contacts']}")
    c = {
        "copies": copies, "from_n": n0, "steps": steps, "tile_file": tile, "tile_width": Wt,
        "bed_ns": median([r["ns_per_particle_step"] for r in res["bed"]]),
        "tiled_ns": median([r["ns_per_particle_step"] for r in res["tiled"]]),
        "bed_forces_ns": median([r["forces_s"] for r in res["bed"]]) / (steps * n) * 1e9,
        "tiled_forces_ns": median([r["forces_s"] for r in res["tiled"]]) / (steps * n) * 1e9,
        "small_forces_ns": median([r["forces_s"] for r in res["small"]]) / (small_steps * n0) * 1e9,
        "bed_contacts": [r["contacts"] for r in res["bed"]],
        "tiled_contacts": [r["contacts"] for r in res["tiled"]],
        "small_ns": median([r["ns_per_particle_step"] for r in res["small"]]),
        "small_steps": small_steps,
    }
    say(f"control  N={n}: real bed {c['bed_ns']:.1f} ns/ps, {copies} copies of the "
        f"N={n0} bed {c['tiled_ns']:.1f} ns/ps (N={n0} itself: {c['small_ns']:.1f})")
    return c
