"""The sweep's progress line: its ETA weighs each run by its expected cost, so that a
sample of many small grains (many more steps per run) is not counted like a small one."""
import os
import tempfile
import unittest

from study import plan as plan_mod
from study import progress


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


class ProgressTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = self.tmp.name
        runs = []
        # Sample "small" has 100 disks, "big" 400; runs 0-1 of small, 2-3 of big.
        for name, n in (("small", 100), ("big", 400)):
            write(os.path.join(self.out, "samples", name + ".sample"),
                  "rhizodem-sample 1\ncode_version: test\nseed: 1\nparticles: %d\n" % n)
        for i, sample in enumerate(("small", "small", "big", "big")):
            runs.append({"index": i, "run_id": "%s__x%d" % (sample, i), "kind": "grow",
                         "sample": sample, "scene": "unused.yaml", "set_arg": "",
                         "sample_file": os.path.join(self.out, "samples", sample + ".sample"),
                         "overrides": {"root.max_depth": 0.01}})
        self.plan = {"sweep": "t", "runs": runs}
        # Run 0 finished: 10 mm (+ 2 mm before the tip was below the surface) at
        # u_g = 0.001 m/s, dt = 1e-5 s: 1.2e6 steps at 1e4 steps/s, 120 s.
        self.finish(0, wall=120.0)

    def tearDown(self):
        self.tmp.cleanup()

    def finish(self, i, wall):
        rdir = plan_mod.run_dir(self.out, self.plan["runs"][i])
        write(os.path.join(rdir, "summary.yaml"),
              "steps: 1200000\nsteps_per_second: 10000\ngrowth_rate: 0.001\ndt: 1.0e-5\n"
              "depth: 0.01\nwall_seconds: %g\n" % wall)
        write(os.path.join(rdir, "status"), "done\n")

    def test_sample_particles_reads_the_header(self):
        self.assertEqual(progress.sample_particles(self.plan["runs"][2]["sample_file"]), 400)
        self.assertIsNone(progress.sample_particles(os.path.join(self.out, "missing.sample")))

    def test_costs_scale_with_the_sample_where_no_run_of_it_finished(self):
        costs, estimated = progress.run_costs(self.plan, self.out, {0, 1, 2, 3})
        self.assertTrue(estimated)
        self.assertAlmostEqual(costs[0], 120.0)  # its own wall time
        self.assertAlmostEqual(costs[1], 120.0)  # 1.2e6 steps at 1e4 steps/s
        # No run of "big" finished: 400 disks at run 0's 1.2 s per disk.
        self.assertAlmostEqual(costs[2], 480.0)
        self.assertAlmostEqual(costs[3], 480.0)

    def test_eta_is_elapsed_times_the_cost_left_over_the_cost_finished(self):
        p = progress.Progress(self.plan, self.out, [0, 1, 2, 3])
        p.t0 -= 600.0  # 10 min for run 0 (cost 120): the 1080 left take 90 min
        text, left = p.line()
        self.assertEqual(left, 3)
        self.assertIn("1/4 done, 0 failed, 3 left", text)
        eta = text.split("ETA ")[1]
        self.assertTrue(eta.startswith("1h30m") or eta.startswith("1h29m"), text)

    def test_without_any_estimate_the_eta_counts_runs(self):
        os.remove(os.path.join(plan_mod.run_dir(self.out, self.plan["runs"][0]), "summary.yaml"))
        for name in ("small", "big"):
            os.remove(os.path.join(self.out, "samples", name + ".sample"))
        costs, estimated = progress.run_costs(self.plan, self.out, {0, 1, 2, 3})
        self.assertEqual(set(costs.values()), {1.0})
        self.assertFalse(estimated)
        text, _ = progress.Progress(self.plan, self.out, [1, 2, 3], jobs=2).line()
        self.assertIn("ETA unknown (no run finished yet", text)

    def test_before_any_run_of_this_session_finished_the_eta_is_the_estimate(self):
        # Run 0 finished in an earlier session; 120 + 480 + 480 s left at 2 at a time.
        text, _ = progress.Progress(self.plan, self.out, [1, 2, 3], jobs=2).line()
        self.assertIn("1/4 done, 0 failed, 3 left, ETA ~9m00s (estimated from earlier runs' steps/s, "
                      "2 at a time", text)
        text, _ = progress.Progress(self.plan, self.out, [1, 2, 3]).line()  # jobs unknown (Slurm)
        self.assertIn("ETA unknown (no run finished yet", text)


