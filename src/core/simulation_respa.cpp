// The step with the root sub-stepped (time.root_respa = 1, docs/TIME_POLICY.md):
// impulse RESPA with three levels. The soil's contacts are slow forces,
// applied as half kicks of δt to every particle. The root's contacts
// (particles, walls, itself) and its gravity are integrated in
// contact_substeps velocity-Verlet sub-steps of h = δt/contact_substeps that
// move the root bodies and the particles on the root's pair list; inside each,
// the stiff joint springs take joint_substeps sub-steps of their own
// (Root::integrateJoints, as in the plain step). The other particles feel no
// fast force, so they drift once by δt. The light root bodies then no longer
// set the δt of every disk.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "rhizodem/core/simulation.h"

namespace rhizodem {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

void Simulation::rootFastForces(World& w) {
  if (w.fast_f.cols() != static_cast<Eigen::Index>(w.particles.size())) {
    w.fast_f = Eigen::Matrix2Xd::Zero(2, w.particles.size());
    w.fast_t = Eigen::VectorXd::Zero(w.particles.size());
  }
  for (int i : w.root_contacts.particles()) {
    w.fast_f.col(i).setZero();
    w.fast_t[i] = 0.0;
  }
  // Recording, each sub-step's pass overwrites the last: the one after the
  // soil's pass is the step's (the cap force's).
  if (recording_) recordRootContacts(w);
  w.root_stats = w.root_contacts.forces(*w.root, w.particles, w.fast_f, w.fast_t);
}

void Simulation::kickFast(World& w, double h) {
  w.root->kickSlow(h);
  for (int i : w.root_contacts.particles()) {
    w.particles.v.col(i) += h * w.particles.inv_mass[i] * w.fast_f.col(i);
    w.particles.omega[i] += h * w.particles.inv_inertia[i] * w.fast_t[i];
  }
}

void Simulation::driftListed(World& w, double h) {
  for (int i : w.root_contacts.particles()) {
    w.particles.x.col(i) += h * w.particles.v.col(i);
    w.particles.theta[i] += h * w.particles.omega[i];
  }
}

void Simulation::moveRespa(World& w) {
  const double h = dt_ / policy_.contact_substeps;
  fast_ids_ = w.root_contacts.particles();
  const std::vector<int>& listed = fast_ids_;
  auto t0 = Clock::now();
  // Slow half kick of every particle and the drift of the unlisted ones: the
  // listed particles are put back, they drift in the sub-steps.
  fast_save_.resize(3 * listed.size());
  for (std::size_t k = 0; k < listed.size(); ++k) {
    fast_save_[3 * k] = w.particles.x(0, listed[k]);
    fast_save_[3 * k + 1] = w.particles.x(1, listed[k]);
    fast_save_[3 * k + 2] = w.particles.theta[listed[k]];
  }
  travel_ = integrateFirstHalf(w);  // the unlisted disks' drift (and the listed ones', undone)
  for (std::size_t k = 0; k < listed.size(); ++k) {
    w.particles.x(0, listed[k]) = fast_save_[3 * k];
    w.particles.x(1, listed[k]) = fast_save_[3 * k + 1];
    w.particles.theta[listed[k]] = fast_save_[3 * k + 2];
  }
  times_.integrate += since(t0);

  t0 = Clock::now();
  // The meristem grows with the sub-steps, so that its length keeps time with
  // the positions the fast forces see; once it reached ℓ_g it grows on, and
  // the element matures at the start of the next step.
  const int n = policy_.contact_substeps;
  for (int s = 0; s < n; ++s) {
    kickFast(w, 0.5 * h);
    driftListed(w, h);
    if (!w.root->rigid()) w.root->integrateJoints(h, policy_.joint_substeps);
    w.root->elongate(h);
    if (s + 1 == n) break;  // the last fast forces come after the slow ones
    rootFastForces(w);
    w.root_contacts.commitHistories();  // the next sub-step's springs start from these
    kickFast(w, 0.5 * h);
  }
  // How far the listed disks moved in the sub-steps (NaN if a position is not
  // finite): with the others' drift, the step's travel for the neighbor check.
  double listed_d2 = 0.0;
  bool finite = true;
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const double dx = w.particles.x(0, listed[k]) - fast_save_[3 * k];
    const double dy = w.particles.x(1, listed[k]) - fast_save_[3 * k + 1];
    const double d2 = dx * dx + dy * dy;
    finite = finite && std::isfinite(d2);
    listed_d2 = std::max(listed_d2, d2);
  }
  travel_ = finite ? std::max(travel_, std::sqrt(listed_d2)) : std::nan("");
  times_.root += since(t0);
}

void Simulation::settleRespa(World& w) {
  const double h = dt_ / policy_.contact_substeps;
  const std::vector<int>& listed = fast_ids_;
  auto t0 = Clock::now();
  updateNeighbors(w);
  times_.neighbors += since(t0);

  t0 = Clock::now();
  // The soil's contacts see every particle at its mean velocity over the
  // step, Δx/δt: v(t + δt/2) for the unlisted ones, as in the plain step, and
  // the same for the listed ones, whose velocity the sub-steps have moved on
  // (the friction springs' increments stay second order).
  fast_save_.resize(6 * listed.size());
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const int i = listed[k];
    double* v = &fast_save_[3 * listed.size() + 3 * k];
    v[0] = w.particles.v(0, i);
    v[1] = w.particles.v(1, i);
    v[2] = w.particles.omega[i];
    w.particles.v(0, i) = (w.particles.x(0, i) - fast_save_[3 * k]) / dt_;
    w.particles.v(1, i) = (w.particles.x(1, i) - fast_save_[3 * k + 1]) / dt_;
    w.particles.omega[i] = (w.particles.theta[i] - fast_save_[3 * k + 2]) / dt_;
  }
  soilForces(w);
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const double* v = &fast_save_[3 * listed.size() + 3 * k];
    w.particles.v(0, listed[k]) = v[0];
    w.particles.v(1, listed[k]) = v[1];
    w.particles.omega[listed[k]] = v[2];
  }
  rootFastForces(w);
  updateCapForce(w);
  commitHistories(w);  // the step's forces are final
  times_.forces += since(t0);

  t0 = Clock::now();
  kickFast(w, 0.5 * h);
  integrateSecondHalf(w);
  times_.integrate += since(t0);
}

}  // namespace rhizodem
