"""Fit of the cap-force pdf: p(x) = k x^-alpha below the mean, k exp(beta (1 - x)) above it.

x = F/<F>, each run normalized by its own mean. 1/k = 1/(1-alpha) + 1/beta, and the
model predicts beta^2 = (1 - alpha)(2 - alpha) (with it, <x> = 1 exactly).

Estimator: maximum likelihood on each side of the mean separately, on the truncated
distributions:
  below: x in [c, 1), p(x | c <= x < 1) = x^-alpha / Z(alpha), Z = (1 - c^(1-alpha))/(1-alpha);
  above: x >= 1,      p(x | x >= 1) = beta exp(-beta (x - 1)), so beta = 1/<x - 1>.
Why this and not least squares on log-binned histograms: the likelihood uses every record
without a choice of bins, is not biased by the log of small or empty bin counts (which a
histogram fit must drop), and the conditional likelihood of each side does not involve k,
so the two fits are independent and the weights of the two sides cannot pull on them.
Records with F = 0 (no contact on the cap) and tiny forces are where the power law diverges
and the signal has no resolution: they are excluded explicitly by the cutoff c (default
0.05 <F>); their fractions are reported. Records of one run are strongly correlated in
time, so the likelihood's own (Fisher) errors would be far too small: the uncertainties
come from a bootstrap over runs (resampling whole runs with replacement; a group of a
single run is cut into contiguous blocks instead). Both fits depend on the data only
through per-run sums (counts, sum of log x, sum of x - 1), so a replicate is cheap. With few runs the error bar is itself
uncertain; the beta check's verdict uses Student's t with (units - 1) degrees of freedom.
"""
import numpy as np
from scipy.optimize import minimize_scalar
from scipy.stats import t as student_t

DEFAULT_CUTOFF = 0.05
SINGLE_RUN_BLOCKS = 8


def model_k(alpha, beta):
    return 1.0 / (1.0 / (1.0 - alpha) + 1.0 / beta)


def model_pdf(x, alpha, beta):
    x = np.asarray(x, dtype=float)
    k = model_k(alpha, beta)
    with np.errstate(divide="ignore"):
        return np.where(x < 1, k * np.power(np.maximum(x, 1e-300), -alpha), k * np.exp(beta * (1 - x)))


def sample_model(alpha, beta, n, rng):
    """n draws from the model pdf (alpha < 1, beta > 0) by inverse-CDF sampling."""
    k = model_k(alpha, beta)
    p_below = k / (1.0 - alpha)
    u = rng.random(n)
    below = u < p_below
    x = np.empty(n)
    x[below] = (u[below] * (1.0 - alpha) / k) ** (1.0 / (1.0 - alpha))
    x[~below] = 1.0 - np.log1p(-(u[~below] - p_below) * beta / k) / beta
    return x


def beta_predicted(alpha):
    v = (1.0 - alpha) * (2.0 - alpha)
    return float(np.sqrt(v)) if v >= 0 and alpha < 1 else float("nan")


def unit_sums(x, cutoff):
    """Sufficient statistics of one resampling unit: [n_low, sum log x_low, n_high, sum (x_high - 1)]."""
    low = x[(x >= cutoff) & (x < 1)]
    high = x[x >= 1]
    return np.array([len(low), np.sum(np.log(low)), len(high), np.sum(high - 1)])


def log_norm(alpha, c):
    t = (1.0 - alpha) * np.log(c)
    ratio = np.expm1(t) / t if abs(t) > 1e-12 else 1.0
    return np.log(-np.log(c) * ratio)


def fit_from_sums(s, cutoff):
    """(alpha, beta) maximizing the two truncated likelihoods given summed statistics."""
    n_low, slog, n_high, sexc = s
    alpha = float("nan")
    if n_low >= 2:
        mean_log = slog / n_low
        res = minimize_scalar(lambda a: log_norm(a, cutoff) + a * mean_log, bounds=(-10.0, 10.0),
                              method="bounded", options={"xatol": 1e-7})
        alpha = float(res.x)
    beta = float(n_high / sexc) if n_high >= 2 and sexc > 0 else float("nan")
    return alpha, beta


