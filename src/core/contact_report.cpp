#include "rhizodem/core/contact_report.h"

#include <cmath>

namespace rhizodem {

std::vector<ContactRecord> contactNetwork(const Simulation& sim) {
  const Particles& p = sim.particles();
  const NeighborList& nl = sim.neighbors();
  const ContactCoefficients& c = sim.coefficients();
  std::vector<ContactRecord> out;
  for (std::size_t k = 0; k < nl.nb.size(); ++k) {
    const int i = nl.pair_i[k], j = nl.nb[k];
    const Eigen::Vector2d d = p.x.col(i) - p.x.col(j);
    const double dist = d.norm(), gap = dist - p.radius[i] - p.radius[j];
    if (gap >= 0.0) continue;
    const Eigen::Vector2d n = d / dist;
    const Eigen::Vector2d point = p.x.col(j) + (p.radius[j] + 0.5 * gap) * n;
    out.push_back({i, j, -c.kn * gap, -c.kt * nl.hist[k], point.x(), point.y()});
  }
  return out;
}

std::vector<double> meanNormalForce(const Simulation& sim,
                                    const std::vector<ContactRecord>& contacts) {
  const std::size_t n = sim.particles().size();
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (const ContactRecord& r : contacts) {
    sum[r.i] += r.fn;
    sum[r.j] += r.fn;
    ++count[r.i];
    ++count[r.j];
  }
  for (std::size_t i = 0; i < n; ++i) sum[i] = count[i] ? sum[i] / count[i] : 0.0;
  return sum;
}

}  // namespace rhizodem
