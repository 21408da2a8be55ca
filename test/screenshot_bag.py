#!/usr/bin/python3
"""Writes a small synthetic bag of the node graph's topics, for developing the
rviz side without a simulation run: disks on a jittered triangular lattice in
the 0.124 m box, contacts between lattice neighbours with lithostatic normal
forces (random factors, larger for steep contacts and around the root tip), a bent root that
grows down from the surface and the soil force on its cap.

Topics /particles, /contacts, /root_state, /cap_force (bag time = header
stamp = sim time, so `rosbag play --clock` works). Needs the generated
rhizodem messages: source .ws/devel/setup.bash first.

usage: test/screenshot_bag.py OUT.bag [--frames N] [--seed S]
"""
import argparse
import math
import random

import rosbag
import rospy

from rhizodem.msg import ContactForces, ParticleStates, RootCapForce, RootState

BOX_WIDTH = 0.124      # m
SURFACE = 0.118        # m
SPACING = 3.1e-3       # lattice spacing [m]
R_MIN, R_MAX = 1.2e-3, 1.55e-3
ROOT_RADIUS = 5e-4     # m
ELEMENT = 2e-3         # root element length [m]
DT_FRAME = 0.1         # sim time between frames [s]
WEIGHT = 2600 * 9.81 * 0.8 * SPACING  # lithostatic force per metre of depth [N/m]


def lattice(rng):
    """Centres and radii of the disks, rows from the floor up to the surface."""
    disks = []
    row, y = 0, R_MAX
    while y + R_MAX <= SURFACE:
        x = R_MAX + (SPACING / 2 if row % 2 else 0)
        while x + R_MAX <= BOX_WIDTH:
            jx, jy = (rng.uniform(-1, 1) * 1.5e-4 for _ in range(2))
            disks.append((x + jx, y + jy, rng.uniform(R_MIN, R_MAX), row))
            x += SPACING
        row += 1
        y += SPACING * math.sqrt(3) / 2
    return disks


def root_shape(depth):
    """Joints from the seed at the surface down to `depth`, bending sideways."""
    n = max(1, int(math.ceil(depth / ELEMENT)))
    pts = []
    for k in range(n + 1):
        d = depth * k / n
        pts.append((0.062 + 0.008 * math.sin(d / 0.018), SURFACE - d))
    return pts


def distance_to_polyline(x, y, pts):
    best = float("inf")
    for (ax, ay), (bx, by) in zip(pts, pts[1:]):
        dx, dy = bx - ax, by - ay
        t = max(0.0, min(1.0, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy)))
        best = min(best, math.hypot(x - ax - t * dx, y - ay - t * dy))
    return best


def frame(disks, factors, depth, stamp, step, rng):
    pts = root_shape(depth)
    tip = pts[-1]
    # Disks the root has taken the place of are left out.
    kept = [d for d in disks if distance_to_polyline(d[0], d[1], pts) > d[2] + ROOT_RADIUS]
    index = {(d[0], d[1]): k for k, d in enumerate(kept)}

    p = ParticleStates()
    p.header.stamp, p.header.frame_id, p.step = stamp, "map", step
    for x, y, r, _ in kept:
        p.x.append(x)
        p.y.append(y)
        p.theta.append(0.0)
        p.vx.append(0.0)
        p.vy.append(0.0)
        p.omega.append(0.0)
        p.radius.append(r)

    c = ContactForces()
    c.header.stamp, c.header.frame_id, c.step = stamp, "map", step
    for (a, b), f in factors.items():
        da, db = disks[a], disks[b]
        if (da[0], da[1]) not in index or (db[0], db[1]) not in index:
            continue
        mx, my = (da[0] + db[0]) / 2, (da[1] + db[1]) / 2
        near_tip = 1 + 6 * math.exp(-math.hypot(mx - tip[0], my - tip[1]) / 6e-3)
        fn = WEIGHT * (SURFACE - my + SPACING) * f * near_tip
        i, j = sorted((index[(da[0], da[1])], index[(db[0], db[1])]))
        c.i.append(i)
        c.j.append(j)
        c.normal_force.append(fn)
        c.tangential_force.append(0.3 * fn * rng.uniform(-1, 1))
        c.point_x.append(mx)
        c.point_y.append(my)

    r = RootState()
    r.header.stamp, r.header.frame_id, r.step = stamp, "map", step
    r.elements = len(pts) - 1
    r.radius = ROOT_RADIUS
    r.joint_x = [q[0] for q in pts]
    r.joint_y = [q[1] for q in pts]
    r.angle = [math.atan2(b[1] - a[1], b[0] - a[0]) for a, b in zip(pts, pts[1:])]

    axis = r.angle[-1]
    magnitude = 4.0 + 8.0 * depth / 0.03 + rng.uniform(-1, 1)
    lateral = 0.35 * math.sin(step * 0.7)
    cap = RootCapForce()
    cap.header.stamp, cap.header.frame_id, cap.step = stamp, "map", step
    cap.force_x = -magnitude * math.cos(axis + lateral)
    cap.force_y = -magnitude * math.sin(axis + lateral)
    cap.axial = magnitude * math.cos(lateral)
    cap.contacts = 3
    cap.tip_x, cap.tip_y = tip
    cap.depth = depth
    cap.elements = r.elements
    return p, c, r, cap


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", help="bag file to write")
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    if a.frames < 1:
        ap.error("--frames must be at least 1, got %d" % a.frames)
    rng = random.Random(a.seed)
    disks = lattice(rng)
    # Lattice neighbours (same row, or the row above within one spacing) touch.
    factors = {}
    for i, (xi, yi, _, ri) in enumerate(disks):
        for j in range(i + 1, len(disks)):
            xj, yj, _, rj = disks[j]
            if rj > ri + 1:
                break
            dist = math.hypot(xj - xi, yj - yi)
            if dist < 1.2 * SPACING:
                # Under gravity the strong contacts are the steep ones.
                steep = abs(yj - yi) / dist
                factors[(i, j)] = rng.lognormvariate(0, 0.6) * (0.4 + steep) ** 2
    with rosbag.Bag(a.out, "w") as bag:
        for k in range(a.frames):
            step = 1000 * (k + 1)
            stamp = rospy.Time.from_sec(DT_FRAME * (k + 1))
            depth = 0.004 + 0.026 * k / max(1, a.frames - 1)
            for topic, msg in zip(("/particles", "/contacts", "/root_state", "/cap_force"),
                                  frame(disks, factors, depth, stamp, step, rng)):
                bag.write(topic, msg, stamp)
    print("wrote %s: %d frames, %d disks" % (a.out, a.frames, len(disks)))


if __name__ == "__main__":
    main()
