"""Reading a sweep output directory: runs, their status and their cap-force series.

Layout (written by the sweep runner): DIR/runs/<run_id>/ holds run.yaml, status,
and either cap_force.csv + summary.yaml (`rhizodem_cli grow`) or run.bag (the ROS
node graph). Both go through load_series(), which returns the same Series.
A run that cannot be used raises BadRun with a message naming the file and what
is wrong; the caller lists it and carries on with the other runs.
"""
import os
import warnings

import numpy as np
import yaml


class BadRun(Exception):
    """A run whose files cannot be used (the message names the file)."""


class Run:
    """One run of the sweep: its description from run.yaml and, once loaded, its series."""

    def __init__(self, run_dir, meta):
        self.dir = run_dir
        self.run_id = str(meta.get("run_id") or os.path.basename(run_dir))
        self.kind = str(meta.get("kind", "grow"))
        self.sample = str(meta.get("sample", ""))
        self.overrides = dict(meta.get("overrides") or {})
        self.group = dict(meta.get("group") or {})
        self.mean_d = meta.get("mean_d")
        self.scene = meta.get("scene")
        self.series = None

    def value(self, key):
        """A scene key's value: the run's override, its group, else the scene file."""
        if key in self.overrides:
            return float(self.overrides[key])
        if key in self.group:
            return float(self.group[key])
        return scene_value(self.scene, key)

    def group_key(self):
        """(kind, sample, sorted group items): runs that differ only by the seed position."""
        items = tuple(sorted((str(k), v) for k, v in self.group.items() if k != "sample"))
        return (self.kind, self.sample, items)


def scene_value(path, key):
    """Value of a dotted key (root.kb) in a scene YAML file, or None."""
    if not path or not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            node = yaml.safe_load(f)
        for part in key.split("."):
            node = node[part]
        return float(node)
    except (yaml.YAMLError, KeyError, TypeError, ValueError, OSError):
        return None


class Series:
    """A run's cap force below the surface (depth > 0), in <m>g."""

    def __init__(self, force_mg, mg, mean_d, source, records):
        self.force_mg = force_mg
        self.mg = mg
        self.mean_d = mean_d
        self.source = source
        self.records = records


def read_status(run_dir):
    """('done', '') | ('failed', text) | ('missing', text) from DIR/runs/<id>/status
    (an `interrupted` run, checkpointed to go on, is missing: it has not finished)."""
    path = os.path.join(run_dir, "status")
    if not os.path.isfile(path):
        return "missing", "no status file (the run never finished)"
    with open(path, errors="replace") as f:
        line = f.readline().strip()
    if line == "done":
        return "done", ""
    if line.startswith("failed"):
        return "failed", line[len("failed"):].strip() or "no diagnosis"
    if line.startswith("interrupted"):
        return "missing", line
    return "failed", "unexpected status line %r" % line


def discover(sweep_dir):
    """(runs, problems): every run directory with a readable run.yaml, and
    (run_id, status, reason) for the ones that cannot be read."""
    runs_dir = os.path.join(sweep_dir, "runs")
    runs, problems = [], []
    for name in sorted(os.listdir(runs_dir)):
        d = os.path.join(runs_dir, name)
        if not os.path.isdir(d):
            continue
        path = os.path.join(d, "run.yaml")
        status, why = read_status(d)
        if not os.path.exists(path) and status == "failed":
            # Failed before it started (its sample could not be prepared): the status says why.
            problems.append((name, status, why))
            continue
        try:
            with open(path) as f:
                meta = yaml.safe_load(f)
            if not isinstance(meta, dict):
                raise ValueError("not a mapping")
        except (OSError, yaml.YAMLError, ValueError) as e:
            problems.append((name, "bad", "%s: cannot read run.yaml: %s" % (path, e)))
            continue
        runs.append(Run(d, meta))
    return runs, problems


def summary_values(text):
    """key -> float for the `key: value  # comment` lines of a summary."""
    out = {}
    for line in text.splitlines():
        if ":" not in line or line.lstrip().startswith("#"):
            continue
        key, val = line.split(":", 1)
        try:
            out[key.strip()] = float(val.split("#")[0])
        except ValueError:
            pass
    return out


def _mean_d(run, summary, where):
    if run.mean_d is not None:
        return float(run.mean_d)
    if summary.get("depth_d"):
        return summary["depth"] / summary["depth_d"]
    raise BadRun("%s: no mean_d in run.yaml and no depth/depth_d in %s" %
                 (os.path.join(run.dir, "run.yaml"), where))


