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
#include <chrono>

#include "rhizodem/core/simulation.h"

namespace rhizodem {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

void Simulation::rootFastForces() {
  if (w_.fast_f.cols() != static_cast<Eigen::Index>(w_.particles.size())) {
    w_.fast_f = Eigen::Matrix2Xd::Zero(2, w_.particles.size());
    w_.fast_t = Eigen::VectorXd::Zero(w_.particles.size());
  }
  for (int i : w_.root_contacts.particles()) {
    w_.fast_f.col(i).setZero();
    w_.fast_t[i] = 0.0;
  }
  // Recording, each sub-step's pass overwrites the last: the one after the
  // soil's pass is the step's (the cap force's).
  if (recording_) recordRootContacts();
  w_.root_stats = w_.root_contacts.forces(*w_.root, w_.particles, w_.fast_f, w_.fast_t);
}

void Simulation::kickFast(double h) {
  w_.root->kickSlow(h);
  for (int i : w_.root_contacts.particles()) {
    w_.particles.v.col(i) += h * w_.particles.inv_mass[i] * w_.fast_f.col(i);
    w_.particles.omega[i] += h * w_.particles.inv_inertia[i] * w_.fast_t[i];
  }
}

void Simulation::driftListed(double h) {
  for (int i : w_.root_contacts.particles()) {
    w_.particles.x.col(i) += h * w_.particles.v.col(i);
    w_.particles.theta[i] += h * w_.particles.omega[i];
  }
}

void Simulation::moveRespa() {
  const double h = dt_ / policy_.contact_substeps;
  fast_ids_ = w_.root_contacts.particles();
  const std::vector<int>& listed = fast_ids_;
  auto t0 = Clock::now();
  // Slow half kick of every particle and the drift of the unlisted ones: the
  // listed particles are put back, they drift in the sub-steps.
  fast_save_.resize(3 * listed.size());
  for (std::size_t k = 0; k < listed.size(); ++k) {
    fast_save_[3 * k] = w_.particles.x(0, listed[k]);
    fast_save_[3 * k + 1] = w_.particles.x(1, listed[k]);
    fast_save_[3 * k + 2] = w_.particles.theta[listed[k]];
  }
  integrateFirstHalf();
  for (std::size_t k = 0; k < listed.size(); ++k) {
    w_.particles.x(0, listed[k]) = fast_save_[3 * k];
    w_.particles.x(1, listed[k]) = fast_save_[3 * k + 1];
    w_.particles.theta[listed[k]] = fast_save_[3 * k + 2];
  }
  times_.integrate += since(t0);

  t0 = Clock::now();
  // The meristem grows with the sub-steps, so that its length keeps time with
  // the positions the fast forces see; an element that matures in them is
  // split off after the last one (the step pauses there for the growth rules).
  w_.new_element = false;
  const int n = policy_.contact_substeps;
  for (int s = 0; s < n; ++s) {
    kickFast(0.5 * h);
    driftListed(h);
    if (!w_.root->rigid()) w_.root->integrateJoints(h, policy_.joint_substeps);
    w_.new_element = w_.root->elongate(h) || w_.new_element;
    if (s + 1 == n) break;  // the last fast forces come after the slow ones
    rootFastForces();
    w_.root_contacts.commitHistories();  // the next sub-step's springs start from these
    kickFast(0.5 * h);
  }
  times_.root += since(t0);
}

void Simulation::settleRespa() {
  const double h = dt_ / policy_.contact_substeps;
  const std::vector<int>& listed = fast_ids_;
  auto t0 = Clock::now();
  updateNeighbors();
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
    v[0] = w_.particles.v(0, i);
    v[1] = w_.particles.v(1, i);
    v[2] = w_.particles.omega[i];
    w_.particles.v(0, i) = (w_.particles.x(0, i) - fast_save_[3 * k]) / dt_;
    w_.particles.v(1, i) = (w_.particles.x(1, i) - fast_save_[3 * k + 1]) / dt_;
    w_.particles.omega[i] = (w_.particles.theta[i] - fast_save_[3 * k + 2]) / dt_;
  }
  soilForces();
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const double* v = &fast_save_[3 * listed.size() + 3 * k];
    w_.particles.v(0, listed[k]) = v[0];
    w_.particles.v(1, listed[k]) = v[1];
    w_.particles.omega[listed[k]] = v[2];
  }
  rootFastForces();
  updateCapForce();
  commitHistories();  // the step's forces are final
  times_.forces += since(t0);

  t0 = Clock::now();
  kickFast(0.5 * h);
  integrateSecondHalf();
  times_.integrate += since(t0);
}

}  // namespace rhizodem
