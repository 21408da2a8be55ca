"""Running the two codes for the bench (bench/run_bench.py): the child programs' environment
and progress, one timed run of rhizodem (`bench-run`) and of LAMMPS (bench/lammps/in.bench2d),
the LAMMPS coefficients equivalent to rhizodem's law, and the scene files they read."""
import hashlib
import json
import math
import os
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DEFAULT_CLI = os.path.join(REPO, ".ws", "devel", "lib", "rhizodem", "rhizodem_cli")
DECK = os.path.join(HERE, "lammps", "in.bench2d")
SCENES = os.path.join(HERE, "scenes")
FULL_SCENE = os.path.join(SCENES, "full.yaml")
DT = 3e-7          # δt of the LAMMPS deck, used by both codes

T0 = time.time()


def steps_for(n, particle_steps, override):
    """Steps of a timed run at size n: about particle_steps / n, in hundreds (at least 100),
    or override where given."""
    if override:
        return override
    return max(100, int(round(particle_steps / n / 100.0)) * 100)


def say(msg):
    print(f"[bench {time.time() - T0:7.1f}s] {msg}", flush=True)


def sha(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()[:16]


def median(xs):
    return statistics.median(xs) if xs else float("nan")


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