class RatesTest(unittest.TestCase):
    """The dry run's cost is CPU time: a run slowed down by its neighbours costs no more."""

    def test_rates_are_steps_per_cpu_second(self):
        from study import estimate
        s = {"steps": 1000, "growth_rate": 0.001, "dt": 1e-5, "depth": 0.0,
             "steps_per_second": 100, "wall_seconds": 10.0, "cpu_seconds": 2.0}
        self.assertAlmostEqual(estimate.rates(s)[0], 500.0)
        self.assertEqual(estimate.run_seconds(s), 2.0)

    def test_without_cpu_time_the_wall_clock_rate_is_used(self):
        from study import estimate
        s = {"steps": 1000, "growth_rate": 0.001, "dt": 1e-5, "depth": 0.0,
             "steps_per_second": 100, "wall_seconds": 10.0}
        self.assertAlmostEqual(estimate.rates(s)[0], 100.0)
        self.assertEqual(estimate.run_seconds(s), 10.0)


class StepGroupsTest(unittest.TestCase):
    """Runs that differ in an override that sets the step are timed apart; a seed is not."""

    def run_entry(self, i, **over):
        return {"index": i, "run_id": "r%d" % i, "kind": "grow", "sample": "s", "scene": "x.yaml",
                "set_arg": "", "sample_file": "s.sample", "overrides": dict(over)}

    def test_time_safety_splits_a_group_and_seed_x_does_not(self):
        from study import estimate
        a = self.run_entry(0, **{"time.safety": 0.1, "root.seed_x": 0.3, "root.max_depth": 0.01})
        b = self.run_entry(1, **{"time.safety": 0.1, "root.seed_x": 0.5, "root.max_depth": 0.01})
        c = self.run_entry(2, **{"time.safety": 0.3, "root.seed_x": 0.3, "root.max_depth": 0.01})
        self.assertEqual(estimate.group_of(a), estimate.group_of(b))
        self.assertNotEqual(estimate.group_of(a), estimate.group_of(c))
        self.assertEqual(estimate.group_name(estimate.group_of(c)), "s/grow time.safety=0.3")

    def test_a_finished_run_times_only_its_own_step_group(self):
        from study import estimate
        with tempfile.TemporaryDirectory() as out:
            plan = {"sweep": "t", "runs": [self.run_entry(0, **{"time.safety": 0.1}),
                                           self.run_entry(1, **{"time.safety": 0.3})]}
            rdir = plan_mod.run_dir(out, plan["runs"][0])
            write(os.path.join(rdir, "summary.yaml"),
                  "steps: 1200000\ngrowth_rate: 0.001\ndt: 1.0e-5\ndepth: 0.01\ncpu_seconds: 120\n")
            write(os.path.join(rdir, "status"), "done\n")
            m = estimate.measure(plan, out, timing=False)
            self.assertAlmostEqual(m[estimate.group_of(plan["runs"][0])][0].sps, 1e4)
            self.assertIsNone(m[estimate.group_of(plan["runs"][1])][0])


class CostModelTest(unittest.TestCase):
    """Two timing runs, 0.5 and 5 mm deep, give a per-step cost and a grown length linear in the
    length grown: a run whose cost follows that line is predicted exactly, and one timing run
    alone predicts a constant rate."""

    ug, dt = 1e-3, 1e-5  # one step grows 10 nm

    def summary(self, depth, grown, base, c1):
        steps = grown / (self.ug * self.dt)
        cpu = steps * (base + 0.5 * c1 * grown)
        return {"steps": steps, "growth_rate": self.ug, "dt": self.dt, "depth": depth, "cpu_seconds": cpu}

    def test_two_timing_runs_extrapolate_cost_and_bending(self):
        from study import estimate
        base, c1, d0, beta = 2e-5, 4e-3, 5e-4, 1.5  # c1: 4 us more per step per mm grown
        short = self.summary(5e-4, d0 + beta * 5e-4, base, c1)
        long = self.summary(5e-3, d0 + beta * 5e-3, base, c1)
        m = estimate.CostModel.from_two(short, long)
        self.assertAlmostEqual(m.beta, beta)
        self.assertAlmostEqual(m.d0, d0)
        self.assertAlmostEqual(m.c1, c1)
        self.assertAlmostEqual(1.0 / m.sps, base)
        deep = self.summary(0.03, d0 + beta * 0.03, base, c1)
        self.assertAlmostEqual(m.steps(0.03), deep["steps"])
        self.assertAlmostEqual(m.seconds(0.03), deep["cpu_seconds"])
        self.assertIn("grown length d0 + 1.5 depth, a step 4 us more per mm grown", m.describe())
        # one timing run: its own rate, the depth plus its d0
        one = estimate.CostModel.from_rates(estimate.rates(short))
        self.assertEqual((one.beta, one.c1), (1.0, 0.0))
        self.assertLess(one.seconds(0.03), 0.7 * deep["cpu_seconds"])

    def test_a_cost_falling_with_length_is_taken_as_constant(self):
        from study import estimate
        short = self.summary(5e-4, 1e-3, 3e-5, 0.0)
        long = self.summary(5e-3, 5.5e-3, 2.5e-5, 0.0)
        m = estimate.CostModel.from_two(short, long)
        self.assertEqual((m.c1, m.beta), (0.0, 1.0))
        self.assertAlmostEqual(m.d0, 5e-4)


if __name__ == "__main__":
    unittest.main()
