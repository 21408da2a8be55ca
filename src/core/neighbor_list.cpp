#include "rhizodem/core/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rhizodem/core/errors.h"

namespace rhizodem {

void NeighborList::configure(double skin, double reach_extra, double box_width) {
  skin_ = skin;
  reach_extra_ = reach_extra;
  box_width_ = box_width;
  reset();
}

void NeighborList::reset() {
  row_start.clear();
  nb.clear();
  pair_i.clear();
  sqrt_meff.clear();
  hist.clear();
  walls.clear();
  wall_hist.clear();
  resetTrialHistories();
  x_ref_.resize(2, 0);
  grid_.clear();
  reserve_ = Reserve();
  bound_.clear();
  set_aside_ = false;
  quiet_ = 0.0;
}

void NeighborList::resetTrialHistories() {
  hist_trial = hist;
  wall_hist_trial = wall_hist;
}

double NeighborList::maxDisplacement(const Particles& p) const {
  const Eigen::Index n = p.x.cols();
  if (x_ref_.cols() != n) return 0.0;
  const double* x = p.x.data();
  const double* r = x_ref_.data();
  double d2 = 0.0;
  for (Eigen::Index i = 0; i < 2 * n; i += 2) {
    const double dx = x[i] - r[i], dy = x[i + 1] - r[i + 1];
    d2 = std::max(d2, dx * dx + dy * dy);
  }
  return std::sqrt(d2);
}

void NeighborList::checkFinite(const Particles& p, std::int64_t step) const {
  const Eigen::Index n = p.x.cols();
  const double* x = p.x.data();
  const double* r = x_ref_.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double dx = x[2 * i] - r[2 * i], dy = x[2 * i + 1] - r[2 * i + 1];
    if (!std::isfinite(std::fma(dx, dx, dy * dy))) {
      std::ostringstream os;
      os << "non-finite position of particle " << i << " at step " << step << " (x = "
         << x[2 * i] << ", y = " << x[2 * i + 1] << ")";
      throw SimulationError(os.str());
    }
  }
}

namespace {

// What a neighbor check counts: the particles beyond half the skin and those
// beyond their own bound (a non-finite position is beyond both).
struct Beyond {
  std::int64_t skin = 0, bound = 0;
};

Beyond countBeyond(const double* __restrict x, const double* __restrict r,
                   const double* __restrict b, Eigen::Index n, double skin) {
  const double outer = 0.25 * skin * skin;
  std::int64_t beyond_skin = 0, beyond_bound = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double dx = x[2 * i] - r[2 * i], dy = x[2 * i + 1] - r[2 * i + 1];
    const double d2 = std::fma(dx, dx, dy * dy);
    beyond_skin += d2 <= outer ? 0 : 1;
    beyond_bound += d2 <= b[i] * b[i] ? 0 : 1;
  }
  return {beyond_skin, beyond_bound};
}

// The same counts, and how far every particle may still move before it could
// be beyond its bound or half the skin (a bound is at most skin/2): from the
// largest distance among the particles whose bound is below half the skin,
// with the least such bound, and among the others. Its reductions cost about
// as much as the counting, so only the calls with a travel take it.
Beyond countBeyond(const double* __restrict x, const double* __restrict r,
                   const double* __restrict b, Eigen::Index n, double skin, double& quiet) {
  const double outer = 0.25 * skin * skin, half_skin = 0.5 * skin;
  std::int64_t beyond_skin = 0, beyond_bound = 0;
  double start_d2 = 0.0, wide_d2 = 0.0, start_bound = half_skin;
#pragma omp simd reduction(+ : beyond_skin, beyond_bound) reduction(max : start_d2, wide_d2) \
    reduction(min : start_bound)
  for (Eigen::Index i = 0; i < n; ++i) {
    const double dx = x[2 * i] - r[2 * i], dy = x[2 * i + 1] - r[2 * i + 1];
    const double d2 = std::fma(dx, dx, dy * dy);
    beyond_skin += d2 <= outer ? 0 : 1;
    beyond_bound += d2 <= b[i] * b[i] ? 0 : 1;
    const bool wide = b[i] >= half_skin;
    start_d2 = std::max(start_d2, wide ? 0.0 : d2);
    wide_d2 = std::max(wide_d2, wide ? d2 : 0.0);
    start_bound = std::min(start_bound, wide ? half_skin : b[i]);
  }
  quiet = std::min(start_bound - std::sqrt(start_d2), half_skin - std::sqrt(wide_d2)) * (1.0 - 1e-9);
  return {beyond_skin, beyond_bound};
}

}  // namespace

