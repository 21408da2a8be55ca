"""scripts/study_doc.py --keep-others: the sections of the experiments not refreshed are
kept from the existing page as they are, marked with what made them."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.environ.get("RHIZODEM_SOURCE_DIR", "../.."), "scripts"))
import study_doc  # noqa: E402

PAGE = """# The study

Made by `scripts/study_doc.py pdf=runs/pdf kb=runs/kb` on 2026-12-15 (AMD EPYC, 2 cores) from the real sweeps below; every number.

## Experiment 1: the cap-force signal and its pdf

- sweep `pdf_kb_s`: 20 runs
| a | b |

## Experiment 2: ⟨F⟩(K_b) at s = 0.86 and the penetrometer's H

Kept from the page made by `x` on 2026-12-01 (Intel, 2 cores) (not refreshed with the other sections).

- sweep `kb_s086`: 35 runs
"""


class KeepOthers(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.doc = os.path.join(self.tmp.name, "STUDY.md")
        with open(self.doc, "w") as f:
            f.write(PAGE)

    def tearDown(self):
        self.tmp.cleanup()

    def test_sections_and_provenance_are_read(self):
        made, sections = study_doc.old_sections(self.doc)
        self.assertEqual(made, "Made by `scripts/study_doc.py pdf=runs/pdf kb=runs/kb` on 2026-12-15 "
                               "(AMD EPYC, 2 cores)")
        self.assertEqual(list(sections), [study_doc.TITLES["pdf"], study_doc.TITLES["kb"]])
        self.assertIn("| a | b |", sections[study_doc.TITLES["pdf"]])

    def test_a_kept_section_names_the_page_that_made_it(self):
        made, sections = study_doc.old_sections(self.doc)
        title = study_doc.TITLES["pdf"]
        lines = study_doc.kept_section(title, sections[title], made)
        self.assertEqual(lines[0], "## " + title)
        self.assertEqual(lines[2], "Kept from the page made by `scripts/study_doc.py pdf=runs/pdf "
                                   "kb=runs/kb` on 2026-12-15 (AMD EPYC, 2 cores) (not refreshed with "
                                   "the other sections).")
        self.assertEqual(lines[4:], sections[title][1:])

    def test_an_already_kept_section_keeps_its_own_mark(self):
        made, sections = study_doc.old_sections(self.doc)
        title = study_doc.TITLES["kb"]
        lines = study_doc.kept_section(title, sections[title], made)
        self.assertEqual(sum(l.startswith("Kept from the page") for l in lines), 1)
        self.assertIn("2026-12-01 (Intel, 2 cores)", lines[2])

    def test_a_missing_page_is_a_clear_error(self):
        with self.assertRaises(SystemExit) as e:
            study_doc.old_sections(os.path.join(self.tmp.name, "none.md"))
        self.assertIn("none.md", str(e.exception))


class Unresolved(unittest.TestCase):
    """A ⟨F⟩(K_b) curve whose a′ error exceeds a′ is named, with where its rise went."""

    def curve(self, name, a, da, soft_mean):
        return {"curve": name, "points": [{"kb": 0.01, "mean_mg": soft_mean}, {"kb": 1.0, "mean_mg": 18.0}],
                "fit": {"F0": 1.0, "H": 18.0, "a_prime": a, "a_prime_err": da}}

    def test_only_the_unresolved_curve_is_named(self):
        res = {"kb": [self.curve("sample=a", 185.0, 2.9e8, 12.6), self.curve("sample=b", 15.0, 4.0, 2.0)]}
        lines = study_doc.unresolved_lines(res)
        text = "\n".join(lines)
        self.assertIn("sample=a: a′ and F0 are not resolved by these points", text)
        self.assertIn("already 70 % of the fitted H", text)
        self.assertNotIn("sample=b", text)

    def test_nothing_when_every_curve_is_resolved(self):
        self.assertEqual(study_doc.unresolved_lines({"kb": [self.curve("sample=b", 15.0, 4.0, 2.0)]}), [])



class EstimateCheck(unittest.TestCase):
    """The dry run's estimate set against the runs' CPU time, by kind and K_b and by sample."""

    def test_ratios_by_kind_and_sample(self):
        with tempfile.TemporaryDirectory() as d:
            for run_id, cpu in (("a__kb1", 300.0), ("a__pen", 100.0), ("b__kb1", 900.0)):
                os.makedirs(os.path.join(d, "runs", run_id))
                with open(os.path.join(d, "runs", run_id, "summary.yaml"), "w") as f:
                    f.write("steps: 1000\ncpu_seconds: %g\n" % cpu)
            rows = {"a__kb1": ("grow", "a", {"root.kb": "1"}, 200.0),
                    "a__pen": ("penetrometer", "a", {}, 100.0),
                    "b__kb1": ("grow", "b", {"root.kb": "1"}, 400.0),
                    "b__kb2": ("grow", "b", {"root.kb": "2"}, 400.0)}  # not run: left out
            text = "\n".join(study_doc.estimate_check(rows, d))
        self.assertIn("The estimate against the CPU time the 3 runs took", text)
        self.assertIn("0.19 core-hours estimated, 0.36 measured, 1.86 times the estimate", text)
        self.assertIn("| grow K_b = 1 N m | 2 | 0.167 | 0.333 | 2.00 |", text)
        self.assertIn("| penetrometer | 1 | 0.028 | 0.028 | 1.00 |", text)
        self.assertIn("| b | 1 | 0.111 | 0.250 | 2.25 |", text)

    def test_nothing_done_is_said(self):
        with tempfile.TemporaryDirectory() as d:
            lines = study_doc.estimate_check({"x": ("grow", "a", {}, 10.0)}, d)
        self.assertEqual(lines, ["No run of the sweep is done: nothing to compare the estimate with."])



class StopLine(unittest.TestCase):
    def test_the_rarer_stops_name_their_kb(self):
        stops = {"depth": {"0.1": 5, "penetrometer": 5}, "max_time": {"0.01": 3}}
        self.assertEqual(study_doc.stop_line(stops),
                         ["- how the done runs stopped: depth 10; max_time 3 (K_b = 0.01 N m: 3)"])
        self.assertEqual(study_doc.stop_line({}), [])


if __name__ == "__main__":
    unittest.main()