def _finish(force, depth, mg, mean_d, path):
    if not np.all(np.isfinite(force)) or not np.all(np.isfinite(depth)):
        raise BadRun("%s: non-finite force or depth values" % path)
    below = depth > 0
    if not np.any(below):
        raise BadRun("%s: no record below the surface (depth > 0) among %d" % (path, len(depth)))
    return Series(force[below], mg, mean_d, path, len(depth))


def first_bad_line(path, header, cols):
    """'line N: what is wrong' for the first data line that does not parse, or None."""
    with open(path, errors="replace") as f:
        next(f)
        for n, line in enumerate(f, start=2):
            fields = line.rstrip("\n").split(",")
            shown = line.strip()[:60]
            if len(fields) != len(header):
                return "line %d %r: %d fields, the header has %d" % (n, shown, len(fields), len(header))
            for c in cols:
                try:
                    float(fields[c])
                except ValueError:
                    return "line %d %r: %s = %r is not a number" % (n, shown, header[c], fields[c])
    return None


def load_csv(run):
    """The series of a batch run: cap_force.csv and summary.yaml."""
    path = os.path.join(run.dir, "cap_force.csv")
    spath = os.path.join(run.dir, "summary.yaml")
    summary = {}
    if os.path.isfile(spath):
        with open(spath, errors="replace") as f:
            summary = summary_values(f.read())
    try:
        with open(path) as f:
            header = f.readline().strip().split(",")
    except (OSError, UnicodeDecodeError) as e:
        raise BadRun("%s: cannot read: %s" % (path, e))
    if "depth" not in header or not ("force_mg" in header or "axial" in header):
        raise BadRun("%s: header %r lacks depth and force_mg/axial columns" % (path, ",".join(header)))
    cols = [header.index("depth"), header.index("force_mg" if "force_mg" in header else "axial")]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # an empty file: said below
            data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=cols, ndmin=2)
    except (ValueError, IndexError, UnicodeDecodeError) as e:
        raise BadRun("%s: corrupt: %s" % (path, first_bad_line(path, header, cols) or e))
    if data.shape[0] == 0:
        raise BadRun("%s: no records" % path)
    mg = summary.get("mg")
    force = data[:, 1]
    if "force_mg" not in header:
        if not mg:
            raise BadRun("%s: no force_mg column and no mg in %s" % (path, spath))
        force = force / mg
    if not mg and "axial" in header:
        both = np.loadtxt(path, delimiter=",", skiprows=1, usecols=[header.index("axial"), cols[1]],
                          ndmin=2)
        nz = both[:, 1] != 0
        mg = float(np.median(both[nz, 0] / both[nz, 1])) if np.any(nz) else None
    return _finish(force, data[:, 0], mg, _mean_d(run, summary, spath), path)


def load_bag(run):
    """The series of a node-graph run: the bag's */cap_force topic, <m>g from run_end."""
    path = os.path.join(run.dir, "run.bag")
    try:
        import rosbag
    except ImportError as e:
        raise BadRun("%s: cannot import rosbag (%s): run analyze with /usr/bin/python3 and "
                     "python3-rosbag installed" % (path, e))
    try:
        with rosbag.Bag(path) as bag:
            topics = bag.get_type_and_topic_info().topics
            cap = [t for t in topics if t == "/cap_force" or t.endswith("/cap_force")]
            end = [t for t in topics if t == "/run_end" or t.endswith("/run_end")]
            if not cap:
                raise BadRun("%s: no cap_force topic (topics: %s)" % (path, ", ".join(sorted(topics))))
            if not end:
                raise BadRun("%s: no run_end message, so no <m>g: the run did not end" % path)
            msg = next(m for _, m, _ in bag.read_messages(topics=end[:1]))
            summary = summary_values(msg.summary)
            rows = [(m.depth, m.axial) for _, m, _ in bag.read_messages(topics=cap[:1])]
    except BadRun:
        raise
    except Exception as e:  # rosbag raises several unrelated types on a damaged bag
        raise BadRun("%s: cannot read the bag: %s: %s" % (path, type(e).__name__, e))
    mg = summary.get("mg")
    if not mg:
        raise BadRun("%s: run_end summary has no mg" % path)
    if not rows:
        raise BadRun("%s: no cap_force messages" % path)
    data = np.array(rows, dtype=float)
    return _finish(data[:, 1] / mg, data[:, 0], mg, _mean_d(run, summary, path + " run_end"), path)


def load_series(run):
    """The run's Series, from cap_force.csv if there is one, else from run.bag."""
    if os.path.isfile(os.path.join(run.dir, "cap_force.csv")):
        return load_csv(run)
    if os.path.isfile(os.path.join(run.dir, "run.bag")):
        return load_bag(run)
    raise BadRun("%s: neither cap_force.csv nor run.bag" % run.dir)