bool NeighborList::update(const Particles& p, std::int64_t step, double travel) {
  // The rounding of each drift and of the distances: far less than a skin
  // while the positions stay within 10⁵ skins of the origin.
  moved_ += travel * (1.0 + 1e-9) + 1e-9 * skin_;
  if (set_aside_ && moved_ < quiet_ && x_ref_.cols() == p.x.cols()) {
    ++checks_skipped;
    return false;
  }
  return check(p, step, true);
}

bool NeighborList::update(const Particles& p, std::int64_t step) { return check(p, step, false); }

bool NeighborList::check(const Particles& p, std::int64_t step, bool margins) {
  quiet_ = 0.0;
  moved_ = 0.0;
  const Eigen::Index n = p.x.cols();
  if (x_ref_.cols() != n) {
    build(p);
    return true;
  }
  if (bound_.size() != static_cast<std::size_t>(n)) bound_.assign(n, kStartBound * skin_);
  const double* __restrict x = p.x.data();
  const double* __restrict r = x_ref_.data();
  double quiet = 0.0;
  const Beyond beyond = margins ? countBeyond(x, r, bound_.data(), n, skin_, quiet)
                                : countBeyond(x, r, bound_.data(), n, skin_);
  const std::int64_t beyond_skin = beyond.skin, beyond_bound = beyond.bound;
  if (beyond_skin > 0) {
    checkFinite(p, step);
    build(p);
    return true;
  }
  if (beyond_bound > 0 || !set_aside_) {
    // The particles that moved more than half their bound, moving on, would
    // soon be beyond it: they get skin/2 now too (one setting aside, not one
    // per particle).
    for (Eigen::Index i = 0; i < n; ++i) {
      const double dx = x[2 * i] - r[2 * i], dy = x[2 * i + 1] - r[2 * i + 1];
      if (std::fma(dx, dx, dy * dy) > 0.25 * bound_[i] * bound_[i]) bound_[i] = 0.5 * skin_;
    }
    takeBack();
    setAside(p);
    ++set_asides;
    return false;
  }
  quiet_ = quiet;  // nothing to do: each particle may still move this far
  return false;
}

namespace {

// row_start of a CSR list over n particles from its entries' i (sorted).
void rowStarts(const std::vector<int>& pair_i, std::size_t n, std::vector<int>& row_start) {
  row_start.assign(n + 1, 0);
  for (const int i : pair_i) ++row_start[static_cast<std::size_t>(i) + 1];
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
}

// The entries of two lists of pairs sorted by (i, j), merged in that order
// (b's springs are 0), into out (CSR over n particles).
struct PairArrays {
  std::vector<int>* row_start;
  std::vector<int>* nb;
  std::vector<int>* pair_i;
  std::vector<double>* sqrt_meff;
  std::vector<double>* hist;
};

void mergePairs(const std::vector<int>& a_i, const std::vector<int>& a_j,
                const std::vector<double>& a_sm, const std::vector<double>& a_h,
                const std::vector<int>& b_i, const std::vector<int>& b_j,
                const std::vector<double>& b_sm, std::size_t n, PairArrays out) {
  const std::size_t na = a_i.size(), nb = b_i.size();
  std::vector<int> oi, oj;
  std::vector<double> osm, oh;
  oi.reserve(na + nb);
  oj.reserve(na + nb);
  osm.reserve(na + nb);
  oh.reserve(na + nb);
  std::size_t ka = 0, kb = 0;
  while (ka < na || kb < nb) {
    const bool from_a =
        kb == nb || (ka < na && (a_i[ka] < b_i[kb] || (a_i[ka] == b_i[kb] && a_j[ka] < b_j[kb])));
    if (from_a) {
      oi.push_back(a_i[ka]);
      oj.push_back(a_j[ka]);
      osm.push_back(a_sm[ka]);
      oh.push_back(a_h[ka]);
      ++ka;
    } else {
      oi.push_back(b_i[kb]);
      oj.push_back(b_j[kb]);
      osm.push_back(b_sm[kb]);
      oh.push_back(0.0);
      ++kb;
    }
  }
  rowStarts(oi, n, *out.row_start);
  *out.pair_i = std::move(oi);
  *out.nb = std::move(oj);
  *out.sqrt_meff = std::move(osm);
  *out.hist = std::move(oh);
}

}  // namespace

