"""Did rhizodem and LAMMPS do the same work? The checks of bench/run_bench.py.

For each case and size, the medians over the reps of each code are compared:

- contacts per particle Z at the end of the timed run (walls excluded):
  |Z_rhizodem - Z_LAMMPS| <= max(Z_ABS, Z_REL * max(Z_rhizodem, Z_LAMMPS));
- neighbor-list builds during the timed run:
  |B_rhizodem - B_LAMMPS| <= max(BUILDS_ABS, BUILDS_REL * max(B_rhizodem, B_LAMMPS));
- kinetic energy per particle at the end, against the case's energy scale E
  (static: <m> g <d>; sediment: 1/2 <m> (g S dt)^2, the free fall of the window):
  |KE_rhizodem - KE_LAMMPS| <= KE_REL * E. bench-run prints its KE; for
  results made before it did (no rhizodem KE), a static bed is checked from
  LAMMPS alone, KE_LAMMPS <= KE_REL * E (it stayed at rest); a sediment run is not.

A value that is missing (a run that printed no diagnostics) fails its check.
The tolerances are justified in bench/README.md ("Same work").
"""
import math
import statistics

Z_REL = 0.02
Z_ABS = 0.02
BUILDS_REL = 0.1
BUILDS_ABS = 1
KE_REL = 0.01


def _median(xs):
    xs = [x for x in (xs or []) if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return statistics.median(xs) if xs else None


def _result(quantity, case, n, rz, lm, tol, ok, rule):
    return {"quantity": quantity, "case": case, "n": int(n), "rhizodem": rz, "lammps": lm,
            "tolerance": tol, "rule": rule, "ok": bool(ok)}


def _pair(quantity, case, n, rz, lm, abs_tol, rel_tol, rule):
    if rz is None or lm is None:
        return _result(quantity, case, n, rz, lm, None, False, "value missing")
    tol = max(abs_tol, rel_tol * max(abs(rz), abs(lm)))
    return _result(quantity, case, n, rz, lm, tol, abs(rz - lm) <= tol, rule)


def check(checks):
    """checks: {N: {case: {"z_end_rhizodem": [...], "z_end_lammps": [...],
    "builds_rhizodem": [...], "builds_lammps": [...], "ke_end_lammps_per_particle": [...],
    "ke_end_rhizodem_per_particle": [...] (optional), "ke_scale": E}}}.
    Returns one result dict per check (quantity, case, n, rhizodem, lammps,
    tolerance, rule, ok)."""
    out = []
    for n in sorted(checks, key=int):
        for case in sorted(checks[n], key=lambda c: (c != "static", c)):
            c = checks[n][case]
            out.append(_pair("contacts per particle Z at end", case, n,
                             _median(c.get("z_end_rhizodem")), _median(c.get("z_end_lammps")),
                             Z_ABS, Z_REL, f"max({Z_ABS:g}, {Z_REL:.0%} of the larger)"))
            out.append(_pair("neighbor-list builds", case, n,
                             _median(c.get("builds_rhizodem")), _median(c.get("builds_lammps")),
                             BUILDS_ABS, BUILDS_REL, f"max({BUILDS_ABS}, {BUILDS_REL:.0%} of the larger)"))
            scale = c.get("ke_scale")
            ke_rz = _median(c.get("ke_end_rhizodem_per_particle"))
            ke_lm = _median(c.get("ke_end_lammps_per_particle"))
            q = "kinetic energy per particle at end [J]"
            rule = f"{KE_REL:.0%} of the scale {scale:.3g} J" if scale else "scale missing"
            if not scale:
                out.append(_result(q, case, n, ke_rz, ke_lm, None, False, rule))
            elif "ke_end_rhizodem_per_particle" in c:
                out.append(_pair(q, case, n, ke_rz, ke_lm, KE_REL * scale, 0.0, rule))
            elif case == "static":
                tol = KE_REL * scale
                out.append(_result(q + " (LAMMPS alone: no KE in rhizodem's results)", case, n,
                                   None, ke_lm, tol, ke_lm is not None and ke_lm <= tol,
                                   "LAMMPS's KE <= " + rule))
    return out


def message(r):
    """One line naming the quantity, the case, N, both values and the tolerance."""
    def v(x):
        return "missing" if x is None else f"{x:.6g}"
    tol = "–" if r["tolerance"] is None else f"{r['tolerance']:.3g}"
    return (f"same work FAILED: {r['quantity']}, case {r['case']}, N={r['n']}: rhizodem {v(r['rhizodem'])}, "
            f"LAMMPS {v(r['lammps'])}, tolerance {tol} ({r['rule']})")


def failures(results):
    return [message(r) for r in results if not r["ok"]]


def enforce(results, stream):
    """Writes each failed check to stream and exits with status 1 if any failed."""
    msgs = failures(results)
    for m in msgs:
        print(m, file=stream, flush=True)
    if msgs:
        raise SystemExit(1)
