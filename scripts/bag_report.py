#!/usr/bin/python3
"""Summary of a rhizodem experiment bag (written by the recorder node).

usage: bag_report.py BAG [--csv DIR]

Prints how the run ended, its summary (the batch run's summary.yaml fields),
what the bag holds per topic and whether that is everything soil_sim
published. --csv DIR also writes DIR/cap_force.csv (the cap-force series:
step, time [s], force_mg, axial [N], fx, fy, contacts, tip_x, tip_y, depth,
elements; 17 significant digits) for offline analysis.

Exit status: 0 for a complete run, 1 for a bag that cannot be read (e.g. an
unindexed BAG.active: run `rosbag reindex` on it first), 2 for a readable bag
of a run that did not end normally (interrupted, failed, or messages missing).
"""
import argparse
import csv
import os
import sys

import rosbag

COUNTED = [("cap_force", "cap_force_count"), ("root_state", "root_state_count"),
           ("particles", "particles_count"), ("contacts", "contacts_count"),
           ("diagnostics", "diagnostics_count")]


def fail(msg, code=1):
    print("bag_report: error: " + msg, file=sys.stderr)
    sys.exit(code)


def open_bag(path):
    if not os.path.exists(path):
        hint = " (a crashed recorder leaves %s.active: `rosbag reindex` it)" % path \
            if os.path.exists(path + ".active") else ""
        fail("no bag at '%s'%s" % (path, hint))
    try:
        return rosbag.Bag(path)
    except (rosbag.ROSBagException, rosbag.ROSBagUnindexedException, OSError) as e:
        fail("cannot read '%s': %s (if it is a recorder's .active file, run "
             "`rosbag reindex %s` first)" % (path, e, path))


def find_topic(topics, name):
    hits = [t for t in topics if t == "/" + name or t.endswith("/" + name)]
    return hits[0] if hits else None


def summary_value(summary, key):
    for line in summary.splitlines():
        if line.startswith(key + ":"):
            return float(line.split(":", 1)[1].split("#")[0])
    return None


def write_csv(bag, topic, mg, out_dir):
    path = os.path.join(out_dir, "cap_force.csv")
    try:
        os.makedirs(out_dir, exist_ok=True)
        f = open(path, "w", newline="")
    except OSError as e:
        fail("--csv %s: cannot write %s (%s)" % (out_dir, path, e.strerror))
    g = lambda x: format(x, ".17g")
    with f:
        w = csv.writer(f)
        w.writerow(["step", "time", "force_mg", "axial", "fx", "fy", "contacts", "tip_x",
                    "tip_y", "depth", "elements"])
        for _, m, _ in bag.read_messages(topics=[topic]):
            w.writerow([m.step, g(m.header.stamp.to_sec()), g(m.axial / mg) if mg else "",
                        g(m.axial), g(m.force_x), g(m.force_y), m.contacts, g(m.tip_x),
                        g(m.tip_y), g(m.depth), m.elements])
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("bag")
    ap.add_argument("--csv", metavar="DIR", help="also write DIR/cap_force.csv")
    a = ap.parse_args()
    bag = open_bag(a.bag)
    with bag:
        info = bag.get_type_and_topic_info().topics
        counts = {t: info[t].message_count for t in info}
        end_topic = find_topic(counts, "run_end")
        end = next((m for _, m, _ in bag.read_messages(topics=[end_topic])), None) \
            if end_topic else None
        print("bag: %s (%.1f MB)" % (os.path.abspath(a.bag), os.path.getsize(a.bag) / 1e6))
        status = 0
        if end is None:
            print("run: no run_end message: the recorder stopped before the run ended "
                  "(SIGINT or shutdown); the bag holds what was recorded until then")
            status = 2
        else:
            print("run: %s (%s) at step %d" % (end.status, end.reason, end.step))
            if end.status != "done":
                status = 2
            if end.summary:
                print(end.summary.rstrip())
        print("topics:")
        for name, field in COUNTED:
            t = find_topic(counts, name)
            n = counts.get(t, 0) if t else 0
            want = getattr(end, field) if end is not None else None
            note = "" if want is None else (" of %d" % want if n != want else " (all)")
            if want is not None and n != want:
                status = 2
            print("  %-14s %8d%s" % (name, n, note))
        if a.csv:
            cap = find_topic(counts, "cap_force")
            if cap is None:
                fail("the bag has no cap_force topic", 1)
            mg = summary_value(end.summary, "mg") if end is not None else None
            print("wrote " + write_csv(bag, cap, mg, a.csv))
    sys.exit(status)


if __name__ == "__main__":
    main()
