#!/usr/bin/python3
"""A rhizodem run for ParaView: VTK XML PolyData series (.vtp) with a .pvd each.

usage: vtk_export.py SRC -o DIR [--every K] [--quiet]
       (scripts/rhizodem export SRC -o DIR [--every K])

SRC is an experiment bag (topics particles, contacts, root_state) or a batch
run directory written by `rhizodem_cli grow ... --snapshots N` (its snapshots/
folder). DIR gets three series, each frame one file, and one collection per
series with the simulation time of every frame:

  particles_NNNNNN.vtp  particles.pvd   one point (a vertex) per disk, z = 0; point
                                        data radius, diameter [m], velocity (3-vector)
                                        [m/s], omega [rad/s], theta [rad], id
  contacts_NNNNNN.vtp   contacts.pvd    one line per contact, its branch (the two
                                        centres of a pair; a centre and its foot on the
                                        wall; a centre and the closest point of the
                                        root's axis; ...); cell data kind (0 pair,
                                        1 wall, 2 root, 3 root_wall, 4 root_self), i, j,
                                        normal_elastic, normal_damping, cohesive,
                                        normal_total, tangential [N], sliding, normal,
                                        force (on i, 3-vectors), contact_point [m]
  root_NNNNNN.vtp       root.pvd        one line per root body (0 = the seed), point
                                        and cell data radius [m], cell data body and
                                        meristem (1 on the last body)

NNNNNN counts the frames of a series (0, 1, ...); every file also holds the
field data TimeValue [s] and step (and for contacts exact: 1 when the parts
are those of the step's force pass, 0 when read off the state without
dashpots; bags recorded before the parts existed give pairs only, with
damping and cohesive parts 0 and exact 0). --every K keeps every K-th frame
of each series. Files of an earlier export in DIR (the three series and their
.pvd) are removed first.

Exit status 0 when written, 1 when SRC cannot be read (named in the message),
2 for a bad command line.
"""
import argparse
import csv
import math
import os
import re
import sys
import time

import numpy as np

KINDS = ("pair", "wall", "root", "root_wall", "root_self")
SERIES = ("particles", "contacts", "root")


class ExportError(Exception):
    pass


# ---------------------------------------------------------------- frames
# A frame is a dict: step, time and the arrays of one series.

def _particles_frame(step, t, x, y, theta, vx, vy, omega, radius, ids=None):
    n = len(x)
    return {"step": int(step), "time": float(t),
            "x": np.asarray(x, float), "y": np.asarray(y, float),
            "theta": np.asarray(theta, float), "vx": np.asarray(vx, float),
            "vy": np.asarray(vy, float), "omega": np.asarray(omega, float),
            "radius": np.asarray(radius, float),
            "id": np.arange(n, dtype=np.int64) if ids is None else np.asarray(ids, np.int64)}


# ---------------------------------------------------------------- run directory

class _GroupedCsv:
    """Rows of one snapshots/*.csv, handed out per step in the file's order."""

    def __init__(self, path, header):
        self.path = path
        try:
            self.f = open(path, newline="")
        except OSError as e:
            raise ExportError("cannot read '%s': %s" % (path, e.strerror or e))
        self.reader = csv.reader(self.f)
        first = next(self.reader, None)
        if first != header:
            raise ExportError("'%s' is not a snapshot file: its header is %s, expected %s"
                              % (path, ",".join(first or ["(empty)"]), ",".join(header)))
        self.ncol = len(header)
        self.pending = None

    def _next(self):
        row = next(self.reader, None)
        if row is not None and len(row) != self.ncol:
            raise ExportError("'%s' line %d: %d fields, expected %d"
                              % (self.path, self.reader.line_num, len(row), self.ncol))
        return row

    def rows(self, step, count):
        """The `count` rows of `step`; None if the file ends first (a cut-off run)."""
        out = []
        while len(out) < count:
            row = self.pending if self.pending is not None else self._next()
            self.pending = None
            if row is None:
                return None
            if row[0] != str(step):
                raise ExportError("'%s' line %d: step %s, expected %d more rows of step %d "
                                  "(index.csv and the file disagree)"
                                  % (self.path, self.reader.line_num, row[0], count - len(out), step))
            out.append(row)
        return out

    def close(self):
        self.f.close()


