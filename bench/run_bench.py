#!/usr/bin/python3
"""rhizodem vs LAMMPS, side by side, on the 2D sedimentation scene.

Times rhizodem (`rhizodem_cli bench-run`) and LAMMPS (bench/lammps/in.bench2d)
on the same configuration, contact law and time step, alternating the two codes
rep by rep, for several sizes N, on a settled bed ("static") and from the
starting lattice ("sediment"); then the cost of effects in rhizodem alone
(friction, damping, cohesion on/off on the settled bed), and the default root
run against a build of an older commit (bench/root_vs_old.py). Writes
OUT/results.json and OUT/PERFORMANCE.md and ends with

    per_particle_cost_ratio N=<largest>/<smallest> <ratio>
    per_contact_cost_ratio N=<largest>/<smallest> <ratio>
    root_run_speedup_vs_<commit> <ratio>
    speedup_vs_lammps N=<n> <ratio>          (one line per size)

(settled bed: rhizodem particle-steps/s / LAMMPS particle-steps/s, medians).
Exits with status 1 when the two codes did not do the same work
(bench/same_work.py). See bench/README.md. Standard library only.
"""
import argparse
import datetime
import json
import os
import shlex
import shutil
import sys
import time

import beds as bedlib
import machine
import report as report_md
import root_vs_old
import runner
import same_work
import scaling
from runner import DEFAULT_CLI, DT, FULL_SCENE, REPO, SCENES, median, say, steps_for

DEFAULT_SIZES = [1500, 6000, 24000, 96000]
ROOT_VS_DEFAULT = "97f585b"   # the start of issue 11
ROOT_DEPTH = 0.03             # root.max_depth of the root runs [m]: the default run's own
PER_PARTICLE_TARGET = 1.15    # ns/particle-step at the largest N / at the smallest
IN_PROCESS_WORK = 4.8e6       # particle-steps per bed per round of bench-ab (50 steps at 96000)
IN_PROCESS_ROUNDS = 25
# Steps timed per size: ~6e7 particle-steps (a few seconds per run for either
# code on one core); --quick uses a quarter of that at N = 1500.
FULL_PARTICLE_STEPS = 6.0e7
QUICK_PARTICLE_STEPS = 1.5e7
EFFECT_SIZES = (1500, 6000)
EFFECT_VARIANTS = [  # (name, scene file, what it is)
    ("full", "full.yaml", "elastic+damping+friction+gravity (baseline)"),
    ("no friction", "nofriction.yaml", "friction off"),
    ("no damping", "nodamping.yaml", "damping off"),
    ("cohesion", "cohesion.yaml", "cohesion on (f_c = 2<m>g)"),
]