def fitted_pdf(x, fit):
    """The two fitted pieces, each weighted by the fraction of records it was fitted on
    (the conditional fits do not fix k): what the data's histogram should follow."""
    x = np.asarray(x, dtype=float)
    a, b, c, n = fit["alpha"], fit["beta"], fit["cutoff"], fit["records"]
    low = fit["fit_records_low"] / n * np.power(np.maximum(x, c), -a) / np.exp(log_norm(a, c))
    high = fit["fit_records_high"] / n * b * np.exp(-b * (x - 1))
    return np.where(x < c, np.nan, np.where(x < 1, low, high))


def normalized(runs_force):
    """Each run's series divided by its own mean; runs with <F> <= 0 are left out."""
    return [np.asarray(f, float) / np.mean(f) for f in runs_force if len(f) and np.mean(f) > 0]


def fit_group(runs_force, cutoff=DEFAULT_CUTOFF, n_boot=400, seed=1):
    """Fit of a group's pooled pdf with bootstrap errors; a dict of plain numbers."""
    xs = normalized(runs_force)
    out = {"runs": len(xs), "cutoff": cutoff, "excluded_runs": len(runs_force) - len(xs)}
    if not xs:
        out["note"] = "no run with <F> > 0: nothing to fit"
        return out
    pooled = np.concatenate(xs)
    out.update(records=int(len(pooled)), zero_fraction=float(np.mean(pooled == 0)),
               below_cutoff_fraction=float(np.mean(pooled < cutoff)))
    if len(xs) == 1:
        units = [unit_sums(b, cutoff) for b in np.array_split(xs[0], SINGLE_RUN_BLOCKS)]
        out["resampled"] = "%d contiguous blocks of the single run" % SINGLE_RUN_BLOCKS
    else:
        units = [unit_sums(x, cutoff) for x in xs]
        out["resampled"] = "runs"
    units = np.array(units)
    alpha, beta = fit_from_sums(units.sum(axis=0), cutoff)
    out.update(alpha=alpha, beta=beta, beta_pred=beta_predicted(alpha),
               fit_records_low=int(units[:, 0].sum()), fit_records_high=int(units[:, 2].sum()))
    if not np.isfinite(alpha) or not np.isfinite(beta):
        out["note"] = "too few records on one side of the mean to fit"
        return out
    rng = np.random.default_rng(seed)
    reps = []
    for _ in range(n_boot):
        pick = rng.integers(0, len(units), len(units))
        a, b = fit_from_sums(units[pick].sum(axis=0), cutoff)
        reps.append((a, b, beta_predicted(a)))
    reps = np.array(reps)
    ok = np.all(np.isfinite(reps), axis=1)
    reps = reps[ok]
    if len(reps) < 10:
        out["note"] = "bootstrap failed (too few usable replicates)"
        return out
    m = len(units)
    corr = np.sqrt(m / (m - 1.0))  # the bootstrap variance of a sum over m units is (m-1)/m too small
    err = lambda v: float(corr * np.std(v, ddof=1))
    out.update(alpha_err=err(reps[:, 0]), beta_err=err(reps[:, 1]), beta_pred_err=err(reps[:, 2]),
               bootstrap=int(len(reps)), dof=m - 1)
    diff_err = err(reps[:, 1] - reps[:, 2])
    out["beta_minus_pred"] = out["beta"] - out["beta_pred"]
    out["beta_minus_pred_err"] = diff_err
    if np.isfinite(out["beta_pred"]) and diff_err > 0:
        z = out["beta_minus_pred"] / diff_err
        out["z"] = float(z)
        # an error bar from m units is itself uncertain: z follows Student's t with m - 1 dof;
        # thresholds at the two-sided probabilities of 2 and 3 normal sigmas
        p = float(2 * student_t.sf(abs(z), m - 1))
        out["p_value"] = p
        if m < 3:
            out["verdict"] = "undecided: %d resampling units are too few to judge" % m
        else:
            out["verdict"] = "consistent" if p > 0.0455 else ("marginal" if p > 0.0027 else "inconsistent")
    else:
        out["verdict"] = "beta_pred undefined (alpha >= 1)" if not np.isfinite(out["beta_pred"]) \
            else "no spread in the bootstrap"
    return out