def _floats(path, rows, cols):
    try:
        return np.array([[float(r[c]) for c in cols] for r in rows], dtype=float).reshape(len(rows), len(cols))
    except ValueError as e:
        raise ExportError("'%s': a value that is not a number (%s)" % (path, e))


def run_dir_frames(d):
    """(particles, contacts, root) frame generators of a run directory's snapshots/."""
    snap = os.path.join(d, "snapshots")
    index = os.path.join(snap, "index.csv")
    if not os.path.isfile(index):
        what = "a run directory" if os.path.isfile(os.path.join(d, "summary.yaml")) or \
            os.path.isfile(os.path.join(d, "cap_force.csv")) else "a directory"
        raise ExportError("'%s' is %s without snapshots (no %s): run `rhizodem grow SCENE "
                          "--sample FILE -o DIR --snapshots N` to write them" % (d, what, index))
    entries = []
    with open(index, newline="") as f:
        r = csv.reader(f)
        head = next(r, None)
        if head != ["step", "time", "particles", "contacts", "root_bodies", "exact"]:
            raise ExportError("'%s' is not a snapshot index: header %s" % (index, head))
        for row in r:
            try:
                step, t, n, m, b, exact = int(row[0]), float(row[1]), int(row[2]), int(row[3]), \
                    int(row[4]), int(row[5])
            except (ValueError, IndexError):
                raise ExportError("'%s' line %d is not step,time,particles,contacts,root_bodies,exact: %s"
                                  % (index, r.line_num, ",".join(row)))
            if entries and step <= entries[-1][0]:
                raise ExportError("'%s' line %d: step %d after step %d (steps must increase)"
                                  % (index, r.line_num, step, entries[-1][0]))
            entries.append((step, t, n, m, b, exact))
    if not entries:
        raise ExportError("'%s' lists no snapshot" % index)
    return entries, snap


def _run_dir_series(entries, snap, which):
    files = {"particles": ("particles.csv", ["step", "id", "x", "y", "theta", "vx", "vy", "omega", "radius"]),
             "contacts": ("contacts.csv", ["step", "kind", "i", "j", "fn", "fd", "fc", "ft", "sliding", "cx",
                                           "cy", "nx", "ny", "ax", "ay", "bx", "by"]),
             "root": ("root.csv", ["step", "body", "ax", "ay", "bx", "by", "radius"])}
    name, header = files[which]
    path = os.path.join(snap, name)
    g = _GroupedCsv(path, header)
    try:
        for step, t, n, m, b, exact in entries:
            count = {"particles": n, "contacts": m, "root": b}[which]
            rows = g.rows(step, count)
            if rows is None:
                sys.stderr.write("[export] warning: %s ends inside the snapshot of step %d "
                                 "(a run cut off?): the series stops before it\n" % (path, step))
                return
            if which == "particles":
                a = _floats(path, rows, range(1, 9))
                yield _particles_frame(step, t, a[:, 1], a[:, 2], a[:, 3], a[:, 4], a[:, 5], a[:, 6],
                                       a[:, 7], ids=a[:, 0].astype(np.int64))
            elif which == "contacts":
                try:
                    kind = np.array([KINDS.index(r[1]) for r in rows], dtype=np.int8)
                except ValueError:
                    bad = next(r[1] for r in rows if r[1] not in KINDS)
                    raise ExportError("'%s': unknown contact kind '%s' at step %d" % (path, bad, step))
                a = _floats(path, rows, [2, 3] + list(range(4, 17)))
                yield {"step": step, "time": t, "exact": exact, "kind": kind,
                       "i": a[:, 0].astype(np.int64), "j": a[:, 1].astype(np.int64),
                       "fn": a[:, 2], "fd": a[:, 3], "fc": a[:, 4], "ft": a[:, 5],
                       "sliding": a[:, 6].astype(np.int8), "cx": a[:, 7], "cy": a[:, 8],
                       "nx": a[:, 9], "ny": a[:, 10], "ax": a[:, 11], "ay": a[:, 12],
                       "bx": a[:, 13], "by": a[:, 14]}
            else:
                a = _floats(path, rows, range(1, 7))
                yield {"step": step, "time": t, "body": a[:, 0].astype(np.int64), "ax": a[:, 1],
                       "ay": a[:, 2], "bx": a[:, 3], "by": a[:, 4], "radius": a[:, 5]}
    finally:
        g.close()


