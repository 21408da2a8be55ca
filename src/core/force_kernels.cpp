// Contact force kernels, one instantiation per combination of the optional
// contact effects (damping, friction, cohesion).
#include <cmath>

#include "contact_force.h"
#include "rhizodem/core/contact_law.h"

namespace rhizodem {
namespace {

template <bool Damp, bool Fric, bool Coh>
void pairAndWallForces(Particles& p, NeighborList& nl, const ContactCoefficients& c,
                       ForceStats& s) {
  const int n = static_cast<int>(p.size());
  double* __restrict f = p.f.data();
  double* __restrict tq = p.torque.data();
  const double* __restrict x = p.x.data();
  const double* __restrict v = p.v.data();
  const double* __restrict w = p.omega.data();
  const double* __restrict r = p.radius.data();
  const double* __restrict im = p.inv_mass.data();
  const int* __restrict rs = nl.row_start.data();
  const int* __restrict nb = nl.nb.data();
  double* __restrict hist = nl.hist.data();
  const double reach_extra = Coh ? c.debond : 0.0;
  double min_gap = s.min_gap;

  for (int i = 0; i < n; ++i) {
    const double xi = x[2 * i], yi = x[2 * i + 1], ri = r[i];
    detail::Acc a;
    for (int k = rs[i]; k < rs[i + 1]; ++k) {
      const int j = nb[k];
      const double dx = xi - x[2 * j], dy = yi - x[2 * j + 1];
      const double sum_r = ri + r[j];
      const double reach = sum_r + reach_extra;
      const double d2 = dx * dx + dy * dy;
      if (d2 >= reach * reach) {
        if constexpr (Fric) hist[k] = 0.0;
        continue;
      }
      const double d = std::sqrt(d2);
      const double inv_d = 1.0 / d;
      const double nx = dx * inv_d, ny = dy * inv_d;
      const double gap = d - sum_r;
      if (gap < min_gap) {
        min_gap = gap;
        s.worst_i = i;
        s.worst_j = j;
      }
      double fn, ft;
      double dummy_hist = 0.0;
      double& h = Fric ? hist[k] : dummy_hist;
      detail::contactForce<Damp, Fric, Coh>(gap, nx, ny, v[2 * i] - v[2 * j], v[2 * i + 1] - v[2 * j + 1],
                                    ri, r[j], w[i], w[j], im[i] + im[j], c.mu, c.fc, c, h, fn, ft,
                                    s);
      const double fx = fn * nx - ft * ny, fy = fn * ny + ft * nx;
      a.fx += fx;
      a.fy += fy;
      f[2 * j] -= fx;
      f[2 * j + 1] -= fy;
      if constexpr (Fric) {
        a.tq -= ri * ft;
        tq[j] -= r[j] * ft;
      }
      ++s.pair_contacts;
    }
    f[2 * i] += a.fx;
    f[2 * i + 1] += a.fy;
    if constexpr (Fric) tq[i] += a.tq;
  }

  // Walls: infinite mass, frictional, cohesionless.
  for (const WallCandidate& wc : nl.walls) {
    const int i = wc.i;
    double nx = 0, ny = 0, gap = 0;
    switch (wc.wall) {
      case kFloor: nx = 0; ny = 1; gap = x[2 * i + 1] - r[i]; break;
      case kLeftWall: nx = 1; ny = 0; gap = x[2 * i] - r[i]; break;
      default: nx = -1; ny = 0; gap = c.box_width - x[2 * i] - r[i]; break;
    }
    double& h = nl.wall_hist[3 * i + wc.wall];
    if (gap >= 0.0) {
      h = 0.0;
      continue;
    }
    if (gap < min_gap) {
      min_gap = gap;
      s.worst_i = i;
      s.worst_j = -1 - wc.wall;
    }
    double fn, ft;
    detail::contactForce<Damp, Fric, false>(gap, nx, ny, v[2 * i], v[2 * i + 1], r[i], 0.0, w[i], 0.0,
                                    im[i], c.mu_wall, 0.0, c, h, fn, ft, s);
    f[2 * i] += fn * nx - ft * ny;
    f[2 * i + 1] += fn * ny + ft * nx;
    if constexpr (Fric) tq[i] -= r[i] * ft;
    ++s.wall_contacts;
  }
  s.min_gap = min_gap;
}

template <bool D, bool F, bool C>
constexpr ForceKernel kernel() {
  return &pairAndWallForces<D, F, C>;
}

}  // namespace

ForceKernel forceKernelFor(EffectSet e) {
  static constexpr ForceKernel table[8] = {
      kernel<false, false, false>(), kernel<true, false, false>(), kernel<false, true, false>(),
      kernel<true, true, false>(),   kernel<false, false, true>(), kernel<true, false, true>(),
      kernel<false, true, true>(),   kernel<true, true, true>(),
  };
  const int idx = (e.has(Effect::Damping) ? 1 : 0) | (e.has(Effect::Friction) ? 2 : 0) |
                  (e.has(Effect::Cohesion) ? 4 : 0);
  return table[idx];
}

}  // namespace rhizodem
