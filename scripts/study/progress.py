"""Progress of a sweep from its status files, and the final report."""
import os
import statistics
import sys
import time

from study import estimate as estimate_mod
from study import plan as plan_mod


def fmt_seconds(s):
    s = int(round(s))
    if s >= 3600:
        return "%dh%02dm" % (s // 3600, s % 3600 // 60)
    return "%dm%02ds" % (s // 60, s % 60) if s >= 60 else "%ds" % s


def sample_particles(path):
    """The particle count in a sample file's header, or None (not prepared yet, unreadable)."""
    try:
        with open(path) as f:
            for _ in range(40):
                line = f.readline()
                if not line:
                    break
                if line.startswith("particles:"):
                    return int(line.split(":", 1)[1])
    except (OSError, ValueError):
        pass
    return None


def run_costs(plan, out_dir, indices):
    """Each run's expected cost in seconds, index -> s: the dry run's estimate (estimate.py:
    the steps to its depth over the steps/s of finished runs of its sample and kind). A run
    whose group has no finished run yet gets its sample's particle count times the median
    cost per particle of the estimated runs (the median cost where that is unknown too);
    all 1 when nothing is known (then the ETA counts runs). Returns (costs, estimated):
    estimated is False when nothing was known."""
    rows, _ = estimate_mod.estimate(plan, out_dir, timing=False)
    known = {e["index"]: secs for e, st, steps, secs in rows if secs}
    particles = {}
    for e, *_ in rows:
        if e["sample_file"] not in particles:
            particles[e["sample_file"]] = sample_particles(e["sample_file"])
    per_particle = [known[e["index"]] / particles[e["sample_file"]] for e, *_ in rows
                    if e["index"] in known and particles[e["sample_file"]]]
    fallback = statistics.median(known.values()) if known else 1.0
    costs = {}
    for e, *_ in rows:
        i = e["index"]
        if i not in indices:
            continue
        n = particles[e["sample_file"]]
        if i in known:
            costs[i] = known[i]
        elif n and per_particle:
            costs[i] = n * statistics.median(per_particle)
        else:
            costs[i] = fallback
    return costs, bool(known)


class Progress:
    """Counts the runs of this session (indices) from their status files; prints a line
    `[sweep] progress: D/T done, F failed, R left[, W wait for their sample], ETA ...` when
    a count changes, or every `every` seconds. D counts the runs done before this session;
    W the runs neither done nor in this session (those of samples still being prepared); F
    also counts those of a sample whose preparation failed (their status says why).
    The ETA weighs each run by its expected cost (run_costs), so that the runs of a large
    sample count for what they take: elapsed × (cost left) / (cost of the runs finished).
    Before any run of this session has finished it is the estimate itself, (cost left) / jobs,
    marked as such, when the costs come from earlier runs and `jobs` is known."""

    def __init__(self, plan, out_dir, indices, every=30.0, stream=sys.stdout, jobs=None):
        self.plan, self.out_dir, self.stream, self.every = plan, out_dir, stream, every
        self.jobs = jobs
        self.indices = list(indices)
        self.total = len(plan["runs"])
        mine = set(self.indices)
        others = [e for e in plan["runs"] if e["index"] not in mine]
        # the others not done: those of samples being prepared, or whose preparation failed
        self.others = [e for e in others
                       if plan_mod.read_status(plan_mod.run_dir(out_dir, e)) != "done"]
        self.skipped = len(others) - len(self.others)
        self.costs, self.estimated = run_costs(plan, out_dir, mine)
        self.t0 = time.monotonic()
        self.last_line, self.last_time = None, 0.0

    def counts(self):
        """(done, failed, cost of the runs finished, cost of the runs left)."""
        done = failed = 0
        cost_done = cost_left = 0.0
        for i in self.indices:
            st = plan_mod.read_status(plan_mod.run_dir(self.out_dir, self.plan["runs"][i]))
            if st == "done":
                done += 1
            elif st and not st.startswith("interrupted"):  # interrupted: it goes on when rerun
                failed += 1
            else:
                cost_left += self.costs[i]
                continue
            cost_done += self.costs[i]
        return done, failed, cost_done, cost_left

    def line(self):
        done, failed, cost_done, cost_left = self.counts()
        finished, left = done + failed, len(self.indices) - done - failed
        elapsed = time.monotonic() - self.t0
        if left == 0:
            eta = "finished in %s" % fmt_seconds(elapsed)
        elif finished:
            eta = "ETA %s" % fmt_seconds(elapsed / cost_done * cost_left)
        elif self.estimated and self.jobs:
            eta = "ETA ~%s (estimated from earlier runs' steps/s, %d at a time; %s elapsed)" % (
                fmt_seconds(max(cost_left / self.jobs - elapsed, 0.0)), self.jobs, fmt_seconds(elapsed))
        else:
            eta = "ETA unknown (no run finished yet, %s elapsed)" % fmt_seconds(elapsed)
        unprepared = sum((plan_mod.read_status(plan_mod.run_dir(self.out_dir, e)) or "")
                         .startswith("failed") for e in self.others)
        waiting = len(self.others) - unprepared
        wait = ", %d wait for their sample" % waiting if waiting else ""
        return "[sweep] progress: %d/%d done, %d failed, %d left%s, %s" % (
            done + self.skipped, self.total, failed + unprepared, left, wait, eta), left

    def poll(self):
        text, left = self.line()
        key = text.split(", ETA")[0].split(", finished")[0]
        now = time.monotonic()
        if key != self.last_line or now - self.last_time >= self.every:
            print(text, file=self.stream, flush=True)
            self.last_line, self.last_time = key, now
        return left


def report(plan, out_dir, stream=sys.stdout):
    """Failed or missing runs with their diagnosis; returns the number of runs not done."""
    bad = []
    for e in plan["runs"]:
        st = plan_mod.read_status(plan_mod.run_dir(out_dir, e))
        if st != "done":
            bad.append((e, st or "missing (no status file: not run, or killed before it ended)"))
    n = len(plan["runs"])
    print("[sweep] %s: %d runs, %d done, %d not done (outputs in %s)"
          % (plan["sweep"], n, n - len(bad), len(bad), os.path.join(os.path.abspath(out_dir), "runs")),
          file=stream)
    for e, st in bad:
        print("[sweep]   %s (run %d): %s" % (e["run_id"], e["index"], st), file=stream)
    if bad:
        print("[sweep] rerun the same command to run the runs that are not done again", file=stream)
    stream.flush()
    return len(bad)
