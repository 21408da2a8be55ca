"""The N=96000 bench bed's start (bench/beds.py tile_source, write_tiles): which sizes
start from 2 x 2 copies of a smaller settled bed, and that the copies hold 4x its disks in a
box twice as wide, each copy shifted by exactly the box width or the bed's height, with no
two disks overlapping more than they did in the bed. No build or LAMMPS needed."""
import itertools
import math
import os
import tempfile
import unittest

import bench_modules

beds = bench_modules.load("run_bench").bedlib  # bench/beds.py, as run_bench loaded it


def read(path):
    return [tuple(float(v) for v in l.split()) for l in open(path) if l.strip()]


def worst_overlap(pts, width):
    """Largest overlap of two disks or a disk and a wall (floor, sides), in m."""
    worst = 0.0
    for x, y, _, r in pts:
        worst = max(worst, r - y, r - x, x + r - width)
    for (xa, ya, _, ra), (xb, yb, _, rb) in itertools.combinations(pts, 2):
        worst = max(worst, ra + rb - math.hypot(xa - xb, ya - yb))
    return worst


class BenchTilesTest(unittest.TestCase):
    def test_which_sizes_start_from_copies(self):
        self.assertEqual(beds.tile_source(96000), 24000)
        self.assertEqual(beds.tile_source(384000), 96000)
        for n in (1500, 6000, 24000, 10000, 96002):
            self.assertIsNone(beds.tile_source(n), n)

    def test_copies_of_a_small_bed(self):
        # A 3-row bed of 12 disks in a box 0.03 m wide, touching each other slightly and the
        # walls (as a settled bed does).
        rng = [(0.0021 + 0.005 * (k % 6) + 0.0025 * (k // 6 % 2), 0.0019 + 0.0043 * (k // 6),
                0.1 * k, 0.002 + 0.0001 * (k % 3)) for k in range(12)]
        width = 0.0325
        with tempfile.TemporaryDirectory() as tmp:
            bed = os.path.join(tmp, "bed.txt")
            with open(bed, "w") as f:
                for p in rng:
                    f.write("%r %r %r %r\n" % p)
            out = os.path.join(tmp, "tiles.txt")
            w2 = beds.write_tiles(bed, width, out)
            tiles = read(out)
        self.assertEqual(w2, 2 * width)
        self.assertEqual(len(tiles), 4 * len(rng))
        top = max(y + r for _, y, _, r in rng) + 0.05 * min(r for *_, r in rng)
        for c, (dy, dx) in enumerate(itertools.product((0.0, top), (0.0, width))):
            part = tiles[c * len(rng):(c + 1) * len(rng)]
            for (x, y, th, r), (x0, y0, th0, r0) in zip(part, rng):
                self.assertEqual((x, y, th, r), (x0 + dx, y0 + dy, th0, r0))
        self.assertLessEqual(worst_overlap(tiles, w2), worst_overlap(rng, width) + 1e-15)


if __name__ == "__main__":
    unittest.main()
