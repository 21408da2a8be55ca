#!/usr/bin/python3
"""Which Debian package provides every Python module and shared library rhizodem needs,
and is each one installed by the package list?

usage: deb_deps.py [--packages FILE] [--devel-lib DIR]

The Python modules are those imported by the files of scripts/, test/ and bench/
(*.py, and the Python inside shell scripts: `python3 - <<'PY'` blocks and
`python3 -c '…'` lines); the shared libraries are those `ldd` lists for every ELF
file under DIR (the workspace's devel/lib). Each is mapped to its Debian package
with `dpkg -S`; a package counts when it is in FILE (default
scripts/deb_packages.txt) or among the installed packages those pull in through
Depends/Pre-Depends (`apt-cache depends --recurse --installed`; recommends are not
installed by the front end, so they do not count). Prints every problem, naming the
module or library, who needs it and the package, and exits 1 if there is one.
"""
import argparse
import ast
import importlib.util
import os
import re
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCAN_DIRS = ("scripts", "test", "bench")
# The one module the package builds itself (its messages), found in the workspace.
OWN_MODULES = {"rhizodem"}


def read_package_list(path):
    with open(path) as f:
        return [line.split("#", 1)[0].strip() for line in f if line.split("#", 1)[0].strip()]


def _python_sources(path):
    """The Python texts of one file: the whole file, or the snippets of a shell script."""
    with open(path, errors="replace") as f:
        text = f.read()
    if path.endswith(".py") or text.startswith("#!/usr/bin/python3") or text.startswith("#!/usr/bin/env python"):
        return [text]
    if not (path.endswith(".sh") or text.startswith("#!/usr/bin/env bash") or text.startswith("#!/bin/bash")):
        return []
    snippets = [m.group(2) for m in re.finditer(r"python3[^\n]*<<-?\s*'?(\w+)'?\n(.*?)\n\1\n", text, re.S)]
    snippets += re.findall(r"python3 -c '([^']*)'", text)
    return snippets


def _imports(source):
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return set()
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def _is_local(name, directory):
    """A module of the repository itself: next to the importer, or in scripts/ or test/py/."""
    for d in (directory, os.path.join(REPO, "scripts"), os.path.join(REPO, "test", "py")):
        if os.path.isfile(os.path.join(d, name + ".py")) or os.path.isdir(os.path.join(d, name)):
            return True
    return False


def imported_modules(repo=REPO):
    """{top-level module: [files importing it]} for the modules that are not the repository's own."""
    found = {}
    for top in SCAN_DIRS:
        for dirpath, dirnames, filenames in os.walk(os.path.join(repo, top)):
            dirnames[:] = [d for d in dirnames if d != "__pycache__"
                           and os.path.join(dirpath, d) != os.path.join(repo, "bench", "out")]
            for fn in sorted(filenames):
                path = os.path.join(dirpath, fn)
                for src in _python_sources(path):
                    for name in _imports(src):
                        if name in OWN_MODULES or _is_local(name, dirpath):
                            continue
                        found.setdefault(name, []).append(os.path.relpath(path, repo))
    for ci in (os.path.join(repo, ".ci", "run"),):
        if os.path.isfile(ci):
            for src in _python_sources(ci):
                for name in _imports(src):
                    found.setdefault(name, []).append(os.path.relpath(ci, repo))
    return {k: sorted(set(v)) for k, v in sorted(found.items())}


def module_file(name):
    """The file (or package folder) a module is loaded from; '' for a built-in; None if missing."""
    spec = importlib.util.find_spec(name)
    if spec is None:
        return None
    if spec.origin in ("built-in", "frozen"):
        return ""
    if spec.origin:
        return spec.origin
    locs = list(spec.submodule_search_locations or [])
    return locs[0] if locs else ""


def _elf_files(top):
    for dirpath, _, filenames in os.walk(top):
        for fn in filenames:
            path = os.path.join(dirpath, fn)
            if os.path.islink(path) or not os.path.isfile(path):
                continue
            with open(path, "rb") as f:
                if f.read(4) == b"\x7fELF":
                    yield path


def linked_libraries(devel_lib):
    """{library path or 'NAME (not found)': [binaries]} outside the workspace, from ldd."""
    found = {}
    for path in sorted(_elf_files(devel_lib)):
        out = subprocess.run(["ldd", path], capture_output=True, text=True).stdout
        for line in out.splitlines():
            m = re.match(r"\s*(\S+) => not found", line)
            if m:
                found.setdefault(m.group(1) + " (not found)", []).append(path)
                continue
            m = re.match(r"\s*(?:\S+ => )?(/\S+) \(0x", line)
            if m and not os.path.realpath(m.group(1)).startswith(os.path.realpath(os.path.dirname(devel_lib))):
                found.setdefault(m.group(1), []).append(path)
    return found