# ---------------------------------------------------------------- bag

def _open_bag(path):
    import rosbag
    try:
        return rosbag.Bag(path)
    except rosbag.ROSBagUnindexedException:
        raise ExportError("cannot read bag '%s': it has no index (a recorder's .active file or a "
                          "bag cut off while written: `rosbag reindex %s` may recover it)" % (path, path))
    except (rosbag.ROSBagException, OSError) as e:
        raise ExportError("cannot read bag '%s': %s" % (path, e or type(e).__name__))
    except Exception as e:  # rosbag's parser on a file that is no bag: UnicodeDecodeError, struct.error ...
        raise ExportError("cannot read bag '%s': not a ROS bag (%s: %s)" % (path, type(e).__name__, e))


def _find_topic(topics, name):
    hits = sorted(t for t in topics if t == "/" + name or t.endswith("/" + name))
    return hits[0] if hits else None


def _stamp(m):
    return m.header.stamp.to_sec()


def _bag_messages(bag, path, topic):
    """(step, message) in the bag's order, each step once (the first message of it)."""
    last = None
    try:
        for _, m, _ in bag.read_messages(topics=[topic]):
            if last is not None and m.step <= last:
                continue  # the final snapshot repeats the last recorded step
            last = m.step
            yield m
    except ExportError:
        raise
    except Exception as e:
        raise ExportError("bag '%s' is corrupt (reading %s): %s" % (path, topic, e or type(e).__name__))


def _bag_particles(bag, path, topic):
    for m in _bag_messages(bag, path, topic):
        n = len(m.x)
        if any(len(v) != n for v in (m.y, m.theta, m.vx, m.vy, m.omega, m.radius)):
            raise ExportError("bag '%s': %s at step %d has arrays of different lengths" % (path, topic, m.step))
        yield _particles_frame(m.step, _stamp(m), m.x, m.y, m.theta, m.vx, m.vy, m.omega, m.radius)


def _bag_contacts(bag, path, topic, centres):
    """Contacts frames; `centres(step)` gives the particles' (x, y) of a step for bags
    recorded before the branch lines were in the message (None if not there)."""
    for m in _bag_messages(bag, path, topic):
        n = len(m.i)
        full = hasattr(m, "kind") and hasattr(m, "branch_ax")
        f = {"step": m.step, "time": _stamp(m), "exact": int(bool(getattr(m, "exact", False))),
             "i": np.asarray(m.i, np.int64), "j": np.asarray(m.j, np.int64),
             "fn": np.asarray(m.normal_force, float), "ft": np.asarray(m.tangential_force, float),
             "cx": np.asarray(m.point_x, float), "cy": np.asarray(m.point_y, float)}
        if full:
            kind = np.frombuffer(m.kind, dtype=np.uint8).astype(np.int8) if isinstance(m.kind, bytes) \
                else np.asarray(m.kind, np.int8)
            f.update(kind=kind, fd=np.asarray(m.damping_force, float), fc=np.asarray(m.cohesive_force, float),
                     sliding=np.asarray([1 if s else 0 for s in m.sliding], np.int8),
                     nx=np.asarray(m.normal_x, float), ny=np.asarray(m.normal_y, float),
                     ax=np.asarray(m.branch_ax, float), ay=np.asarray(m.branch_ay, float),
                     bx=np.asarray(m.branch_bx, float), by=np.asarray(m.branch_by, float))
        else:  # an old bag: pairs only, the elastic force and the tangential spring
            xy = centres(m.step)
            if xy is None:
                sys.stderr.write("[export] warning: bag '%s': contacts of step %d without particles of "
                                 "that step (an old bag, no branch lines in it): skipped\n" % (path, m.step))
                continue
            x, y = xy
            if n and (f["i"].max() >= len(x) or f["j"].max() >= len(x) or min(f["i"].min(), f["j"].min()) < 0):
                raise ExportError("bag '%s': contacts of step %d name particles the step does not have"
                                  % (path, m.step))
            ax, ay, bx, by = x[f["i"]], y[f["i"]], x[f["j"]], y[f["j"]]
            d = np.hypot(ax - bx, ay - by)
            d[d == 0] = 1.0
            f.update(kind=np.zeros(n, np.int8), fd=np.zeros(n), fc=np.zeros(n), sliding=np.zeros(n, np.int8),
                     nx=(ax - bx) / d, ny=(ay - by) / d, ax=ax, ay=ay, bx=bx, by=by)
        for k in ("kind", "fd", "fc", "sliding", "nx", "ny", "ax", "ay", "bx", "by", "j", "fn", "ft", "cx", "cy"):
            if len(f[k]) != n:
                raise ExportError("bag '%s': %s at step %d has arrays of different lengths"
                                  % (path, topic, m.step))
        yield f


