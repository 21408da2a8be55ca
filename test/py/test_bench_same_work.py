"""The bench's same-work check (bench/same_work.py) on synthetic data: matching
runs pass, runs that did different work fail naming the quantity, the case, N,
both values and the tolerance. No LAMMPS and no build needed."""
import copy
import io
import unittest

import bench_modules

same_work = bench_modules.load("same_work")

# The 'Same work?' table of docs/PERFORMANCE.md (N = 6000; three reps each).
MATCHING = {
    "6000": {
        "static": {"z_end_rhizodem": [3.445] * 3, "z_end_lammps": [3.471] * 3,
                   "builds_rhizodem": [0] * 3, "builds_lammps": [0] * 3,
                   "ke_end_lammps_per_particle": [4.16e-08] * 3, "ke_scale": 6.19e-04},
        "sediment": {"z_end_rhizodem": [0.003] * 3, "z_end_lammps": [0.003] * 3,
                     "builds_rhizodem": [3] * 3, "builds_lammps": [3] * 3,
                     "ke_end_rhizodem_per_particle": [1.37e-04] * 3,
                     "ke_end_lammps_per_particle": [1.37e-04] * 3, "ke_scale": 1.40e-04},
    }
}


def with_change(case, key, values):
    data = copy.deepcopy(MATCHING)
    data["6000"][case][key] = values
    return data


class SameWork(unittest.TestCase):
    def failed(self, data):
        return [r for r in same_work.check(data) if not r["ok"]]

    def test_matching_runs_pass(self):
        results = same_work.check(MATCHING)
        self.assertEqual(len(results), 6)
        self.assertEqual(self.failed(MATCHING), [])
        same_work.enforce(results, io.StringIO())

    def test_contacts_mismatch_fails(self):
        bad = self.failed(with_change("static", "z_end_lammps", [1.53] * 3))
        self.assertEqual(len(bad), 1)
        msg = same_work.message(bad[0])
        for part in ("contacts per particle Z", "case static", "N=6000", "rhizodem 3.445",
                     "LAMMPS 1.53", "tolerance 0.0689"):
            self.assertIn(part, msg)

    def test_z_just_outside_the_tolerance_fails(self):
        self.assertEqual(len(self.failed(with_change("static", "z_end_lammps", [3.52] * 3))), 1)
        self.assertEqual(self.failed(with_change("static", "z_end_lammps", [3.50] * 3)), [])

    def test_builds_mismatch_fails(self):
        bad = self.failed(with_change("static", "builds_lammps", [14] * 3))
        self.assertEqual([r["quantity"] for r in bad], ["neighbor-list builds"])
        self.assertIn("rhizodem 0, LAMMPS 14", same_work.message(bad[0]))
        self.assertEqual(self.failed(with_change("sediment", "builds_lammps", [4] * 3)), [])

    def test_kinetic_energy_mismatch_fails(self):
        bad = self.failed(with_change("sediment", "ke_end_lammps_per_particle", [0.9e-4] * 3))
        self.assertEqual(len(bad), 1)
        self.assertIn("kinetic energy", bad[0]["quantity"])
        self.assertIn("case sediment", same_work.message(bad[0]))

    def test_static_bed_moving_in_lammps_fails_without_rhizodem_ke(self):
        bad = self.failed(with_change("static", "ke_end_lammps_per_particle", [1e-4] * 3))
        self.assertEqual(len(bad), 1)
        self.assertIn("LAMMPS alone", bad[0]["quantity"])

    def test_missing_value_fails(self):
        bad = self.failed(with_change("static", "z_end_lammps", [None] * 3))
        self.assertEqual(len(bad), 1)
        self.assertIn("LAMMPS missing", same_work.message(bad[0]))

    def test_enforce_exits_nonzero_with_the_message(self):
        results = same_work.check(with_change("static", "builds_rhizodem", [5] * 3))
        err = io.StringIO()
        with self.assertRaises(SystemExit) as cm:
            same_work.enforce(results, err)
        self.assertEqual(cm.exception.code, 1)
        self.assertIn("same work FAILED: neighbor-list builds, case static, N=6000", err.getvalue())


if __name__ == "__main__":
    unittest.main()
