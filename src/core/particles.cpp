#include "rhizodem/core/particles.h"

#include <cmath>

namespace rhizodem {

namespace {
template <class M>
void resizeKeep(M& m, Eigen::Index rows, Eigen::Index cols) {
  M old = m;
  m = M::Zero(rows, cols);
  const Eigen::Index keep = std::min<Eigen::Index>(old.cols(), cols);
  if (rows > 0 && keep > 0) m.leftCols(keep) = old.leftCols(keep);
}
template <class V>
void resizeKeepVec(V& v, Eigen::Index n) {
  V old = v;
  v = V::Zero(n);
  const Eigen::Index keep = std::min<Eigen::Index>(old.size(), n);
  if (keep > 0) v.head(keep) = old.head(keep);
}
}  // namespace

void Particles::resize(std::size_t n) {
  const auto m = static_cast<Eigen::Index>(n);
  resizeKeep(x, 2, m);
  resizeKeep(v, 2, m);
  resizeKeep(f, 2, m);
  for (Eigen::VectorXd* p : {&theta, &omega, &torque, &radius, &mass, &inv_mass, &inv_inertia})
    resizeKeepVec(*p, m);
}

void Particles::setDisk(std::size_t i, double r, double density) {
  radius[i] = r;
  mass[i] = density * M_PI * r * r;
  inv_mass[i] = 1.0 / mass[i];
  inv_inertia[i] = 1.0 / (0.5 * mass[i] * r * r);
}

void Particles::removeSwapLast(std::size_t i) {
  const Eigen::Index last = static_cast<Eigen::Index>(size()) - 1;
  const auto k = static_cast<Eigen::Index>(i);
  x.col(k) = x.col(last);
  v.col(k) = v.col(last);
  f.col(k) = f.col(last);
  for (Eigen::VectorXd* p : {&theta, &omega, &torque, &radius, &mass, &inv_mass, &inv_inertia})
    (*p)[k] = (*p)[last];
  resize(size() - 1);
}

Particles Particles::permuted(const std::vector<int>& order) const {
  Particles q;
  q.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto o = static_cast<Eigen::Index>(order[k]), n = static_cast<Eigen::Index>(k);
    q.x.col(n) = x.col(o);
    q.v.col(n) = v.col(o);
    q.f.col(n) = f.col(o);
    q.theta[n] = theta[o];
    q.omega[n] = omega[o];
    q.torque[n] = torque[o];
    q.radius[n] = radius[o];
    q.mass[n] = mass[o];
    q.inv_mass[n] = inv_mass[o];
    q.inv_inertia[n] = inv_inertia[o];
  }
  return q;
}

double Particles::meanMass() const { return size() ? mass.mean() : 0.0; }
double Particles::meanDiameter() const { return size() ? 2.0 * radius.mean() : 0.0; }
double Particles::minRadius() const { return size() ? radius.minCoeff() : 0.0; }
double Particles::maxRadius() const { return size() ? radius.maxCoeff() : 0.0; }
double Particles::minMass() const { return size() ? mass.minCoeff() : 0.0; }

}  // namespace rhizodem
