"""What the bench ran on (bench/run_bench.py): the machine, the code's version and LAMMPS's,
the load."""
import os
import platform
import re
import subprocess

from runner import REPO, child_env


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
