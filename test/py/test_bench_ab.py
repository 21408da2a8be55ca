"""rhizodem_cli bench-ab: beds stepped in turn in one process, one JSON line per
bed (the bed renumbered in strips when its name ends in :strips) with the touching
pairs and list entries of its last step, and clear errors for bad input."""
import json
import os
import subprocess
import unittest

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")
SAMPLE = os.path.join(REPO, "config/samples/reference.sample")


def run(*args):
    return subprocess.run([CLI, "bench-ab", *args], capture_output=True, text=True, timeout=300)


class BenchAb(unittest.TestCase):
    def test_one_line_per_bed(self):
        r = run("--samples", f"{SAMPLE},{SAMPLE}:strips", "--chunk", "5", "--rounds", "3")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = [json.loads(l) for l in r.stdout.splitlines()]
        self.assertEqual([l["sample"] for l in lines], [SAMPLE, SAMPLE + ":strips"])
        for l in lines:
            self.assertEqual((l["rounds"], l["steps_per_round"]), (3, 5))
            self.assertGreater(l["n"], 100)
            self.assertTrue(0 < l["min"] <= l["median_ns_per_particle_step"])
            # The settled reference bed's work at the last step: every disk touches
            # about 3 others (Z = 2 contacts / n), and every contact is a listed entry.
            self.assertTrue(1.0 < 2 * l["contacts"] / l["n"] < 5.0, l)
            self.assertGreaterEqual(l["active_entries"], l["contacts"])
        # Renumbering keeps the contacts (up to a pair at the edge of touching, where the
        # other order of the sums may tip it).
        self.assertLessEqual(abs(lines[0]["contacts"] - lines[1]["contacts"]), 2)

    def test_work_sets_the_steps_per_round_by_size(self):
        r = run("--samples", SAMPLE, "--work", "3000", "--rounds", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        line = json.loads(r.stdout.splitlines()[0])
        self.assertEqual(line["steps_per_round"], max(1, round(3000 / line["n"])))

    def test_bad_input_is_named(self):
        cases = [
            (("--samples", SAMPLE, "--rounds", "0"), "--rounds"),
            (("--samples", SAMPLE, "--chunk", "2.5"), "2.5"),
            (("--samples", SAMPLE, "--dt", "-1"), "--dt -1"),
            (("--samples", SAMPLE, "--work", "0"), "--work 0"),
            (("--samples", SAMPLE, "--work", "100", "--chunk", "4"), "give one"),
            (("--samples", "/no/such.sample"), "/no/such.sample"),
            ((), "--samples"),
        ]
        for args, named in cases:
            with self.subTest(args=args):
                r = run(*args)
                self.assertNotEqual(r.returncode, 0)
                self.assertIn(named, r.stderr)

if __name__ == "__main__":
    unittest.main()