void NeighborList::takeBack() {
  if (reserve_.nb.empty()) return;
  const std::size_t n = row_start.empty() ? 0 : row_start.size() - 1;
  const std::vector<int> a_i = std::move(pair_i), a_j = std::move(nb);
  const std::vector<double> a_sm = std::move(sqrt_meff), a_h = std::move(hist);
  mergePairs(a_i, a_j, a_sm, a_h, reserve_.pair_i, reserve_.nb, reserve_.sqrt_meff, n,
             {&row_start, &nb, &pair_i, &sqrt_meff, &hist});
  reserve_ = Reserve();
}

void NeighborList::setAside(const Particles& p) {
  // |x_i − x_j| ≥ |x_i,ref − x_j,ref| − b_i − b_j while each particle is
  // within its bound: a pair farther apart than R_i + R_j + reach_extra +
  // b_i + b_j at the reference positions does not touch (with a margin of
  // 1e-9 for the rounding). Its spring is 0: it did not touch at the last
  // pass either, or it is a pair the build carried whose first pass would
  // have reset it.
  const std::size_t n = p.size(), m = nb.size();
  const double* xr = x_ref_.data();
  const double* rad = p.radius.data();
  std::vector<int> ai, aj;
  std::vector<double> asm_, ah;
  Reserve res;
  for (std::size_t k = 0; k < m; ++k) {
    const int i = pair_i[k], j = nb[k];
    const double dx = xr[2 * i] - xr[2 * j], dy = xr[2 * i + 1] - xr[2 * j + 1];
    const double rc = (rad[i] + rad[j] + reach_extra_ + bound_[i] + bound_[j]) * (1.0 + 1e-9);
    if (dx * dx + dy * dy < rc * rc) {
      ai.push_back(i);
      aj.push_back(j);
      asm_.push_back(sqrt_meff[k]);
      ah.push_back(hist[k]);
    } else {
      res.pair_i.push_back(i);
      res.nb.push_back(j);
      res.sqrt_meff.push_back(sqrt_meff[k]);
    }
  }
  rowStarts(ai, n, row_start);
  pair_i = std::move(ai);
  nb = std::move(aj);
  sqrt_meff = std::move(asm_);
  hist = std::move(ah);
  hist_trial = hist;
  reserve_ = std::move(res);
  set_aside_ = true;
}