def _bag_root(bag, path, topic):
    for m in _bag_messages(bag, path, topic):
        if len(m.joint_x) != len(m.joint_y) or len(m.joint_x) < 2:
            raise ExportError("bag '%s': %s at step %d has %d/%d joint points"
                              % (path, topic, m.step, len(m.joint_x), len(m.joint_y)))
        jx, jy = np.asarray(m.joint_x, float), np.asarray(m.joint_y, float)
        # body 0: the seed (a disk at the first joint); body k: joint k-1 to joint k.
        ax = np.concatenate([[jx[0]], jx[:-1]])
        ay = np.concatenate([[jy[0]], jy[:-1]])
        bx = np.concatenate([[jx[0]], jx[1:]])
        by = np.concatenate([[jy[0]], jy[1:]])
        nb = len(ax)
        yield {"step": m.step, "time": _stamp(m), "body": np.arange(nb, dtype=np.int64),
               "ax": ax, "ay": ay, "bx": bx, "by": by, "radius": np.full(nb, float(m.radius))}


# ---------------------------------------------------------------- VTK

def _vtk():
    try:
        from vtkmodules.util.numpy_support import numpy_to_vtk
        from vtkmodules.vtkCommonCore import vtkPoints
        from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
        from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    except ImportError as e:
        raise ExportError("VTK's Python modules are missing (%s): run `scripts/rhizodem setup` "
                          "(Debian's python3-vtk9)" % e)
    return numpy_to_vtk, vtkPoints, vtkCellArray, vtkPolyData, vtkXMLPolyDataWriter


def _array(name, values, components=1):
    numpy_to_vtk = _vtk()[0]
    a = np.ascontiguousarray(values)
    if components > 1:
        a = a.reshape(-1, components)
    arr = numpy_to_vtk(a, deep=True)
    arr.SetName(name)
    return arr


def _cells(n, size):
    """n cells of `size` consecutive points each (0, 1, ...)."""
    numpy_to_vtk, _, vtkCellArray, _, _ = _vtk()
    from vtkmodules.util.vtkConstants import VTK_ID_TYPE
    cells = vtkCellArray()
    offsets = numpy_to_vtk(np.arange(0, n * size + 1, size, dtype=np.int64), deep=True, array_type=VTK_ID_TYPE)
    conn = numpy_to_vtk(np.arange(n * size, dtype=np.int64), deep=True, array_type=VTK_ID_TYPE)
    cells.SetData(offsets, conn)
    return cells