def parse_args():
    """The options, checked: (args, sizes, the commit of the root run's old build or None)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="Output: OUT/results.json, OUT/PERFORMANCE.md; see bench/README.md")
    ap.add_argument("--quick", action="store_true",
                    help="fast check: N=1500 only, fewer steps, 3 reps")
    ap.add_argument("--sizes", default=None,
                    help="comma-separated N (default " + ",".join(map(str, DEFAULT_SIZES)) + ")")
    ap.add_argument("--reps", type=int, default=3, help="repetitions per code and case (>= 3)")
    ap.add_argument("--steps", type=int, default=0, help="steps per timed run (default: by size)")
    ap.add_argument("--particle-steps", type=float, default=0,
                    help=f"particle-steps per timed run, the steps by size follow (default "
                         f"{FULL_PARTICLE_STEPS:g}, --quick {QUICK_PARTICLE_STEPS:g})")
    ap.add_argument("--out", default=os.path.join(runner.HERE, "out"), help="output folder (bench/out)")
    ap.add_argument("--report", default=None, help="also copy the Markdown report to this path")
    ap.add_argument("--no-effects", action="store_true", help="skip the effect-cost runs")
    ap.add_argument("--no-sediment", action="store_true", help="skip the sedimentation runs")
    ap.add_argument("--no-control", action="store_true",
                    help="skip the tiled-bed control of the scaling in N")
    ap.add_argument("--resettle", action="store_true", help="re-settle the beds (ignore the cache)")
    ap.add_argument("--root-vs", metavar="COMMIT", default=None,
                    help=f"also time the default root run against a build of COMMIT (default "
                         f"{ROOT_VS_DEFAULT}, the start of issue 11; not with --quick unless given)")
    ap.add_argument("--no-root-vs", action="store_true", help="skip the root run against the old build")
    ap.add_argument("--root-reps", type=int, default=3, help="reps of each build's root run (>= 3)")
    ap.add_argument("--root-depth", type=float, default=ROOT_DEPTH,
                    help=f"root.max_depth of the root runs [m] (default {ROOT_DEPTH})")
    ap.add_argument("--cli", default=DEFAULT_CLI, help="rhizodem_cli binary")
    ap.add_argument("--lmp", default=shutil.which("lmp", path="/usr/bin:" + os.environ.get("PATH", "")) or "lmp",
                    help="LAMMPS binary (lmp)")
    a = ap.parse_args()
    if a.reps < 1:
        ap.error(f"--reps {a.reps}: must be >= 1")
    if a.root_reps < 1:
        ap.error(f"--root-reps {a.root_reps}: must be >= 1")
    if a.sizes:
        try:
            sizes = [int(s) for s in a.sizes.split(",") if s.strip()]
        except ValueError:
            ap.error(f"--sizes {a.sizes!r}: comma-separated integers, e.g. 1500,6000")
        if not sizes or min(sizes) < 10:
            ap.error(f"--sizes {a.sizes!r}: every size must be >= 10")
    else:
        sizes = [1500] if a.quick else list(DEFAULT_SIZES)
    if a.report:
        # Written after the whole bench: its place is checked before it.
        where = os.path.dirname(os.path.abspath(a.report))
        if os.path.isdir(a.report) or not os.path.isdir(where) or not os.access(where, os.W_OK):
            ap.error(f"--report {a.report}: allowed: a file name in an existing, writable directory")
    root_vs = None if a.no_root_vs else (a.root_vs or (None if a.quick else ROOT_VS_DEFAULT))
    if a.reps < 3:
        print(f"run_bench: warning: --reps {a.reps} < 3; medians of fewer than 3 runs are not a "
              f"benchmark result", file=sys.stderr)
    if root_vs and a.root_reps < 3:
        print(f"run_bench: warning: --root-reps {a.root_reps} < 3; the root-run ratio needs 3 or more",
              file=sys.stderr)
    return a, sizes, root_vs


def time_case(a, cli, n, case, rz_src, lmp_data, par, steps, out, runs):
    """One case at one size: rhizodem and LAMMPS alternately, the order swapped rep by rep;
    appends each run to `runs` and returns {code: [runs]}."""
    reps = a.reps
    res = {"rhizodem": [], "lammps": []}
    for k in range(1, reps + 1):
        order = ["rhizodem", "lammps"] if k % 2 else ["lammps", "rhizodem"]
        for code in order:
            say(f"{case:8s} N={n:<6d} {code:8s} rep {k}/{reps}: {steps} steps ...")
            log = os.path.join(out, "logs", f"{code}_{case}_{n}_rep{k}.log")
            if code == "rhizodem":
                r = runner.run_rhizodem(cli, FULL_SCENE, rz_src, steps, log)
            else:
                r = runner.run_lammps(a.lmp, lmp_data, steps, par, log)
            r.update({"code": code, "case": case, "rep": k, "order": order.index(code)})
            res[code].append(r)
            runs.append(r)
            if code == "rhizodem":
                extra = (f" (forces {r['forces_s']:.2f} s, neighbors {r['neighbors_s']:.2f} s, "
                         f"integrate {r['integrate_s']:.2f} s; contacts {r['contacts']}, "
                         f"{r['neighbor_builds']} builds)")
            else:
                extra = (f" (pair {r['split_s'].get('pair', float('nan')):.2f} s, "
                         f"neigh {r['split_s'].get('neigh', float('nan')):.2f} s, "
                         f"modify {r['split_s'].get('modify', float('nan')):.2f} s; "
                         f"Z {r.get('contacts_per_particle', float('nan')):.3f}, "
                         f"{r.get('neighbor_builds', '?')} builds)")
            say(f"{case:8s} N={n:<6d} {code:8s} rep {k}/{reps}: {r['seconds']:.3f} s, "
                f"{r['ns_per_particle_step']:.1f} ns/particle-step{extra}")
    return res


def summarize(n, steps, reps, res):
    """A case's medians from time_case's runs: seconds, ns per particle-step, particle-steps
    and contacts per second of each code, their ratio, the stages, and what the same-work
    checks read."""
    rz, lm = res["rhizodem"], res["lammps"]
    s = {
        "steps": steps, "reps": reps, "n": n,
        "rhizodem_s": median([r["seconds"] for r in rz]),
        "lammps_s": median([r["seconds"] for r in lm]),
        "rhizodem_s_all": [r["seconds"] for r in rz],
        "lammps_s_all": [r["seconds"] for r in lm],
    }
    s["rhizodem_ns"] = s["rhizodem_s"] / (steps * n) * 1e9
    s["lammps_ns"] = s["lammps_s"] / (steps * n) * 1e9
    s["rhizodem_psps"] = steps * n / s["rhizodem_s"]
    s["lammps_psps"] = steps * n / s["lammps_s"]
    s["ratio"] = s["rhizodem_psps"] / s["lammps_psps"]
    # contacts per second: touching particle pairs at the end (the same at
    # every step on a bed at rest) times steps per second of the timed loop
    rc_end = median([r["contacts"] for r in rz])
    lz_end = median([r.get("contacts_per_particle") for r in lm
                     if r.get("contacts_per_particle") is not None])
    s["rhizodem_contacts_per_s"] = rc_end * steps / s["rhizodem_s"]
    s["lammps_contacts_per_s"] = 0.5 * lz_end * n * steps / s["lammps_s"]
    for st in ("integrate", "neighbors", "forces"):
        s[f"rhizodem_{st}_s"] = median([r[f"{st}_s"] for r in rz])
    for st in ("pair", "neigh", "comm", "output", "modify", "other"):
        vals = [r["split_s"][st] for r in lm if st in r["split_s"]]
        if vals:
            s[f"lammps_{st}_s"] = median(vals)
    s["rhizodem_contacts_end"] = [r["contacts"] for r in rz]
    s["rhizodem_builds"] = [r["neighbor_builds"] for r in rz]
    s["lammps_builds"] = [r.get("neighbor_builds") for r in lm]
    s["lammps_z_end"] = [r.get("contacts_per_particle") for r in lm]
    s["lammps_ke_end"] = [r.get("ke_per_particle") for r in lm]
    if rz and "kinetic_energy" in rz[0]:
        s["rhizodem_ke_end"] = [r["kinetic_energy"] / n for r in rz]
    return s


def work_inputs(n, case, st, structure, par, bed_pts):
    """What bench/same_work.py compares for one case at one size: contacts, neighbor builds
    and kinetic energy at the end in both codes, with the scale of the kinetic energy."""
    g = 9.81
    mean_m = par["mean_mass"]
    d_mean = 2 * sum(p[2] for p in bed_pts) / len(bed_pts)
    c = {
        "z_start": 2.0 * structure["pairs"] / n if case == "static" else 0.0,
        "wall_contacts_start": structure["walls"] if case == "static" else 0,
        "z_end_rhizodem": [2.0 * k / n for k in st["rhizodem_contacts_end"]],
        "z_end_lammps": st["lammps_z_end"],
        "ke_end_lammps_per_particle": st["lammps_ke_end"],
        # static: a grain's potential energy over one diameter;
        # sediment: the free-fall KE after the timed window, 1/2 <m> (g S dt)^2
        "ke_scale": (mean_m * g * d_mean if case == "static"
                     else 0.5 * mean_m * (g * st["steps"] * DT) ** 2),
        "builds_rhizodem": st["rhizodem_builds"], "builds_lammps": st["lammps_builds"],
    }
    if "rhizodem_ke_end" in st:
        c["ke_end_rhizodem_per_particle"] = st["rhizodem_ke_end"]
    return c


def effect_costs(cli, n, bed_txt, Wb, steps, reps, out, runs):
    """The cost of each effect (rhizodem only) on the settled bed, read as a lattice file so
    that each variant scene's effects apply (a --sample run uses the scene saved in the
    sample); the variants alternate, the order reversed rep by rep."""
    src = ["--lattice", bed_txt, "--width", repr(Wb)]
    times = {v[0]: [] for v in EFFECT_VARIANTS}
    eruns = {v[0]: [] for v in EFFECT_VARIANTS}
    for k in range(1, reps + 1):
        vs = EFFECT_VARIANTS if k % 2 else EFFECT_VARIANTS[::-1]
        for name, fn, _ in vs:
            log = os.path.join(out, "logs", f"effects_{fn[:-5]}_{n}_rep{k}.log")
            say(f"effects  N={n:<6d} {name:12s} rep {k}/{reps}: {steps} steps ...")
            r = runner.run_rhizodem(cli, os.path.join(SCENES, fn), src, steps, log)
            r.update({"code": "rhizodem", "case": "effects:" + name, "rep": k})
            runs.append(r)
            times[name].append(r["seconds"])
            eruns[name].append(r)
            say(f"effects  N={n:<6d} {name:12s} rep {k}/{reps}: {r['seconds']:.3f} s, "
                f"{r['ns_per_particle_step']:.1f} ns/particle-step [{r['effects']}]")
    e = {}
    for name, fn, desc in EFFECT_VARIANTS:
        med = median(times[name])
        e[name] = {"scene": "bench/scenes/" + fn, "what": desc, "seconds": med,
                   "seconds_all": times[name],
                   "ns_per_particle_step": med / (steps * n) * 1e9,
                   "forces_s": median([r["forces_s"] for r in eruns[name]]),
                   "effects": eruns[name][0]["effects"],
                   "contacts_end": [r["contacts"] for r in eruns[name]],
                   "builds": [r["neighbor_builds"] for r in eruns[name]]}
    full = e["full"]["seconds"]
    e["ratios"] = {
        "friction_on_over_off": full / e["no friction"]["seconds"],
        "damping_on_over_off": full / e["no damping"]["seconds"],
        "cohesion_on_over_off": e["cohesion"]["seconds"] / full,
    }
    e["steps"] = steps
    say(f"effects  N={n}: cost ratio (on/off) friction {e['ratios']['friction_on_over_off']:.2f}, "
        f"damping {e['ratios']['damping_on_over_off']:.2f}, "
        f"cohesion {e['ratios']['cohesion_on_over_off']:.2f}")
    return e


def write_results(results, out, report_path):
    """OUT/results.json and OUT/PERFORMANCE.md (and a copy of the report at report_path)."""
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    md = report_md.report(results, EFFECT_VARIANTS)
    with open(os.path.join(out, "PERFORMANCE.md"), "w") as f:
        f.write(md)
    if report_path:
        os.makedirs(os.path.dirname(os.path.abspath(report_path)), exist_ok=True)
        with open(report_path, "w") as f:
            f.write(md)


def print_result_lines(results):
    """The result lines at the end of the output (the module docstring lists them)."""
    summary, effects = results["summary"], results["effects"]
    for n, s in summary.items():
        if "sediment" in s:
            print(f"sediment_speedup_vs_lammps N={n} {s['sediment']['ratio']:.2f}")
    for n, e in effects.items():
        r = e["ratios"]
        print(f"effect_cost N={n} friction_on/off {r['friction_on_over_off']:.2f} "
              f"damping_on/off {r['damping_on_over_off']:.2f} cohesion_on/off {r['cohesion_on_over_off']:.2f}")
    for line in report_md.resultLines(results):
        print(line, flush=True)


def main():
    a, sizes, root_vs = parse_args()
    reps = a.reps
    pstep = a.particle_steps or (QUICK_PARTICLE_STEPS if a.quick else FULL_PARTICLE_STEPS)
    out = os.path.abspath(a.out)
    try:
        os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    except OSError as e:
        sys.exit(f"run_bench: --out {a.out}: cannot make it ({e.strerror})")
    if not os.path.isfile(a.cli):
        sys.exit(f"run_bench: {a.cli} not found; build it first: scripts/rhizodem build")
    if not shutil.which(a.lmp):
        sys.exit(f"run_bench: LAMMPS ('{a.lmp}') not found (Debian package lammps)")
    gen = bedlib.find_gen_lattice()
    cli, cli_sha = runner.snapshot_cli(a.cli, out)
    command = "scripts/rhizodem bench" + ("" if len(sys.argv) == 1 else " " +
                                          " ".join(shlex.quote(x) for x in sys.argv[1:]))
    meta = {
        "command": command, "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "machine": machine.machine_info(), "code_version": machine.code_version(),
        "lammps_version": machine.lammps_version(a.lmp), "lammps_binary": shutil.which(a.lmp),
        "rhizodem_cli": a.cli, "rhizodem_cli_sha256": cli_sha, "python": sys.version.split()[0], "quick": a.quick,
        "particle_steps_per_run": pstep,
        "sizes": sizes, "reps": reps, "loadavg_start": machine.loadavg(),
        "threads": "one core each (OMP_NUM_THREADS=1, one MPI rank, rhizodem single-threaded)",
    }
    say(f"machine: {meta['machine']['model']} ({meta['machine']['cores']} CPUs); "
        f"code {meta['code_version']}; LAMMPS {meta['lammps_version']}; "
        f"sizes {sizes}, {reps} reps; load {meta['loadavg_start']}")

    scene = runner.read_scene(FULL_SCENE)
    runs, summary, checks, effects, params_by_n, beds, control = [], {}, {}, {}, {}, {}, {}
    bed_metas = {}
    cases = ["static"] + ([] if a.no_sediment else ["sediment"])

    for n in sizes:
        lat_txt, lat_data, W = bedlib.gen_lattice(n, out, gen)
        tiles = None
        m = bedlib.tile_source(n)
        if m:
            lat_m, _, W_m = bedlib.gen_lattice(m, out, gen)
            _, data_m, txt_m, _ = bedlib.make_bed(m, cli, lat_m, W_m, out, a.resettle)
            tiles = (m, txt_m, bedlib.read_lammps_data(data_m)[0])
        sample, bed_data, bed_txt, bed_meta = bedlib.make_bed(n, cli, lat_txt, W, out, a.resettle, tiles)
        bed_metas[n] = bed_meta
        Wb, bed_pts = bedlib.read_lammps_data(bed_data)
        beds[n] = (bed_txt, Wb, bed_pts)
        mean_r2 = sum(p[2] ** 2 for p in bed_pts) / len(bed_pts)
        par = runner.lammps_params(scene, mean_r2)
        params_by_n[n] = par
        structure = bedlib.bed_structure(bed_pts, Wb)
        bed_meta["structure"] = structure
        steps = steps_for(n, pstep, a.steps)
        summary[n], checks[n] = {}, {}
        for case in cases:
            if case == "static":
                rz_src, lmp_data = ["--sample", sample], bed_data
            else:
                rz_src, lmp_data = ["--lattice", lat_txt, "--width", repr(W)], lat_data
            res = time_case(a, cli, n, case, rz_src, lmp_data, par, steps, out, runs)
            s = summary[n][case] = summarize(n, steps, reps, res)
            say(f"{case:8s} N={n:<6d} median rhizodem {s['rhizodem_ns']:.1f} ns/ps, LAMMPS "
                f"{s['lammps_ns']:.1f} ns/ps: ratio {s['ratio']:.2f}")
        for case in cases:
            checks[n][case] = work_inputs(n, case, summary[n][case], structure, par, bed_pts)
        if not a.no_effects and n in EFFECT_SIZES:
            effects[n] = effect_costs(cli, n, bed_txt, Wb, steps, reps, out, runs)

    n0 = min(sizes)
    if not a.no_control and "static" in cases:
        txt0, W0, pts0 = beds[n0]
        for n in sizes:
            if n == n0 or n % n0:
                continue
            control[n] = scaling.control(cli, n, (n0, txt0, W0, pts0), beds[n][:2],
                                         steps_for(n, pstep, a.steps), steps_for(n0, pstep, a.steps),
                                         reps, out, runs)

    in_process = None
    if len(sizes) > 1 and "static" in cases:
        say(f"in-process: the beds of N = {', '.join(map(str, sizes))} stepped in turn (bench-ab) ...")
        n1 = max(sizes)
        copies = (scaling.copies_sample(cli, control[n1], n1, out), control[n1]) if n1 in control else None
        in_process = scaling.scaling_in_process(cli, sizes, out, IN_PROCESS_WORK, IN_PROCESS_ROUNDS, copies)
        say("in-process: " + ", ".join(f"N={n} {in_process['ns'][str(n)]:.2f} ns/ps" for n in sizes)
            + f"; N={in_process['n_large']}/{in_process['n_small']} {in_process['rhizodem']:.2f}")
        if copies:
            c = in_process["copies"]
            say(f"in-process: {c['copies']} copies of N={c['from_n']} at N={c['n']} {c['ns']:.2f} "
                f"ns/ps: {c['over_small']:.2f} x the small bed; the real bed "
                f"{c['bed_over_copies']:.2f} x the copies")

    root = None
    if root_vs:
        root = root_vs_old.compare(REPO, root_vs, cli, root_vs_old.cache_dir(), out,
                                   a.root_reps, a.root_depth, runner.child_env(rhizodem=True),
                                   runner.child_env(), say)
        say(f"root-vs  median ns/particle-step (CPU): {root['short']} {root['old_ns']:.1f}, "
            f"current {root['new_ns']:.1f}: {root['speedup']:.2f}x; steps {root['old_steps']} "
            f"vs {root['new_steps']}")

    meta["loadavg_end"] = machine.loadavg()
    meta["total_wall_s"] = time.time() - runner.T0
    scaling_ratios = {}
    if len(sizes) > 1:
        n0, n1 = min(sizes), max(sizes)
        for case in cases:
            scaling_ratios[case] = {
                "n_small": n0, "n_large": n1,
                "rhizodem": summary[n1][case]["rhizodem_ns"] / summary[n0][case]["rhizodem_ns"],
                "lammps": summary[n1][case]["lammps_ns"] / summary[n0][case]["lammps_ns"],
            }
    results = {"meta": meta, "params": {str(n): p for n, p in params_by_n.items()},
               "summary": {str(n): v for n, v in summary.items()},
               "checks": {str(n): v for n, v in checks.items()},
               "effects": {str(n): v for n, v in effects.items()},
               "scaling": scaling_ratios, "scaling_in_process": in_process,
               "control": {str(n): v for n, v in control.items()},
               "beds": {str(n): v for n, v in bed_metas.items()},
               "same_work": same_work.check({str(n): v for n, v in checks.items()}),
               "root_vs": root, "per_particle_target": PER_PARTICLE_TARGET,
               "runs": runs}
    write_results(results, out, a.report)
    say(f"wrote {os.path.join(out, 'results.json')} and {os.path.join(out, 'PERFORMANCE.md')}"
        + (f" and {a.report}" if a.report else "") + f"; total {meta['total_wall_s']:.0f} s")
    print_result_lines(results)
    same_work.enforce(results["same_work"], sys.stderr)


if __name__ == "__main__":
    main()