void NeighborList::build(const Particles& p) {
  takeBack();  // the whole last list: its histories and new pairs
  const int n = static_cast<int>(p.size());
  const double rmax = n ? p.maxRadius() : 0.0;
  const double cut_extra = skin_ + reach_extra_;

  cell_ = std::max(2.0 * rmax + cut_extra, 1e-12);
  grid_.bin(p.x, cell_, box_width_);
  const int ncx = grid_.cols(), ncy = grid_.rows();

  std::vector<int> old_start, old_nb;
  std::vector<double> old_hist;
  old_start.swap(row_start);
  old_nb.swap(nb);
  old_hist.swap(hist);
  const bool have_old = static_cast<int>(old_start.size()) == n + 1;

  row_start.assign(n + 1, 0);
  nb.clear();
  pair_i.clear();
  sqrt_meff.clear();
  hist.clear();
  for (int i = 0; i < n; ++i) {
    const int cx = grid_.cellOf(i) % ncx, cy = grid_.cellOf(i) / ncx;
    const std::size_t row_begin = nb.size();
    for (int yy = std::max(0, cy - 1); yy <= std::min(ncy - 1, cy + 1); ++yy) {
      for (int xx = std::max(0, cx - 1); xx <= std::min(ncx - 1, cx + 1); ++xx) {
        const int c = yy * ncx + xx;
        for (const int* k = grid_.begin(c); k != grid_.end(c); ++k) {
          const int j = *k;
          if (j <= i) continue;
          const double dx = p.x(0, i) - p.x(0, j), dy = p.x(1, i) - p.x(1, j);
          const double rc = p.radius[i] + p.radius[j] + cut_extra;
          if (dx * dx + dy * dy < rc * rc) nb.push_back(j);
        }
      }
    }
    std::sort(nb.begin() + static_cast<std::ptrdiff_t>(row_begin), nb.end());
    // Carry the histories of pairs that were already listed.
    for (std::size_t e = row_begin; e < nb.size(); ++e) {
      double h = 0.0;
      bool found = false;
      if (have_old) {
        for (int o = old_start[i]; o < old_start[i + 1]; ++o) {
          if (old_nb[o] == nb[e]) {
            h = old_hist[o];
            found = true;
            break;
          }
        }
      }
      if (have_old && !found) {
        const int j = nb[e];
        const double dx = p.x(0, i) - p.x(0, j), dy = p.x(1, i) - p.x(1, j);
        const double rs = p.radius[i] + p.radius[j];
        if (dx * dx + dy * dy < rs * rs) ++dangerous_builds;
      }
      hist.push_back(h);
      pair_i.push_back(i);
      const double inv = p.inv_mass[i] + p.inv_mass[nb[e]];
      sqrt_meff.push_back(inv > 0.0 ? 1.0 / std::sqrt(inv) : 0.0);
    }
    row_start[i + 1] = static_cast<int>(nb.size());
  }

  // Wall candidates, in particle order then wall order.
  walls.clear();
  if (wall_hist.size() != static_cast<std::size_t>(3 * n)) wall_hist.assign(3 * n, 0.0);
  for (int i = 0; i < n; ++i) {
    const double reach = p.radius[i] + cut_extra;
    if (p.x(1, i) < reach) walls.push_back({i, kFloor});
    if (p.x(0, i) < reach) walls.push_back({i, kLeftWall});
    if (box_width_ - p.x(0, i) < reach) walls.push_back({i, kRightWall});
  }

  resetTrialHistories();
  x_ref_ = p.x;
  ++builds;
  quiet_ = 0.0;
  bound_.assign(n, kStartBound * skin_);
  setAside(p);
}

std::vector<PairHistory> NeighborList::pairHistories() const {
  std::vector<PairHistory> out;
  for (std::size_t i = 0; i + 1 < row_start.size(); ++i)
    for (int k = row_start[i]; k < row_start[i + 1]; ++k)
      if (hist[k] != 0.0) out.push_back({static_cast<int>(i), nb[k], hist[k]});
  return out;
}

std::vector<PairHistory> NeighborList::wallHistories() const {
  std::vector<PairHistory> out;
  for (std::size_t e = 0; e < wall_hist.size(); ++e)
    if (wall_hist[e] != 0.0) out.push_back({static_cast<int>(e / 3), static_cast<int>(e % 3), wall_hist[e]});
  return out;
}

