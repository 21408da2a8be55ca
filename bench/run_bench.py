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
import hashlib
import json
import math
import os
import platform
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import threading
import time

import report as report_md
import root_vs_old
import same_work

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DEFAULT_CLI = os.path.join(REPO, ".ws", "devel", "lib", "rhizodem", "rhizodem_cli")
DECK = os.path.join(HERE, "lammps", "in.bench2d")
SCENES = os.path.join(HERE, "scenes")
FULL_SCENE = os.path.join(SCENES, "full.yaml")
# Beds larger than LARGE_BED are settled with settle_large.yaml (same material,
# looser settle criterion, largest settling δt): full.yaml's criterion takes
# about 10 minutes of an idle core at N = 24000 and more than an hour at
# N = 96000 (bench/README.md).
LARGE_BED = 6000
SETTLE_LARGE_SCENE = os.path.join(SCENES, "settle_large.yaml")
# Beds larger than TILED_BED start from 2 x 2 copies of a settled bed a quarter their
# size (tile_source).
TILED_BED = 24000
DEFAULT_SIZES = [1500, 6000, 24000, 96000]
ROOT_VS_DEFAULT = "97f585b"   # the start of issue 11
ROOT_DEPTH = 0.03             # root.max_depth of the root runs [m]: the default run's own
PER_PARTICLE_TARGET = 1.15    # ns/particle-step at the largest N / at the smallest
IN_PROCESS_WORK = 4.8e6       # particle-steps per bed per round of bench-ab (50 steps at 96000)
IN_PROCESS_ROUNDS = 25


def find_gen_lattice():
    for p in (os.path.join(REPO, "shared", "anchors", "gen_lattice.py"),
              os.path.join(os.path.dirname(REPO), "shared", "anchors", "gen_lattice.py"),
              "/work/shared/anchors/gen_lattice.py"):
        if os.path.isfile(p):
            return p
    return None


# Lattice columns per size (shared/anchors/README.md); other sizes keep the
# bed's aspect ratio (columns ~ sqrt(N)).
NCOL = {1500: 29, 6000: 58, 24000: 116, 96000: 232}
# Steps timed per size: ~6e7 particle-steps (a few seconds per run for either
# code on one core); --quick uses a quarter of that at N = 1500.
FULL_PARTICLE_STEPS = 6.0e7
QUICK_PARTICLE_STEPS = 1.5e7
DT = 3e-7          # δt of the LAMMPS deck, used by both codes
EFFECT_SIZES = (1500, 6000)
EFFECT_VARIANTS = [  # (name, scene file, what it is)
    ("full", "full.yaml", "elastic+damping+friction+gravity (baseline)"),
    ("no friction", "nofriction.yaml", "friction off"),
    ("no damping", "nodamping.yaml", "damping off"),
    ("cohesion", "cohesion.yaml", "cohesion on (f_c = 2<m>g)"),
]

T0 = time.time()


def say(msg):
    print(f"[bench {time.time() - T0:7.1f}s] {msg}", flush=True)


def ncol_for(n):
    return NCOL.get(n, max(2, int(round(29 * math.sqrt(n / 1500.0)))))


def steps_for(n, particle_steps, override):
    if override:
        return override
    return max(100, int(round(particle_steps / n / 100.0)) * 100)


