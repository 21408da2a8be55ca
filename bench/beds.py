"""The bench's configurations (bench/run_bench.py): the starting lattices
(shared/anchors/gen_lattice.py), the settled beds made from them once and cached in OUT, and
what a bed's contacts look like by height."""
import datetime
import hashlib
import json
import math
import os
import re
import subprocess
import sys
import time

from runner import FULL_SCENE, REPO, SCENES, read_scene, run_streaming, say, sha

# Beds larger than LARGE_BED are settled with settle_large.yaml (same material,
# looser settle criterion, largest settling δt): full.yaml's criterion takes
# about 10 minutes of an idle core at N = 24000 and more than an hour at
# N = 96000 (bench/README.md).
LARGE_BED = 6000
SETTLE_LARGE_SCENE = os.path.join(SCENES, "settle_large.yaml")
# Beds larger than TILED_BED start from 2 x 2 copies of a settled bed a quarter their
# size (tile_source).
TILED_BED = 24000
# Lattice columns per size (shared/anchors/README.md); other sizes keep the
# bed's aspect ratio (columns ~ sqrt(N)).
NCOL = {1500: 29, 6000: 58, 24000: 116, 96000: 232}


def find_gen_lattice():
    for p in (os.path.join(REPO, "shared", "anchors", "gen_lattice.py"),
              os.path.join(os.path.dirname(REPO), "shared", "anchors", "gen_lattice.py"),
              "/work/shared/anchors/gen_lattice.py"):
        if os.path.isfile(p):
            return p
    return None


def ncol_for(n):
    return NCOL.get(n, max(2, int(round(29 * math.sqrt(n / 1500.0)))))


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