bool NeighborList::restoreHistories(const std::vector<PairHistory>& pairs,
                                    const std::vector<PairHistory>& walls) {
  takeBack();
  set_aside_ = false;
  quiet_ = 0.0;
  std::fill(hist.begin(), hist.end(), 0.0);
  std::fill(wall_hist.begin(), wall_hist.end(), 0.0);
  bool all = true;
  for (const PairHistory& h : pairs) {
    bool found = false;
    for (int k = row_start[h.i]; k < row_start[h.i + 1] && !found; ++k)
      if (nb[k] == h.j) {
        hist[k] = h.h;
        found = true;
      }
    all = all && found;
  }
  for (const PairHistory& h : walls) wall_hist[3 * h.i + h.j] = h.h;
  resetTrialHistories();
  return all;
}

NeighborList::State NeighborList::state() const {
  State s{row_start, nb, pair_i, sqrt_meff, hist, walls, wall_hist, builds, dangerous_builds, x_ref_};
  if (!reserve_.nb.empty())  // the whole list, as it was built
    mergePairs(pair_i, nb, sqrt_meff, hist, reserve_.pair_i, reserve_.nb, reserve_.sqrt_meff,
               row_start.size() - 1, {&s.row_start, &s.nb, &s.pair_i, &s.sqrt_meff, &s.hist});
  return s;
}

void NeighborList::setState(State s, std::size_t n, const std::string& what) {
  const std::size_t m = s.nb.size();
  const auto fail = [&](const std::string& why) {
    throw ConfigError(what + ": the neighbor list does not fit " + std::to_string(n) +
                      " particles: " + why);
  };
  if (s.row_start.size() != n + 1 || s.row_start.front() != 0 ||
      s.row_start.back() != static_cast<int>(m))
    fail("row_start has " + std::to_string(s.row_start.size()) + " entries");
  if (s.pair_i.size() != m || s.sqrt_meff.size() != m || s.hist.size() != m)
    fail("its per-entry arrays differ in length");
  for (std::size_t i = 0; i < n; ++i)
    if (s.row_start[i] > s.row_start[i + 1]) fail("row_start is not sorted");
  for (std::size_t k = 0; k < m; ++k)
    if (s.nb[k] < 0 || s.nb[k] >= static_cast<int>(n) || s.pair_i[k] < 0 ||
        s.pair_i[k] >= static_cast<int>(n))
      fail("entry " + std::to_string(k) + " names a particle out of range");
  for (const WallCandidate& w : s.walls)
    if (w.i < 0 || w.i >= static_cast<int>(n) || w.wall < 0 || w.wall > 2)
      fail("a wall candidate is out of range");
  if (s.wall_hist.size() != 3 * n) fail("wall_hist is not 3 per particle");
  if (s.x_ref.cols() != static_cast<Eigen::Index>(n) && s.x_ref.cols() != 0)
    fail("the reference positions are not one per particle");
  row_start = std::move(s.row_start);
  nb = std::move(s.nb);
  pair_i = std::move(s.pair_i);
  sqrt_meff = std::move(s.sqrt_meff);
  hist = std::move(s.hist);
  walls = std::move(s.walls);
  wall_hist = std::move(s.wall_hist);
  builds = s.builds;
  dangerous_builds = s.dangerous_builds;
  x_ref_ = std::move(s.x_ref);
  reserve_ = Reserve();
  bound_.clear();
  set_aside_ = false;
  quiet_ = 0.0;
  if (x_ref_.cols() == static_cast<Eigen::Index>(n) && cell_ > 0.0)
    grid_.bin(x_ref_, cell_, box_width_);
  else
    grid_.clear();
  resetTrialHistories();
}

std::vector<std::pair<int, int>> NeighborList::bruteForcePairs(const Particles& p, double reach) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double rc = p.radius[i] + p.radius[j] + reach;
      if ((p.x.col(i) - p.x.col(j)).squaredNorm() < rc * rc) out.emplace_back(i, j);
    }
  return out;
}

}  // namespace rhizodem
