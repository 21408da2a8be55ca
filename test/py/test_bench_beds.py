"""The bench's measure of a settled bed (bench/beds.py bed_structure) on beds small
enough to count by hand, and the report's table of it (bench/report.py structure_table),
which says why a larger bed has more work per disk only when its numbers show it.
No build or LAMMPS needed."""
import unittest

import bench_modules

run_bench = bench_modules.load("run_bench")
bedlib = run_bench.bedlib  # bench/beds.py, as run_bench loaded it
report = run_bench.report_md  # bench/report.py, as run_bench loaded it

R = 1.0e-3


def column(n, overlap, x=0.01):
    """n disks of radius R stacked on the floor, each pair of neighbours overlapping by
    `overlap` × 2R (the lowest one just touching the floor: y = R − 1e-9)."""
    step = 2 * R * (1.0 - overlap)
    return [(x, R - 1e-9 + k * step, R) for k in range(n)]


class BedStructure(unittest.TestCase):
    def test_a_column_counts_its_pairs_walls_and_overlap(self):
        pts = column(8, 0.01)
        s = bedlib.bed_structure(pts, 0.02)
        self.assertEqual(s["pairs"], 7)
        self.assertEqual(s["walls"], 1)  # the floor; the side walls are 9 R away
        self.assertAlmostEqual(s["z"], 2 * 7 / 8)
        self.assertAlmostEqual(s["mean_overlap"], 0.01, places=12)
        self.assertAlmostEqual(s["height_m"], pts[-1][1] + R)
        # The bottom quarter of the height holds the lowest two disks (1 and 2 neighbours),
        # the top quarter the highest two (2 and 1).
        self.assertAlmostEqual(s["z_top_quarter"], (2 + 1) / 2)
        self.assertAlmostEqual(s["z_bottom_quarter"], (1 + 2) / 2)

    def test_disks_that_only_nearly_touch_are_not_contacts(self):
        pts = column(4, -1e-6)  # gaps of 2e-9 m
        s = bedlib.bed_structure(pts, 0.02)
        self.assertEqual((s["pairs"], s["z"], s["mean_overlap"]), (0, 0.0, 0.0))

    def test_side_walls_count(self):
        s = bedlib.bed_structure([(R / 2, 0.5, R), (0.02 - R / 2, 0.5, R)], 0.02)
        self.assertEqual(s["walls"], 2)


def beds(small, large):
    return {"1500": {"structure": bedlib.bed_structure(small, 0.02)},
            "96000": {"structure": bedlib.bed_structure(large, 0.04)}}


class StructureTable(unittest.TestCase):
    def test_a_deeper_more_compressed_bed_is_explained(self):
        # Two columns apart (Z = 2·7/8) against a deeper bed: two columns pressed side by
        # side at the bottom, one column on top of them, squeezed less.
        small = column(8, 0.01) + column(8, 0.01, x=0.015)
        bottom = column(6, 0.03) + column(6, 0.03, x=0.01 + 1.9 * R)
        large = bottom + [(0.01, y + 6 * 2 * R * 0.97, R) for _, y, _ in column(14, 0.005)]
        text = report.structure_table(beds(small, large))
        self.assertIn("| 1500 |", text)
        self.assertIn("| 96000 |", text)
        self.assertIn("Z grows from", text)
        self.assertIn("the weight above presses it", text)

    def test_no_explanation_when_the_numbers_do_not_show_it(self):
        small = column(8, 0.05)
        large = column(32, 0.001)  # deeper but less compressed
        text = report.structure_table(beds(small, large))
        self.assertIn("Z grows from", text)
        self.assertNotIn("the weight above", text)

    def test_results_without_the_measure_have_no_table(self):
        self.assertIsNone(report.structure_table({"1500": {"n": 1500}}))


if __name__ == "__main__":
    unittest.main()
