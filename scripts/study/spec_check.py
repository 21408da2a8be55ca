"""A sweep checked by the build before anything runs: every key a scene knows, every run's
values within their ranges, every preparation's `prepare_set` (`rhizodem_cli check`), and
every sample file given that the build reads (`rhizodem_cli summary`: its format, its
checksum, its contact histories). A spec that fails is refused as a whole (SpecError, exit 2)
with the runs and the reasons, so that a typo or a broken file does not become failed runs on
a cluster's queue, and nothing in DIR changes."""
import os
import subprocess
import tempfile

from study.spec import SpecError

UNKNOWN = "override of unknown key '"
SHOWN = 5  # reasons named in the message; the rest are counted


def check_lists(cli, scene, lists):
    """`rhizodem_cli check SCENE --sets FILE` of these --set values: one reason per list,
    None where the scene loads."""
    with tempfile.TemporaryDirectory(prefix="rhizodem-check-") as tmp:
        path = os.path.join(tmp, "sets.txt")
        with open(path, "w") as f:
            f.write("".join(l + "\n" for l in lists))
        p = subprocess.run([cli, "check", scene, "--sets", path], capture_output=True, text=True)
    out = p.stdout.splitlines()
    if len(out) != len(lists) or p.returncode not in (0, 2):
        raise SpecError("%s check %s failed (exit %d): %s" % (
            os.path.basename(cli), scene, p.returncode, (p.stderr.strip() or p.stdout.strip())[-400:]))
    return [None if line == "ok" else line.split(": ", 1)[-1] for line in out]


def check_values(cli, spec):
    """Every run's overrides in its scene, and every preparation's prepare_set in the sample
    scene: a key a run's scene does not know is named on its own; the other reasons, grouped
    by reason, in one SpecError."""
    refused = {}  # reason -> names
    by_scene = {}
    for r in spec.runs:
        by_scene.setdefault(r.scene, []).append(r)
    for scene, runs in by_scene.items():
        lists = sorted({r.set_arg() for r in runs})
        reasons = dict(zip(lists, check_lists(cli, scene, lists)))
        for why in reasons.values():
            if why and UNKNOWN in why:
                key = why.split(UNKNOWN, 1)[1].split("'", 1)[0]
                raise SpecError("%s: key '%s' is not a key of the scene %s (%s: %s); allowed: the "
                                "scene keys of README.md, 'Scene files' (root.*, time.*, neighbor.*, "
                                "diagnostics.*)" % (spec.path, key, scene, os.path.basename(cli), why))
        for r in runs:
            if reasons[r.set_arg()]:
                refused.setdefault(reasons[r.set_arg()], []).append("run " + r.run_id)
    for s in spec.samples:
        if s.prepare:
            why = check_lists(cli, s.prepare, [s.prepare_arg()])[0]
            if why:
                refused.setdefault(why, []).append("sample %s (prepare_set)" % s.name)
    if not refused:
        return
    total = sum(len(v) for v in refused.values())
    parts = []
    for why, names in list(refused.items())[:SHOWN]:
        parts.append("%s (%s)" % (why, ", ".join(names[:3]) + (
            ", and %d more" % (len(names) - 3) if len(names) > 3 else "")))
    more = len(refused) - SHOWN
    raise SpecError("%s: %d of the spec's runs and preparations have overrides their scene refuses, "
                    "so nothing was run: %s%s" % (spec.path, total, "; ".join(parts),
                                                  "; and %d more reasons" % more if more > 0 else ""))


def check_samples(cli, spec):
    """The sample files the spec gives, read by the build as a run reads them."""
    for s in spec.samples:
        if not s.file:
            continue
        p = subprocess.run([cli, "summary", s.file], capture_output=True, text=True)
        if p.returncode != 0:
            why = (p.stderr.strip().splitlines() or ["exit %d" % p.returncode])[-1]
            raise SpecError("%s: sample %s: %s; allowed: a sample file of rhizodem_cli prepare "
                            "(nothing was run)" % (spec.path, s.name, why.replace("rhizodem: error: ", "")))


def check(cli, spec):
    check_values(cli, spec)
    check_samples(cli, spec)