def _poly(points_xy, line_pairs=False, verts=False):
    """Points at z = 0; one vertex per point, or one line per two consecutive points."""
    numpy_to_vtk, vtkPoints, _, vtkPolyData, _ = _vtk()
    n = len(points_xy)
    pts3 = np.zeros((n, 3))
    if n:
        pts3[:, :2] = points_xy
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    pts.SetData(numpy_to_vtk(pts3, deep=True))
    poly = vtkPolyData()
    poly.SetPoints(pts)
    if verts:
        poly.SetVerts(_cells(n, 1))
    if line_pairs:
        poly.SetLines(_cells(n // 2, 2))
    return poly


def _field(poly, frame, extra=()):
    fd = poly.GetFieldData()
    fd.AddArray(_array("TimeValue", np.array([frame["time"]])))
    fd.AddArray(_array("step", np.array([frame["step"]], np.int64)))
    for k in extra:
        fd.AddArray(_array(k, np.array([frame[k]], np.int32)))


def particles_poly(f):
    poly = _poly(np.column_stack([f["x"], f["y"]]), verts=True)
    pd = poly.GetPointData()
    n = len(f["x"])
    pd.AddArray(_array("radius", f["radius"]))
    pd.AddArray(_array("diameter", 2 * f["radius"]))
    pd.AddArray(_array("velocity", np.column_stack([f["vx"], f["vy"], np.zeros(n)]), 3))
    pd.AddArray(_array("omega", f["omega"]))
    pd.AddArray(_array("theta", f["theta"]))
    pd.AddArray(_array("id", f["id"]))
    pd.SetActiveScalars("radius")
    _field(poly, f)
    return poly


def contacts_poly(f):
    n = len(f["i"])
    pts = np.empty((2 * n, 2))
    pts[0::2, 0], pts[0::2, 1] = f["ax"], f["ay"]
    pts[1::2, 0], pts[1::2, 1] = f["bx"], f["by"]
    poly = _poly(pts, line_pairs=True)
    cd = poly.GetCellData()
    total = f["fn"] + f["fd"] + f["fc"]
    nrm = np.column_stack([f["nx"], f["ny"], np.zeros(n)])
    tan = np.column_stack([-f["ny"], f["nx"], np.zeros(n)])
    force = total[:, None] * nrm + f["ft"][:, None] * tan
    cd.AddArray(_array("kind", f["kind"].astype(np.int32)))
    cd.AddArray(_array("i", f["i"]))
    cd.AddArray(_array("j", f["j"]))
    cd.AddArray(_array("normal_elastic", f["fn"]))
    cd.AddArray(_array("normal_damping", f["fd"]))
    cd.AddArray(_array("cohesive", f["fc"]))
    cd.AddArray(_array("normal_total", total))
    cd.AddArray(_array("tangential", f["ft"]))
    cd.AddArray(_array("sliding", f["sliding"].astype(np.int32)))
    cd.AddArray(_array("normal", nrm, 3))
    cd.AddArray(_array("force", force, 3))
    cd.AddArray(_array("contact_point", np.column_stack([f["cx"], f["cy"], np.zeros(n)]), 3))
    cd.SetActiveScalars("normal_total")
    _field(poly, f, extra=("exact",))
    return poly


def root_poly(f):
    nb = len(f["body"])
    pts = np.empty((2 * nb, 2))
    pts[0::2, 0], pts[0::2, 1] = f["ax"], f["ay"]
    pts[1::2, 0], pts[1::2, 1] = f["bx"], f["by"]
    poly = _poly(pts, line_pairs=True)
    poly.GetPointData().AddArray(_array("radius", np.repeat(f["radius"], 2)))
    poly.GetPointData().SetActiveScalars("radius")
    cd = poly.GetCellData()
    cd.AddArray(_array("body", f["body"]))
    cd.AddArray(_array("radius", f["radius"]))
    mer = np.zeros(nb, np.int32)
    if nb:
        mer[-1] = 1
    cd.AddArray(_array("meristem", mer))
    _field(poly, f)
    return poly


def write_vtp(poly, path):
    writer = _vtk()[4]()
    writer.SetFileName(path)
    writer.SetInputData(poly)
    writer.SetDataModeToBinary()
    if writer.Write() != 1:
        raise ExportError("cannot write '%s'" % path)


def write_pvd(path, entries):
    """entries: (time, file name) in order."""
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for t, name in entries:
        lines.append('    <DataSet timestep="%s" group="" part="0" file="%s"/>' % (repr(float(t)), name))
    lines += ["  </Collection>", "</VTKFile>", ""]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, path)


# ---------------------------------------------------------------- driver

class Progress:
    def __init__(self, quiet):
        self.quiet = quiet
        self.tty = sys.stderr.isatty()
        self.last = 0.0
        self.open = False

    def __call__(self, text, force=False):
        if self.quiet:
            return
        now = time.monotonic()
        if not force and now - self.last < (0.25 if self.tty else 5.0):
            return
        self.last = now
        sys.stderr.write(("\r\033[K" if self.tty else "") + "[export] " + text + ("" if self.tty else "\n"))
        sys.stderr.flush()
        self.open = self.tty

    def done(self):
        if self.open:
            sys.stderr.write("\n")
            self.open = False


def _clear_old(out):
    pat = re.compile(r"^(particles|contacts|root)(_\d{6}\.vtp|\.pvd)$")
    for name in os.listdir(out):
        if pat.match(name):
            os.remove(os.path.join(out, name))


def export(src, out, every=1, quiet=True):
    """Writes the three series of SRC into OUT; returns {series: [(step, time, file)]}."""
    if every < 1:
        raise ValueError("every must be >= 1")
    if not os.path.exists(src):
        raise ExportError("no such bag or run directory: '%s'" % src)
    progress = Progress(quiet)
    bag = None
    if os.path.isdir(src):
        entries, snap = run_dir_frames(src)
        totals = {w: len(entries) for w in SERIES}
        gens = {w: _run_dir_series(entries, snap, w) for w in SERIES}
    else:
        bag = _open_bag(src)
        try:
            info = bag.get_type_and_topic_info().topics
        except Exception as e:
            bag.close()
            raise ExportError("cannot read bag '%s': %s" % (src, e))
        topics = {w: _find_topic(info, t) for w, t in
                  (("particles", "particles"), ("contacts", "contacts"), ("root", "root_state"))}
        if not any(topics.values()):
            bag.close()
            raise ExportError("bag '%s' has none of the topics particles, contacts, root_state "
                              "(it holds: %s)" % (src, ", ".join(sorted(info)) or "nothing"))
        totals = {w: info[t].message_count if t else 0 for w, t in topics.items()}
        centres = lambda step: None
        if topics["contacts"]:
            try:
                first = next(bag.read_messages(topics=[topics["contacts"]]), None)
            except Exception as e:
                bag.close()
                raise ExportError("bag '%s' is corrupt (reading %s): %s" % (src, topics["contacts"], e))
            if first is not None and not hasattr(first.message, "branch_ax") and topics["particles"]:
                # An old bag: the pairs' lines join the particles' centres of the same step.
                known = {fr["step"]: (fr["x"], fr["y"]) for fr in _bag_particles(bag, src, topics["particles"])}
                centres = known.get
        gens = {"particles": _bag_particles(bag, src, topics["particles"]) if topics["particles"] else iter(()),
                "contacts": _bag_contacts(bag, src, topics["contacts"], centres) if topics["contacts"] else iter(()),
                "root": _bag_root(bag, src, topics["root"]) if topics["root"] else iter(())}
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        if bag is not None:
            bag.close()
        raise ExportError("-o %s: cannot make the output folder (%s); nothing was written" % (out, e.strerror))
    _clear_old(out)
    build = {"particles": particles_poly, "contacts": contacts_poly, "root": root_poly}
    written = {}
    try:
        for w in SERIES:
            written[w] = []
            for k, frame in enumerate(gens[w]):
                if k % every:
                    continue
                name = "%s_%06d.vtp" % (w, len(written[w]))
                if written[w] and frame["time"] <= written[w][-1][1]:
                    raise ExportError("'%s': %s frame of step %d has time %r, not after %r"
                                      % (src, w, frame["step"], frame["time"], written[w][-1][1]))
                write_vtp(build[w](frame), os.path.join(out, name))
                written[w].append((frame["step"], frame["time"], name))
                progress("%s: frame %d of %d (step %d)" % (w, k + 1, totals[w], frame["step"]))
            if written[w]:
                write_pvd(os.path.join(out, w + ".pvd"), [(t, n) for _, t, n in written[w]])
    finally:
        if bag is not None:
            bag.close()
        progress.done()
    if not any(written.values()):
        raise ExportError("'%s' holds no frame to export" % src)
    return written


def main(argv=None):
    ap = argparse.ArgumentParser(prog="rhizodem export", description=__doc__.split("\n\n")[0])
    ap.add_argument("src", metavar="SRC", help="an experiment bag or a run directory with snapshots/")
    ap.add_argument("-o", "--out", metavar="DIR", required=True, help="output folder")
    ap.add_argument("--every", metavar="K", type=int, default=1, help="keep every K-th frame (default 1)")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    a = ap.parse_args(argv)
    if a.every < 1:
        ap.error("--every must be >= 1, got %d" % a.every)
    t0 = time.monotonic()
    try:
        written = export(a.src, a.out, a.every, a.quiet)
    except ExportError as e:
        print("export: error: %s" % e, file=sys.stderr)
        return 1
    parts = ["%d %s" % (len(v), k) for k, v in written.items()]
    print("export: %s frames of %s in %s/ (%.1f s): %s" % (
        ", ".join(parts), a.src, a.out.rstrip("/"), time.monotonic() - t0,
        ", ".join(k + ".pvd" for k, v in written.items() if v)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
