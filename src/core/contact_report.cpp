#include "rhizodem/core/contact_report.h"

#include <cmath>

#include "contact_record_of.h"

namespace rhizodem {

const char* contactKindName(ContactKind k) {
  switch (k) {
    case ContactKind::Pair: return "pair";
    case ContactKind::Wall: return "wall";
    case ContactKind::Root: return "root";
    case ContactKind::RootWall: return "root_wall";
    case ContactKind::RootSelf: return "root_self";
  }
  return "?";
}

// The geometry of force_kernels.cpp once more and its law (contact_force.h:
// reportLaw), reading only.
void reportSoilContacts(const Particles& p, const NeighborList& nl, const ContactCoefficients& c,
                        EffectSet effects, bool pass, std::vector<ContactRecord>& out) {
  const bool damp = effects.has(Effect::Damping), fric = effects.has(Effect::Friction);
  const bool coh = effects.has(Effect::Cohesion);
  const double reach_extra = coh ? c.debond : 0.0;
  for (std::size_t k = 0; k < nl.nb.size(); ++k) {
    const int i = nl.pair_i[k], j = nl.nb[k];
    const double dx = p.x(0, i) - p.x(0, j), dy = p.x(1, i) - p.x(1, j);
    const double sum_r = p.radius[i] + p.radius[j], reach = sum_r + reach_extra;
    const double d2 = dx * dx + dy * dy;
    if (!(d2 < reach * reach)) continue;
    const double dist = std::sqrt(d2), inv_d = 1.0 / dist, gap = dist - sum_r;
    const Eigen::Vector2d n(dx * inv_d, dy * inv_d);
    const Eigen::Vector2d dv = p.v.col(i) - p.v.col(j);
    detail::ContactInput in;
    in.overlap = gap < 0.0 ? -gap : 0.0;  // +0 at δ_n = 0, as the parts always were
    in.nx = n.x();
    in.ny = n.y();
    in.dvx = dv.x();
    in.dvy = dv.y();
    in.ri = p.radius[i];
    in.rj = p.radius[j];
    in.wi = p.omega[i];
    in.wj = p.omega[j];
    in.sqrt_meff = nl.sqrt_meff[k];
    in.mu = c.mu;
    in.hist = nl.hist[k];
    const detail::ContactForce f = detail::reportLaw(pass, damp, fric, in, c);
    const Eigen::Vector2d point = p.x.col(j) + (p.radius[j] + 0.5 * gap) * n;
    ContactRecord r = detail::recordOf(ContactKind::Pair, i, j, f, n, p.x.col(i), p.x.col(j), point);
    r.fc = coh ? -c.fc : 0.0;
    out.push_back(r);
  }
  for (const WallCandidate& wc : nl.walls) {
    const int i = wc.i;
    Eigen::Vector2d n;
    double gap;
    switch (wc.wall) {
      case kFloor: n = {0, 1}; gap = p.x(1, i) - p.radius[i]; break;
      case kLeftWall: n = {1, 0}; gap = p.x(0, i) - p.radius[i]; break;
      default: n = {-1, 0}; gap = c.box_width - p.x(0, i) - p.radius[i]; break;
    }
    if (gap >= 0.0) continue;
    detail::ContactInput in;
    in.overlap = -gap;
    in.nx = n.x();
    in.ny = n.y();
    in.dvx = p.v(0, i);
    in.dvy = p.v(1, i);
    in.ri = p.radius[i];
    in.wi = p.omega[i];
    if (damp) in.sqrt_meff = detail::sqrtEffectiveMass(p.inv_mass[i]);
    in.mu = c.mu_wall;
    in.hist = nl.wall_hist[3 * i + wc.wall];
    const detail::ContactForce f = detail::reportLaw(pass, damp, fric, in, c);
    const Eigen::Vector2d x = p.x.col(i);
    const Eigen::Vector2d point = x - (p.radius[i] + 0.5 * gap) * n;
    const Eigen::Vector2d foot = x - (p.radius[i] + gap) * n;
    out.push_back(detail::recordOf(ContactKind::Wall, i, wc.wall, f, n, x, foot, point));
  }
}

ContactNetwork contactNetwork(const Simulation& sim) {
  const RecordedContacts& rec = sim.recordedContacts();
  if (rec.step != sim.stepCount()) return stateContactNetwork(sim);
  ContactNetwork net;
  net.exact = true;
  net.contacts = rec.soil;
  net.contacts.insert(net.contacts.end(), rec.root.begin(), rec.root.end());
  return net;
}

ContactNetwork stateContactNetwork(const Simulation& sim) {
  ContactNetwork net;
  reportSoilContacts(sim.particles(), sim.neighbors(), sim.coefficients(), sim.scene().effects,
                     false, net.contacts);
  if (sim.hasRoot()) sim.rootCoupling().report(sim.root(), sim.particles(), false, net.contacts);
  return net;
}

std::vector<double> meanNormalForce(const Simulation& sim, const ContactNetwork& net) {
  const std::size_t n = sim.particles().size();
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (const ContactRecord& r : net.contacts) {
    if (r.kind != ContactKind::Pair || !(r.fn > 0.0)) continue;  // touching pairs
    sum[r.i] += r.fn;
    sum[r.j] += r.fn;
    ++count[r.i];
    ++count[r.j];
  }
  for (std::size_t i = 0; i < n; ++i) sum[i] = count[i] ? sum[i] / count[i] : 0.0;
  return sum;
}

}  // namespace rhizodem