def sha(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()[:16]


def median(xs):
    return statistics.median(xs) if xs else float("nan")


# ---------------------------------------------------------------------------
# Scene parameters (read once from bench/scenes/full.yaml).

def read_scene(path):
    try:
        import yaml  # python3-yaml (a ROS dependency); optional
        with open(path) as f:
            return yaml.safe_load(f)
    except ImportError:
        pass
    # Minimal reader for the flat two-level files of bench/scenes.
    out, sec = {}, None
    for line in open(path):
        line = line.split("#", 1)[0].rstrip()
        if not line.strip():
            continue
        m = re.match(r"^(\s*)([A-Za-z_]+):\s*(.*)$", line)
        if not m:
            continue
        ind, key, val = m.groups()
        if not ind:
            if val:
                out[key] = val
            else:
                sec = out.setdefault(key, {})
        elif sec is not None:
            try:
                sec[key] = float(val)
            except ValueError:
                sec[key] = val
    return out


def lammps_params(scene, mean_r2):
    """LAMMPS gran/hooke/history coefficients equivalent to rhizodem's law.

    rhizodem: f_n^d = -2 α_n sqrt(m_eff K_n) v_n (approach only),
              f_t^d = -γf 2 α_n sqrt(m_eff K_t) v_t.
    LAMMPS:   f_n^d = -m_eff γ_n v_n,  f_t^d = -m_eff γ_t v_t.
    Equal for one m_eff: γ_n = 2 α_n sqrt(K_n / m_eff), γ_t = γf 2 α_n sqrt(K_t / m_eff).
    Pairs: m_eff of the mean pair, <m>/2; walls (infinite mass): m_eff = <m>.
    """
    c = scene.get("contact", {})
    rho = float(scene.get("particles", {}).get("density", 2600))
    kn = float(c.get("kn", 1e6))
    kt = kn * float(c.get("kt_over_kn", 1.0))
    an = float(c.get("alpha_n", 0.3))
    gf = float(c.get("gamma_t_factor", 1.0))
    mean_m = rho * math.pi * mean_r2
    meff_pair, meff_wall = mean_m / 2, mean_m
    return {
        "rho": rho, "kn": kn, "kt": kt, "alpha_n": an, "gamma_t_factor": gf,
        "mu": float(c.get("mu", 0.4)), "mu_wall": float(c.get("mu_wall", 0.4)),
        "skin": float(scene.get("neighbor", {}).get("skin", 4e-4)), "dt": DT,
        "mean_mass": mean_m,
        "gn": 2 * an * math.sqrt(kn / meff_pair),
        "gt": gf * 2 * an * math.sqrt(kt / meff_pair),
        "gnw": 2 * an * math.sqrt(kn / meff_wall),
        "gtw": gf * 2 * an * math.sqrt(kt / meff_wall),
    }


# ---------------------------------------------------------------------------
# Configurations.

def read_lammps_data(path):
    """(W, [(x, y, r)]) from an atom_style sphere data file."""
    W, pts, in_atoms = None, [], False
    with open(path) as f:
        for line in f:
            s = line.strip()
            if s.endswith("xlo xhi"):
                W = float(s.split()[1])
            elif s.startswith("Atoms"):
                in_atoms = True
            elif in_atoms and s:
                t = s.split()
                if len(t) < 7:
                    if pts:
                        break
                    continue
                pts.append((float(t[4]), float(t[5]), 0.5 * float(t[2])))
            elif in_atoms and not s and pts:
                break
    return W, pts


def bed_structure(pts, W):
    """Touching particle pairs (d < ri + rj, by cells) and wall contacts of a bed, and how
    they sit in it: its height (top of the highest disk), touching pairs per disk counted
    at both ends (Z = 2 · pairs / N) in all and in the bottom and top quarter of the height,
    and the mean overlap of a touching pair, 1 − d / (ri + rj)."""
    rmax = max(p[2] for p in pts)
    cs = 2 * rmax
    cells = {}
    for k, (x, y, r) in enumerate(pts):
        cells.setdefault((int(x // cs), int(y // cs)), []).append(k)
    z = [0] * len(pts)
    pairs, overlap = 0, 0.0
    for (cx, cy), ks in cells.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                other = cells.get((cx + dx, cy + dy))
                if not other:
                    continue
                for i in ks:
                    xi, yi, ri = pts[i]
                    for j in other:
                        if j <= i:
                            continue
                        xj, yj, rj = pts[j]
                        rs = ri + rj
                        d2 = (xi - xj) ** 2 + (yi - yj) ** 2
                        if d2 < rs * rs:
                            pairs += 1
                            z[i] += 1
                            z[j] += 1
                            overlap += 1.0 - math.sqrt(d2) / rs
    walls = sum((y < r) + (x < r) + (W - x < r) for x, y, r in pts)
    height = max(y + r for _, y, r in pts)

    def band_z(lo, hi):
        ks = [k for k, (_, y, _) in enumerate(pts) if lo <= y / height < hi]
        return sum(z[k] for k in ks) / len(ks) if ks else None

    return {"pairs": pairs, "walls": walls, "height_m": height,
            "z": 2.0 * pairs / len(pts), "z_bottom_quarter": band_z(0.0, 0.25),
            "z_top_quarter": band_z(0.75, math.inf),
            "mean_overlap": overlap / pairs if pairs else 0.0}


def gen_lattice(n, out, gen):
    pre = os.path.join(out, "lattice", f"n{n}")
    os.makedirs(os.path.dirname(pre), exist_ok=True)
    if not (os.path.isfile(pre + ".txt") and os.path.isfile(pre + ".data")):
        if gen is None:
            sys.exit("run_bench: shared/anchors/gen_lattice.py not found")
        r = subprocess.run([sys.executable, gen, str(n), str(ncol_for(n)), pre],
                           capture_output=True, text=True, check=True)
        say(f"lattice N={n}: {r.stdout.strip()}")
    W, _ = read_lammps_data(pre + ".data")
    return pre + ".txt", pre + ".data", W


def run_streaming(cmd, log_path, prefix, timeout=None):
    """Runs cmd; stderr lines are echoed (progress), stdout is returned."""
    with open(log_path, "w") as log:
        log.write("$ " + " ".join(shlex.quote(c) for c in cmd) + "\n")
        with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              env=child_env(rhizodem=True)) as p:
            out_lines = []

            def pump_out():
                for line in p.stdout:
                    out_lines.append(line)
                    log.write(line)

            t = threading.Thread(target=pump_out, daemon=True)
            t.start()
            for line in p.stderr:
                log.write(line)
                line = line.rstrip("\n").split("\r")[-1].replace("\033[K", "")
                if line.strip():
                    say(f"{prefix}{line.strip()}")
            p.wait(timeout=timeout)
            t.join()
    return p.returncode, "".join(out_lines)


CLI_LIB = None  # folder of the snapshot's shared libraries (LD_LIBRARY_PATH)


def child_env(rhizodem=False):
    env = dict(os.environ)
    env["OMP_NUM_THREADS"] = "1"
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
    if rhizodem and CLI_LIB:
        env["LD_LIBRARY_PATH"] = CLI_LIB + (":" + env["LD_LIBRARY_PATH"]
                                            if env.get("LD_LIBRARY_PATH") else "")
    return env


def snapshot_cli(cli, out):
    """Copies rhizodem_cli and its libraries (devel/lib/lib*.so) to OUT/bin, so
    that a rebuild during the bench cannot change or remove the timed binary."""
    global CLI_LIB
    dst = os.path.join(out, "bin")
    libdir = os.path.dirname(os.path.dirname(cli))  # devel/lib
    for attempt in range(30):
        try:
            if os.path.isdir(dst):
                shutil.rmtree(dst)
            os.makedirs(dst)
            shutil.copy2(cli, dst)
            for f in sorted(os.listdir(libdir)):
                if f.startswith("lib") and ".so" in f:
                    shutil.copy2(os.path.join(libdir, f), dst)
            exe = os.path.join(dst, os.path.basename(cli))
            CLI_LIB = dst
            r = subprocess.run([exe, "help"], capture_output=True, text=True,
                               env=child_env(rhizodem=True))
            if r.returncode == 0 and "bench-run" in r.stdout + r.stderr:
                return exe, sha(exe)
        except OSError as e:
            say(f"copying {cli} failed ({e}); a build may be running, retrying in 10 s")
        time.sleep(10)
    sys.exit(f"run_bench: {cli} does not run; build it first: scripts/rhizodem build")


def settle_scene(n):
    return SETTLE_LARGE_SCENE if n > LARGE_BED else FULL_SCENE


def scene_key(path):
    """Hash of the parsed scene (comments and layout do not invalidate a cached bed)."""
    sc = read_scene(path)
    return hashlib.sha256(json.dumps(sc, sort_keys=True, default=str).encode()).hexdigest()[:16]


def tile_source(n):
    """The size whose settled bed, 2 x 2 copies of it, starts bed n: n = 4 m with twice m's
    lattice columns, above TILED_BED (N = 96000 from N = 24000; the smaller beds settle from
    their lattices as before). Settling N = 96000 from its lattice takes hours of one core
    here (it is 1.5 m tall); the copies only have to close their seams and let the upper
    half come to rest on the lower one."""
    m = n // 4
    if n % 4 == 0 and n > TILED_BED and ncol_for(n) == 2 * ncol_for(m):
        return m
    return None


def write_tiles(bed_txt, Wm, path):
    """2 x 2 copies of a settled bed (lines `x y theta r`): side by side, and the upper two
    dropped from 0.05 R_min above the lower ones' highest point, so that no disks overlap."""
    pts = [tuple(float(v) for v in l.split()) for l in open(bed_txt) if l.strip()]
    top = max(y + r for _, y, _, r in pts) + 0.05 * min(r for *_, r in pts)
    with open(path, "w") as f:
        for dy in (0.0, top):
            for dx in (0.0, Wm):
                for x, y, th, r in pts:
                    f.write(f"{x + dx!r} {y + dy!r} {th!r} {r!r}\n")
    return 2 * Wm


def make_bed(n, cli, lat_txt, W, out, resettle, tiles=None):
    """Settled bed of the lattice (rhizodem, automatic δt), cached in OUT. With tiles =
    (m, bedm.txt, width of bed m) it starts from 2 x 2 copies of that settled bed instead."""
    sample = os.path.join(out, f"bed{n}.sample")
    data = os.path.join(out, f"bed{n}.data")
    txt = os.path.join(out, f"bed{n}.txt")
    meta_path = os.path.join(out, f"bed{n}.json")
    settle_path = settle_scene(n)
    # "order": the settled disks are renumbered in strips (bench-run --strips), the order the
    # pair pass reads fastest; beds cached before that are settled again.
    key = {"lattice": sha(lat_txt), "scene": scene_key(settle_path), "width": W,
           "order": "strips"}
    if tiles:
        key = {"tiles_of": tiles[0], "bed": sha(tiles[1]), "scene": scene_key(settle_path),
               "width": 2 * tiles[2], "order": "strips"}
    if not resettle and all(os.path.isfile(p) for p in (sample, data, txt, meta_path)):
        try:
            meta = json.load(open(meta_path))
            if meta.get("key") == key:
                say(f"bed N={n}: cached ({os.path.relpath(sample, REPO)}, settled in "
                    f"{meta.get('settle_wall_s', float('nan')):.0f} s on {meta.get('date', '?')})")
                if meta.get("settle_time_s") is None:
                    meta["settle_steps"], meta["settle_time_s"] = sample_clock(sample)
                return sample, data, txt, meta
        except (ValueError, OSError):
            pass
    start, width = lat_txt, W
    if tiles:
        start = os.path.join(out, f"bed{n}_tiles.txt")
        width = write_tiles(tiles[1], tiles[2], start)
        say(f"bed N={n}: settling 2 x 2 copies of the settled bed N={tiles[0]} with rhizodem "
            f"({os.path.basename(settle_path)}, automatic δt; done once and cached)...")
    else:
        say(f"bed N={n}: settling the lattice with rhizodem ({os.path.basename(settle_path)}, "
            f"automatic δt; this is done once and cached; N=24000 takes minutes)...")
    t = time.time()
    cmd = [cli, "bench-run", "--scene", settle_path, "--lattice", start, "--width", repr(width),
           "--settle", "--strips", "--save", sample, "--export-lammps", data, "--steps", "0"]
    rc, _ = run_streaming(cmd, os.path.join(out, "logs", f"settle_{n}.log"), f"settle N={n}: ")
    if rc != 0:
        sys.exit(f"run_bench: settling N={n} failed (rc {rc}); see "
                 f"{os.path.join(out, 'logs', f'settle_{n}.log')}")
    meta = record_bed(n, out, key, settle_path, time.time() - t, tiles[0] if tiles else None)
    say(f"bed N={n}: settled in {meta['settle_wall_s']:.1f} s (simulated "
        f"{meta['settle_time_s']} s) -> {os.path.relpath(sample, REPO)}, "
        f"{os.path.relpath(data, REPO)}")
    return sample, data, txt, meta


def sample_clock(path):
    """(step, time [s]) from a sample file's header (None, None if it has none)."""
    step = t = None
    with open(path, errors="replace") as f:
        for _ in range(40):
            line = f.readline()
            if not line:
                break
            if line.startswith("step:"):
                step = int(line.split()[1])
            elif line.startswith("time:"):
                t = float(line.split()[1])
    return step, t


def record_bed(n, out, key, settle_path, wall, tiled_from=None):
    """bedN.txt (positions of bedN.data) and bedN.json (cache key, how it was settled, and
    the size whose copies it started from, if any)."""
    data, txt = os.path.join(out, f"bed{n}.data"), os.path.join(out, f"bed{n}.txt")
    _, pts = read_lammps_data(data)
    with open(txt, "w") as f:
        for x, y, r in pts:
            f.write(f"{x!r} {y!r} 0.0 {r!r}\n")
    sc = read_scene(settle_path)
    last = None
    log = os.path.join(out, "logs", f"settle_{n}.log")
    if os.path.isfile(log):
        for m in re.finditer(r"step (\d+)\s+t ([0-9.eE+-]+) s", open(log).read()):
            last = m
    meta = {"key": key, "settle_wall_s": wall, "date": datetime.date.today().isoformat(),
            "n": len(pts), "settle_scene": "bench/scenes/" + os.path.basename(settle_path),
            "settle": sc.get("settle", {}), "safety": sc.get("time", {}).get("safety"),
            "settle_steps_last_progress": int(last.group(1)) if last else None,
            "settle_steps": None, "settle_time_s": None,
            "settle_time_last_progress_s": float(last.group(2)) if last else None}
    if tiled_from:
        meta["tiled_from"] = tiled_from
    meta["settle_steps"], meta["settle_time_s"] = sample_clock(os.path.join(out, f"bed{n}.sample"))
    with open(os.path.join(out, f"bed{n}.json"), "w") as f:
        json.dump(meta, f, indent=1)
    return meta


# ---------------------------------------------------------------------------
# One timed run of each code.

def run_rhizodem(cli, scene, src_args, steps, log_path):
    cmd = [cli, "bench-run", "--scene", scene] + src_args + ["--dt", repr(DT),
                                                             "--steps", str(steps)]
    t = time.time()
    rc, out = run_streaming(cmd, log_path, "rhizodem: ")
    if rc != 0:
        sys.exit(f"run_bench: rhizodem failed (rc {rc}); see {log_path}")
    js = [l for l in out.splitlines() if l.strip().startswith("{")]
    if not js:
        sys.exit(f"run_bench: no JSON line from rhizodem; see {log_path}")
    r = json.loads(js[-1])
    r["process_wall_s"] = time.time() - t
    return r


LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
SPLIT_RE = re.compile(r"^(Pair|Neigh|Comm|Output|Modify|Other)\s*\|(.*)$")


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
    cmd = [cli, "bench-ab", "--samples", ",".join(samples), "--dt", repr(DT),
           "--work", repr(work), "--rounds", str(rounds)]
    log = os.path.join(out, "logs", "in_process.log")
    rc, text = run_streaming(cmd, log, "bench-ab: ")
    if rc != 0:
        sys.exit(f"run_bench: bench-ab failed (rc {rc}); see {log}")
    lines = [json.loads(l) for l in text.splitlines() if l.strip().startswith("{")]
    if len(lines) != len(samples):
        sys.exit(f"run_bench: bench-ab gave {len(lines)} lines for {len(samples)} beds; see {log}")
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


def run_lammps(lmp, data, steps, par, log_path):
    cmd = [lmp, "-in", DECK, "-log", log_path, "-screen", "none",
           "-var", "data", data, "-var", "steps", str(steps),
           "-var", "rho", repr(par["rho"]), "-var", "kn", repr(par["kn"]),
           "-var", "kt", repr(par["kt"]), "-var", "gn", "%.8g" % par["gn"],
           "-var", "gt", "%.8g" % par["gt"], "-var", "gnw", "%.8g" % par["gnw"],
           "-var", "gtw", "%.8g" % par["gtw"], "-var", "mu", repr(par["mu"]),
           "-var", "muw", repr(par["mu_wall"]), "-var", "dt", repr(par["dt"]),
           "-var", "skin", repr(par["skin"])]
    t = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True, env=child_env(), cwd=os.path.dirname(log_path))
    wall = time.time() - t
    text = open(log_path).read() if os.path.isfile(log_path) else ""
    if r.returncode != 0:
        sys.exit(f"run_bench: LAMMPS failed (rc {r.returncode}): {r.stdout[-2000:]}{r.stderr[-2000:]}"
                 f"\nsee {log_path}")
    res = None
    split = {}
    lines = text.splitlines()
    for k, line in enumerate(lines):
        m = LOOP_RE.search(line)
        if m and int(m.group(3)) == steps and res is None:
            T, n = float(m.group(1)), int(m.group(4))
            res = {"n": n, "steps": steps, "seconds": T,
                   "ns_per_particle_step": T / (steps * n) * 1e9}
            # MPI task timing breakdown that follows this loop line
            for l2 in lines[k + 1:k + 20]:
                s = SPLIT_RE.match(l2.strip())
                if s:
                    cols = [c.strip() for c in s.group(2).split("|")]
                    try:
                        split[s.group(1).lower()] = float(cols[1])
                    except (ValueError, IndexError):
                        pass
            for l2 in lines[k + 1:k + 40]:
                m2 = re.match(r"Neighbor list builds = (\d+)", l2.strip())
                if m2:
                    res["neighbor_builds"] = int(m2.group(1))
                m3 = re.match(r"Dangerous builds = (\d+)", l2.strip())
                if m3:
                    res["dangerous_builds"] = int(m3.group(1))
                    break
    if res is None:
        sys.exit(f"run_bench: no 'Loop time ... for {steps} steps' line in {log_path}")
    res["split_s"] = split
    num = r"([-+]?[0-9][0-9.eE+-]*)"
    m = re.search(r"BENCH_END ke_per_particle %s rke_per_particle %s contacts_per_particle %s"
                  r" ymax %s" % (num, num, num, num), text)
    if m:
        res["ke_per_particle"] = float(m.group(1))
        res["rke_per_particle"] = float(m.group(2))
        res["contacts_per_particle"] = float(m.group(3))
        res["ymax"] = float(m.group(4))
    res["process_wall_s"] = wall
    return res


# ---------------------------------------------------------------------------
# Machine / version information.

def machine_info():
    info = {"model": platform.processor() or platform.machine(), "cores": os.cpu_count(),
            "host": platform.node(), "kernel": platform.release()}
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, env=child_env()).stdout
        for line in out.splitlines():
            k, _, v = line.partition(":")
            k, v = k.strip(), v.strip()
            if k == "Model name":
                info["model"] = v
            elif k == "CPU(s)":
                info["cores"] = int(v)
            elif k == "Thread(s) per core":
                info["threads_per_core"] = int(v)
            elif k == "CPU max MHz":
                info["max_mhz"] = v
    except (OSError, ValueError):
        pass
    return info


def code_version():
    try:
        r = subprocess.run(["git", "-C", REPO, "describe", "--always", "--dirty"],
                           capture_output=True, text=True)
        if r.returncode == 0 and r.stdout.strip():
            return r.stdout.strip()
        return ("untracked (git describe failed: "
                + (r.stderr.strip().splitlines() or ["?"])[-1].replace("fatal: ", "") + ")")
    except OSError:
        return "unknown (no git)"


def lammps_version(lmp):
    try:
        r = subprocess.run([lmp, "-h"], capture_output=True, text=True, env=child_env())
        for line in r.stdout.splitlines():
            m = re.search(r"Large-scale Atomic/Molecular Massively Parallel Simulator - (.*)", line)
            if m:
                return m.group(1).strip()
    except OSError:
        pass
    return "?"


def loadavg():
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


# ---------------------------------------------------------------------------
# Main.

def main():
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
    ap.add_argument("--out", default=os.path.join(HERE, "out"), help="output folder (bench/out)")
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
        ap.error("--reps must be >= 1")
    if a.root_reps < 1:
        ap.error("--root-reps must be >= 1")
    if a.sizes:
        try:
            sizes = [int(s) for s in a.sizes.split(",") if s.strip()]
        except ValueError:
            ap.error("--sizes: comma-separated integers, e.g. 1500,6000")
        if not sizes or min(sizes) < 10:
            ap.error("--sizes: sizes must be >= 10")
    else:
        sizes = [1500] if a.quick else list(DEFAULT_SIZES)
    root_vs = None if a.no_root_vs else (a.root_vs or (None if a.quick else ROOT_VS_DEFAULT))
    reps = a.reps
    if reps < 3:
        print(f"run_bench: warning: --reps {reps} < 3; medians of fewer than 3 runs are not a "
              f"benchmark result", file=sys.stderr)
    if root_vs and a.root_reps < 3:
        print(f"run_bench: warning: --root-reps {a.root_reps} < 3; the root-run ratio needs 3 or more",
              file=sys.stderr)
    pstep = a.particle_steps or (QUICK_PARTICLE_STEPS if a.quick else FULL_PARTICLE_STEPS)
    out = os.path.abspath(a.out)
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    if not os.path.isfile(a.cli):
        sys.exit(f"run_bench: {a.cli} not found; build it first: scripts/rhizodem build")
    if not shutil.which(a.lmp):
        sys.exit(f"run_bench: LAMMPS ('{a.lmp}') not found (Debian package lammps)")
    gen = find_gen_lattice()
    cli, cli_sha = snapshot_cli(a.cli, out)
    command = "scripts/rhizodem bench" + ("" if len(sys.argv) == 1 else " " +
                                          " ".join(shlex.quote(x) for x in sys.argv[1:]))
    meta = {
        "command": command, "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "machine": machine_info(), "code_version": code_version(),
        "lammps_version": lammps_version(a.lmp), "lammps_binary": shutil.which(a.lmp),
        "rhizodem_cli": a.cli, "rhizodem_cli_sha256": cli_sha, "python": sys.version.split()[0], "quick": a.quick,
        "particle_steps_per_run": pstep,
        "sizes": sizes, "reps": reps, "loadavg_start": loadavg(),
        "threads": "one core each (OMP_NUM_THREADS=1, one MPI rank, rhizodem single-threaded)",
    }
    say(f"machine: {meta['machine']['model']} ({meta['machine']['cores']} CPUs); "
        f"code {meta['code_version']}; LAMMPS {meta['lammps_version']}; "
        f"sizes {sizes}, {reps} reps; load {meta['loadavg_start']}")

    scene = read_scene(FULL_SCENE)
    runs, summary, checks, effects, params_by_n, beds, control = [], {}, {}, {}, {}, {}, {}
    bed_metas = {}
    cases = ["static"] + ([] if a.no_sediment else ["sediment"])

    for n in sizes:
        lat_txt, lat_data, W = gen_lattice(n, out, gen)
        tiles = None
        m = tile_source(n)
        if m:
            lat_m, _, W_m = gen_lattice(m, out, gen)
            _, data_m, txt_m, _ = make_bed(m, cli, lat_m, W_m, out, a.resettle)
            tiles = (m, txt_m, read_lammps_data(data_m)[0])
        sample, bed_data, bed_txt, bed_meta = make_bed(n, cli, lat_txt, W, out, a.resettle, tiles)
        bed_metas[n] = bed_meta
        Wb, bed_pts = read_lammps_data(bed_data)
        beds[n] = (bed_txt, Wb, bed_pts)
        mean_r2 = sum(p[2] ** 2 for p in bed_pts) / len(bed_pts)
        par = lammps_params(scene, mean_r2)
        params_by_n[n] = par
        structure = bed_structure(bed_pts, Wb)
        bed_meta["structure"] = structure
        pairs0, walls0 = structure["pairs"], structure["walls"]
        steps = steps_for(n, pstep, a.steps)
        summary[n] = {}
        for case in cases:
            if case == "static":
                rz_src, lmp_data = ["--sample", sample], bed_data
            else:
                rz_src, lmp_data = ["--lattice", lat_txt, "--width", repr(W)], lat_data
            res = {"rhizodem": [], "lammps": []}
            for k in range(1, reps + 1):
                order = ["rhizodem", "lammps"] if k % 2 else ["lammps", "rhizodem"]
                for code in order:
                    say(f"{case:8s} N={n:<6d} {code:8s} rep {k}/{reps}: {steps} steps ...")
                    log = os.path.join(out, "logs", f"{code}_{case}_{n}_rep{k}.log")
                    if code == "rhizodem":
                        r = run_rhizodem(cli, FULL_SCENE, rz_src, steps, log)
                    else:
                        r = run_lammps(a.lmp, lmp_data, steps, par, log)
                    r.update({"code": code, "case": case, "rep": k, "order": order.index(code)})
                    res[code].append(r)
                    runs.append(r)
                    extra = ""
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
            summary[n][case] = s
            say(f"{case:8s} N={n:<6d} median rhizodem {s['rhizodem_ns']:.1f} ns/ps, LAMMPS "
                f"{s['lammps_ns']:.1f} ns/ps: ratio {s['ratio']:.2f}")
        # Same-work check: contacts, neighbor builds, kinetic energy.
        g = 9.81
        mean_m = par["mean_mass"]
        d_mean = 2 * sum(p[2] for p in bed_pts) / len(bed_pts)
        checks[n] = {}
        for case in cases:
            st = summary[n][case]
            c = {
                "z_start": 2.0 * pairs0 / n if case == "static" else 0.0,
                "wall_contacts_start": walls0 if case == "static" else 0,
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
            checks[n][case] = c

        # Effect costs (rhizodem only), on the same bed as a lattice file so the
        # scene's effects apply (a --sample run uses the scene saved in the sample).
        if not a.no_effects and n in EFFECT_SIZES:
            src = ["--lattice", bed_txt, "--width", repr(Wb)]
            times = {v[0]: [] for v in EFFECT_VARIANTS}
            eruns = {v[0]: [] for v in EFFECT_VARIANTS}
            for k in range(1, reps + 1):
                vs = EFFECT_VARIANTS if k % 2 else EFFECT_VARIANTS[::-1]
                for name, fn, _ in vs:
                    log = os.path.join(out, "logs", f"effects_{fn[:-5]}_{n}_rep{k}.log")
                    say(f"effects  N={n:<6d} {name:12s} rep {k}/{reps}: {steps} steps ...")
                    r = run_rhizodem(cli, os.path.join(SCENES, fn), src, steps, log)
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
            effects[n] = e
            say(f"effects  N={n}: cost ratio (on/off) friction {e['ratios']['friction_on_over_off']:.2f}, "
                f"damping {e['ratios']['damping_on_over_off']:.2f}, "
                f"cohesion {e['ratios']['cohesion_on_over_off']:.2f}")

    # Control of the scaling in N (rhizodem alone): the large bed against a bed of
    # the same size made of copies of the smallest bed (mirrored side by side, so the
    # side-wall contacts become contacts between copies). Same memory footprint and
    # contacts per particle; only the number of distinct contacts differs.
    n0 = min(sizes)
    if not a.no_control and "static" in cases:
        for n in sizes:
            if n == n0 or n % n0:
                continue
            copies = n // n0
            txt0, W0, pts0 = beds[n0]
            tile = os.path.join(out, f"tile{n}_from{n0}.txt")
            with open(tile, "w") as f:
                for c in range(copies):
                    for x, y, r in pts0:
                        xx = c * W0 + (W0 - x if c % 2 else x)
                        f.write(f"{xx!r} {y!r} 0.0 {r!r}\n")
            Wt = copies * W0
            steps = steps_for(n, pstep, a.steps)
            bed_txt, Wb, _ = beds[n]
            srcs = {"bed": ["--lattice", bed_txt, "--width", repr(Wb)],
                    "tiled": ["--lattice", tile, "--width", repr(Wt)],
                    "small": ["--lattice", txt0, "--width", repr(W0)]}
            nsteps = {"bed": steps, "tiled": steps, "small": steps_for(n0, pstep, a.steps)}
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
            control[n] = {
                "copies": copies, "from_n": n0, "steps": steps, "tile_file": tile, "tile_width": Wt,
                "bed_ns": median([r["ns_per_particle_step"] for r in res["bed"]]),
                "tiled_ns": median([r["ns_per_particle_step"] for r in res["tiled"]]),
                "bed_forces_ns": median([r["forces_s"] for r in res["bed"]]) / (steps * n) * 1e9,
                "tiled_forces_ns": median([r["forces_s"] for r in res["tiled"]]) / (steps * n) * 1e9,
                "small_forces_ns": median([r["forces_s"] for r in res["small"]]) / (nsteps["small"] * n0) * 1e9,
                "bed_contacts": [r["contacts"] for r in res["bed"]],
                "tiled_contacts": [r["contacts"] for r in res["tiled"]],
                "small_ns": median([r["ns_per_particle_step"] for r in res["small"]]),
                "small_steps": nsteps["small"],
            }
            say(f"control  N={n}: real bed {control[n]['bed_ns']:.1f} ns/ps, {copies} copies of the "
                f"N={n0} bed {control[n]['tiled_ns']:.1f} ns/ps (N={n0} itself: "
                f"{control[n]['small_ns']:.1f})")

    in_process = None
    if len(sizes) > 1 and "static" in cases:
        say(f"in-process: the beds of N = {', '.join(map(str, sizes))} stepped in turn (bench-ab) ...")
        n1 = max(sizes)
        copies = (copies_sample(cli, control[n1], n1, out), control[n1]) if n1 in control else None
        in_process = scaling_in_process(cli, sizes, out, IN_PROCESS_WORK, IN_PROCESS_ROUNDS, copies)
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
                                   a.root_reps, a.root_depth, child_env(rhizodem=True),
                                   child_env(), say)
        say(f"root-vs  median ns/particle-step (CPU): {root['short']} {root['old_ns']:.1f}, "
            f"current {root['new_ns']:.1f}: {root['speedup']:.2f}x; steps {root['old_steps']} "
            f"vs {root['new_steps']}")

    meta["loadavg_end"] = loadavg()
    meta["total_wall_s"] = time.time() - T0
    scaling = {}
    if len(sizes) > 1:
        n0, n1 = min(sizes), max(sizes)
        for case in cases:
            scaling[case] = {
                "n_small": n0, "n_large": n1,
                "rhizodem": summary[n1][case]["rhizodem_ns"] / summary[n0][case]["rhizodem_ns"],
                "lammps": summary[n1][case]["lammps_ns"] / summary[n0][case]["lammps_ns"],
            }
    results = {"meta": meta, "params": {str(n): p for n, p in params_by_n.items()},
               "summary": {str(n): v for n, v in summary.items()},
               "checks": {str(n): v for n, v in checks.items()},
               "effects": {str(n): v for n, v in effects.items()},
               "scaling": scaling, "scaling_in_process": in_process,
               "control": {str(n): v for n, v in control.items()},
               "beds": {str(n): v for n, v in bed_metas.items()},
               "same_work": same_work.check({str(n): v for n, v in checks.items()}),
               "root_vs": root, "per_particle_target": PER_PARTICLE_TARGET,
               "runs": runs}
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    md = report_md.report(results, EFFECT_VARIANTS)
    with open(os.path.join(out, "PERFORMANCE.md"), "w") as f:
        f.write(md)
    if a.report:
        os.makedirs(os.path.dirname(os.path.abspath(a.report)), exist_ok=True)
        with open(a.report, "w") as f:
            f.write(md)
    say(f"wrote {os.path.join(out, 'results.json')} and {os.path.join(out, 'PERFORMANCE.md')}"
        + (f" and {a.report}" if a.report else "") + f"; total {meta['total_wall_s']:.0f} s")
    if "sediment" in cases:
        for n in sizes:
            print(f"sediment_speedup_vs_lammps N={n} {summary[n]['sediment']['ratio']:.2f}")
    for n in effects:
        r = effects[n]["ratios"]
        print(f"effect_cost N={n} friction_on/off {r['friction_on_over_off']:.2f} "
              f"damping_on/off {r['damping_on_over_off']:.2f} cohesion_on/off {r['cohesion_on_over_off']:.2f}")
    for line in report_md.resultLines(results):
        print(line, flush=True)
    same_work.enforce(results["same_work"], sys.stderr)


if __name__ == "__main__":
    main()