def _path_variants(path):
    real = os.path.realpath(path)
    out = [path, real]
    for p in (path, real):
        if p.startswith("/usr/lib/") or p.startswith("/usr/bin/"):
            out.append(p[4:])
        elif p.startswith("/lib/") or p.startswith("/bin/") or p.startswith("/lib64/"):
            out.append("/usr" + p)
    return list(dict.fromkeys(out))


def owning_packages(paths):
    """{path: package or None} by dpkg -S (merged-/usr and symlink variants tried)."""
    variants = {p: _path_variants(p) for p in paths}
    allv = sorted({v for vs in variants.values() for v in vs})
    owner = {}
    if allv:
        out = subprocess.run(["dpkg", "-S"] + allv, capture_output=True, text=True).stdout
        for line in out.splitlines():
            pkgs, _, file = line.partition(": ")
            if file and "diversion" not in pkgs:
                owner.setdefault(file.strip(), pkgs.split(",")[0].strip().split(":")[0])
    return {p: next((owner[v] for v in vs if v in owner), None) for p, vs in variants.items()}


def closure(packages):
    """The listed packages and every installed package they pull in (Depends, Pre-Depends)."""
    cmd = ["apt-cache", "depends", "--recurse", "--installed", "--no-recommends", "--no-suggests",
           "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances"] + list(packages)
    out = subprocess.run(cmd, capture_output=True, text=True).stdout
    names = set(packages)
    for line in out.splitlines():
        if line and not line[0].isspace():
            names.add(line.strip().strip("<>").split(":")[0])
    return names


def guess_package(module):
    """Debian's name for a Python module's package, if apt knows it (for a module not installed)."""
    cand = "python3-" + module.lower().replace("_", "-")
    r = subprocess.run(["apt-cache", "show", "--no-all-versions", cand], capture_output=True, text=True)
    return cand if r.returncode == 0 and r.stdout.strip() else None


def check(package_file, devel_lib):
    """Problems as (kind, name, message) triples; an empty list means all is provided."""
    listed = read_package_list(package_file)
    provided = closure(listed)
    lst = os.path.relpath(package_file, REPO)
    problems = []
    modules = imported_modules()
    files = {m: module_file(m) for m in modules}
    owners = owning_packages([f for f in files.values() if f])
    for m, users in modules.items():
        who = ", ".join(users)
        if files[m] is None:
            guess = guess_package(m)
            hint = ("Debian's package %s provides it" % guess) if guess else "no Debian package named python3-%s" % m
            problems.append(("python", m, "module '%s' (imported by %s) is not installed: %s; add it to %s"
                             % (m, who, hint, lst)))
        elif files[m]:
            pkg = owners[files[m]]
            if pkg is None:
                problems.append(("python", m, "module '%s' (imported by %s) is loaded from %s, which no Debian "
                                 "package installed (by hand?)" % (m, who, files[m])))
            elif pkg not in provided:
                problems.append(("python", m, "module '%s' (imported by %s) comes from Debian package '%s', which "
                                 "is neither in %s nor pulled in by a package there" % (m, who, pkg, lst)))
    if devel_lib:
        libs = linked_libraries(devel_lib)
        lib_owner = owning_packages([p for p in libs if not p.endswith("(not found)")])
        for lib, users in sorted(libs.items()):
            who = ", ".join(sorted({os.path.basename(u) for u in users})[:4])
            if lib.endswith("(not found)"):
                problems.append(("library", lib, "shared library %s, linked by %s, is missing" % (lib, who)))
            elif lib_owner[lib] is None:
                problems.append(("library", lib, "shared library %s, linked by %s, belongs to no Debian package"
                                 % (lib, who)))
            elif lib_owner[lib] not in provided:
                problems.append(("library", lib, "shared library %s, linked by %s, comes from Debian package '%s', "
                                 "which is neither in %s nor pulled in by a package there"
                                 % (lib, who, lib_owner[lib], lst)))
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--packages", default=os.path.join(REPO, "scripts", "deb_packages.txt"))
    ap.add_argument("--devel-lib", default=os.path.join(REPO, ".ws", "devel", "lib"))
    args = ap.parse_args()
    if not os.path.isfile(args.packages):
        sys.exit("deb_deps: no package list at '%s'" % args.packages)
    devel = args.devel_lib if os.path.isdir(args.devel_lib) else None
    if devel is None:
        print("deb_deps: no built binaries at '%s': shared libraries not checked" % args.devel_lib)
    problems = check(args.packages, devel)
    for _, _, msg in problems:
        print(msg)
    print("%d problem(s)" % len(problems))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
