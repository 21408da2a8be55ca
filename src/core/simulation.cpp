#include "rhizodem/core/simulation.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <sstream>
#include <stdexcept>

#include "rhizodem/core/body_id.h"
#include "rhizodem/core/contact_report.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/core/packing.h"

namespace rhizodem {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU seconds of the calling thread (a shared machine's wall clock would
// charge the budget for other processes' time).
double threadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

Simulation::Simulation(const Scene& scene, Particles particles, double box_width)
    : scene_(scene), box_width_(box_width) {
  w_.particles = std::move(particles);
  if (w_.particles.size() == 0) throw ConfigError("particles.count: a scene needs at least one particle");
  if (!(box_width_ > 0.0)) throw ConfigError("box.width must be > 0");
  const EffectSet& e = scene_.effects;
  validateEffects(e, "effects");
  const ContactOptions& c = scene_.contact;
  r_min_ = w_.particles.minRadius();
  coef_.kn = c.kn;
  coef_.kt = c.kn * c.kt_over_kn;
  coef_.inv_kt = 1.0 / coef_.kt;
  coef_.damp_n = e.has(Effect::Damping) ? 2.0 * c.alpha_n * std::sqrt(coef_.kn) : 0.0;
  coef_.damp_t =
      e.has(Effect::Damping) ? c.gamma_t_factor * 2.0 * c.alpha_n * std::sqrt(coef_.kt) : 0.0;
  coef_.mu = c.mu;
  coef_.mu_wall = c.mu_wall;
  coef_.fc = e.has(Effect::Cohesion) ? c.cohesion_mg * w_.particles.meanMass() * scene_.gravity : 0.0;
  coef_.debond = e.has(Effect::Cohesion) ? c.debond_distance : 0.0;
  coef_.box_width = box_width_;
  stable_ = rhizodem::stableStep(w_.particles.minMass(), coef_.kn, coef_.kt, c.alpha_n,
                                 e.has(Effect::Damping), e.has(Effect::Friction));
  dt_ = chooseTimeStep(stable_, scene_.time);
  coef_.dt = dt_;
  kernel_ = forceKernelFor(e);
  if (e.has(Effect::Gravity)) gravity_ = Eigen::Vector2d(0.0, -scene_.gravity);
  w_.contacts.configure(scene_.neighbor.skin, coef_.debond, box_width_);
  computeForces();
}

Simulation::Simulation(const Scene& scene, Particles particles, double box_width, SavedSoil saved,
                       const std::string& what)
    : Simulation(scene, std::move(particles), box_width) {
  // The delegated constructor computed forces with empty histories; the
  // saved ones replace them so that the run continues exactly.
  const Eigen::Index n = static_cast<Eigen::Index>(w_.particles.size());
  if (saved.f.cols() != n || saved.torque.size() != n)
    throw ConfigError(what + ": the saved forces are not one per particle");
  if (saved.step < 0) throw ConfigError(what + ": negative step count " + std::to_string(saved.step));
  w_.particles.f = std::move(saved.f);
  w_.particles.torque = std::move(saved.torque);
  if (!w_.contacts.restoreHistories(saved.pairs, saved.walls))
    throw ConfigError(what + ": a pair history names particles that are not neighbors (corrupt sample)");
  w_.step = saved.step;
}

void Simulation::stateChanged() {
  w_.contacts.build(w_.particles);
  computeForces();
}

void Simulation::setFriction(double mu, double mu_wall) {
  coef_.mu = mu;
  coef_.mu_wall = mu_wall;
  scene_.contact.mu = mu;
  scene_.contact.mu_wall = mu_wall;
}

void Simulation::removeParticle(std::size_t i) {
  // Keep every other contact's spring: the last particle takes index i, so
  // its pairs are renumbered (δ_t does not depend on the pair's order).
  const int gone = static_cast<int>(i), last = static_cast<int>(w_.particles.size()) - 1;
  const auto renumber = [&](int k) { return k == last ? gone : k; };
  std::vector<PairHistory> pairs, walls;
  for (PairHistory h : w_.contacts.pairHistories()) {
    if (h.i == gone || h.j == gone) continue;
    h.i = renumber(h.i);
    h.j = renumber(h.j);
    if (h.i > h.j) std::swap(h.i, h.j);
    pairs.push_back(h);
  }
  for (PairHistory h : w_.contacts.wallHistories()) {
    if (h.i == gone) continue;
    h.i = renumber(h.i);
    walls.push_back(h);
  }
  w_.particles.removeSwapLast(i);
  w_.contacts.reset();
  w_.contacts.build(w_.particles);
  w_.contacts.restoreHistories(pairs, walls);
  computeForces();
}

double Simulation::relaxationTime() const {
  return std::sqrt(w_.particles.meanDiameter() / scene_.gravity);
}

void Simulation::computeForces() {
  updateNeighbors();
  // A force pass advances the tangential springs by δ̇_t·δt in the trial
  // histories only; outside a step nothing commits them, so only the steps
  // change the springs.
  recording_ = record_every_ > 0;
  if (recording_) recorded_ = RecordedContacts();
  forceStage();
  if (recording_) recorded_.step = w_.step;
  recording_ = false;
}

void Simulation::commitHistories() {
  w_.contacts.commitHistories();
  if (w_.root) w_.root_contacts.commitHistories();
}

void Simulation::forceStage() {
  soilForces();
  if (w_.root) {
    if (policy_.respa) {
      rootFastForces();
    } else if (scene_.diagnostics.energy) {
      // The root's share of the disks' forces, kept apart for the budget.
      if (recording_) recordRootContacts();
      f_before_root_ = w_.particles.f;
      t_before_root_ = w_.particles.torque;
      w_.root_stats = w_.root_contacts.forces(*w_.root, w_.particles);
      w_.fast_f = w_.particles.f - f_before_root_;
      w_.fast_t = w_.particles.torque - t_before_root_;
    } else {
      if (recording_) recordRootContacts();
      w_.root_stats = w_.root_contacts.forces(*w_.root, w_.particles);
    }
    updateCapForce();
  }
}

void Simulation::soilForces() {
  // Gravity is where the sums of the force pass start (a plain loop: GCC
  // vectorizes it, Eigen's strided rows it did not).
  const Eigen::Index n = static_cast<Eigen::Index>(w_.particles.size());
  const double gx = gravity_.x(), gy = gravity_.y();
  double* __restrict f = w_.particles.f.data();
  const double* __restrict m = w_.particles.mass.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    f[2 * i] = gx * m[i];
    f[2 * i + 1] = gy * m[i];
  }
  w_.particles.torque.setZero();
  if (recording_) {
    recorded_.soil.clear();
    reportSoilContacts(w_.particles, w_.contacts, coef_, scene_.effects, true, recorded_.soil);
  }
  ForceStats s;
  kernel_(w_.particles, w_.contacts, coef_, s);
  w_.last = s;
  w_.counters.friction_evals += s.friction_evals;
  w_.counters.cohesion_evals += s.cohesion_evals;
  w_.counters.contact_evals += s.pair_contacts + s.wall_contacts;
}

void Simulation::recordRootContacts() {
  recorded_.root.clear();
  w_.root_contacts.report(*w_.root, w_.particles, true, recorded_.root);
}

void Simulation::integrateFirstHalf() {
  const Eigen::Index n = static_cast<Eigen::Index>(w_.particles.size());
  const double h = 0.5 * dt_, dt = dt_;
  double* __restrict x = w_.particles.x.data();
  double* __restrict v = w_.particles.v.data();
  const double* __restrict f = w_.particles.f.data();
  const double* __restrict im = w_.particles.inv_mass.data();
  double* __restrict th = w_.particles.theta.data();
  double* __restrict w = w_.particles.omega.data();
  const double* __restrict tq = w_.particles.torque.data();
  const double* __restrict ii = w_.particles.inv_inertia.data();
  // Translation and rotation in two loops: apart, each vectorizes (together
  // the 2×N columns and the N-vectors kept GCC from it). The same operations.
  for (Eigen::Index i = 0; i < n; ++i) {
    v[2 * i] += h * f[2 * i] * im[i];
    v[2 * i + 1] += h * f[2 * i + 1] * im[i];
    x[2 * i] += dt * v[2 * i];
    x[2 * i + 1] += dt * v[2 * i + 1];
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    w[i] += h * tq[i] * ii[i];
    th[i] += dt * w[i];
  }
}

void Simulation::integrateSecondHalf() {
  const Eigen::Index n = static_cast<Eigen::Index>(w_.particles.size());
  const double h = 0.5 * dt_;
  double* __restrict v = w_.particles.v.data();
  const double* __restrict f = w_.particles.f.data();
  const double* __restrict im = w_.particles.inv_mass.data();
  double* __restrict w = w_.particles.omega.data();
  const double* __restrict tq = w_.particles.torque.data();
  const double* __restrict ii = w_.particles.inv_inertia.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    v[2 * i] += h * f[2 * i] * im[i];
    v[2 * i + 1] += h * f[2 * i + 1] * im[i];
  }
  for (Eigen::Index i = 0; i < n; ++i) w[i] += h * tq[i] * ii[i];
}

bool Simulation::updateNeighbors() {
  const bool rebuild = w_.contacts.update(w_.particles, w_.step);
  if (w_.root) w_.root_contacts.update(*w_.root, w_.particles, w_.contacts, rebuild);
  return rebuild;
}

StepEvents Simulation::step() {
  if (awaiting_)
    throw std::logic_error("Simulation::step: the growth request of step " +
                           std::to_string(awaiting_->step) + " is not answered (answerGrowth)");
  if (scene_.diagnostics.energy && !w_.ledger.started()) w_.ledger.start(energyNow());
  recording_ = record_every_ > 0 && (w_.step + 1) % record_every_ == 0;
  if (recording_) recorded_ = RecordedContacts();
  if (w_.root && policy_.respa)
    moveRespa();
  else
    moveStage();
  if (w_.new_element) return awaitGrowth(GrowthRequest::Kind::Mature);
  return endStep();
}

StepEvents Simulation::answerGrowth(const GrowthCommand& c) {
  if (!awaiting_) throw std::logic_error("Simulation::answerGrowth: no growth request is open");
  if (c.step != awaiting_->step)
    throw ConfigError("growth command for step " + std::to_string(c.step) +
                      " answers the request of step " + std::to_string(awaiting_->step));
  const GrowthRequest::Kind kind = awaiting_->kind;
  awaiting_.reset();
  if (kind == GrowthRequest::Kind::Start) {
    finishPlanting(c);
    return {};
  }
  const auto t0 = Clock::now();
  w_.root->mature(c);
  times_.root += since(t0);
  return endStep();
}

StepEvents Simulation::awaitGrowth(GrowthRequest::Kind kind) {
  awaiting_ = growthRequest(*w_.root, kind);
  StepEvents e;
  e.growth = awaiting_;
  return e;
}

GrowthRequest Simulation::growthRequest(const Root& root, GrowthRequest::Kind kind) const {
  GrowthRequest r = root.request(kind, w_.step);
  r.mean_diameter = w_.particles.meanDiameter();
  r.relaxation_time = relaxationTime();
  return r;
}

StepEvents Simulation::endStep() {
  if (w_.root && policy_.respa)
    settleRespa();
  else
    settleStage();
  ++w_.step;
  if (recording_) recorded_.step = w_.step;
  recording_ = false;
  checkStability();
  if (scene_.diagnostics.energy) {
    const double c0 = threadCpu();
    w_.ledger.add(energyNow(), dt_);
    times_.energy += threadCpu() - c0;
  }
  StepEvents e;
  e.stepped = true;
  if (w_.root) {
    // The forces were computed at the new positions: they belong to the new step.
    w_.cap.step = w_.step;
    w_.cap.time = time();
    e.new_element = w_.new_element;
    e.record_due = w_.step % scene_.root.record_interval == 0;
  }
  return e;
}

void Simulation::moveStage() {
  auto t0 = Clock::now();
  integrateFirstHalf();
  times_.integrate += since(t0);

  if (w_.root) {
    t0 = Clock::now();
    rootMotionStage();
    times_.root += since(t0);
  }
}

void Simulation::settleStage() {
  auto t0 = Clock::now();
  updateNeighbors();
  times_.neighbors += since(t0);

  t0 = Clock::now();
  forceStage();
  commitHistories();  // the step's forces are final
  times_.forces += since(t0);

  t0 = Clock::now();
  integrateSecondHalf();
  if (w_.root) w_.root->kickSlow(0.5 * dt_);
  times_.integrate += since(t0);
}

void Simulation::checkStability() const {
  const double overlap = -w_.last.min_gap / r_min_;
  if (overlap > scene_.diagnostics.max_overlap) {
    std::ostringstream os;
    os << "unstable run: at step " << w_.step << " (t = " << time() << " s) the overlap of particle "
       << w_.last.worst_i << " with " << w_.last.worst_j.describe() << " is " << overlap << " R_min, above diagnostics.max_overlap = "
       << scene_.diagnostics.max_overlap
       << " (K_n too soft for the load, or δt too large: δt = " << dt_
       << " s, stable bound " << stable_.bound << " s)";
    throw SimulationError(os.str());
  }
  if (w_.root) checkRootStability();
}

void Simulation::failNonFinite() const {
  const auto check = [this](const Eigen::Ref<const Eigen::MatrixXd>& m, const char* what) {
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = 0; r < m.rows(); ++r)
        if (!std::isfinite(m(r, c))) {
          std::ostringstream os;
          os << "unstable run: non-finite " << what << " of particle " << c << " at step "
             << w_.step << " (t = " << time() << " s, δt = " << dt_ << " s, stable bound "
             << stable_.bound << " s)";
          throw SimulationError(os.str());
        }
  };
  check(w_.particles.x, "position");
  check(w_.particles.v, "velocity");
  check(w_.particles.f, "force");
  check(w_.particles.omega.transpose(), "spin");
  check(w_.particles.theta.transpose(), "rotation");
  throw SimulationError("unstable run: non-finite kinetic energy at step " +
                        std::to_string(w_.step));
}

void Simulation::run(std::int64_t steps) {
  const int interval = std::max(1, scene_.diagnostics.interval);
  for (std::int64_t k = 0; k < steps; ++k) {
    if (step().growth)
      throw std::logic_error("Simulation::run: the root asks for its growth rules; a root run "
                             "needs a driver that answers them (runGrowth, growth.h)");
    if (w_.step % interval == 0) {
      const Diagnostics d = diagnostics();
      if (!std::isfinite(d.kinetic_energy)) failNonFinite();
      if (observer_) observer_(d);
    }
  }
}

Simulation::State Simulation::state() const {
  if (awaiting_)
    throw std::logic_error("Simulation::state: a step is paused for the growth request of step " +
                           std::to_string(awaiting_->step) + " (a state is taken between steps)");
  State s;
  static_cast<WorldState&>(s) = w_.save();
  s.times = times_;
  return s;
}

void Simulation::restoreState(State s, const std::string& what) {
  const StageTimes times = s.times;
  w_.restore(std::move(static_cast<WorldState&>(s)), what);
  times_ = times;
}

EnergySnapshot Simulation::energyNow() const {
  RootLoad load;
  if (w_.root) {
    load.force = &w_.fast_f;
    load.torque = &w_.fast_t;
    if (policy_.respa) load.ids = &w_.root_contacts.particles();
  }
  return energySnapshot(w_.particles, w_.contacts, coef_, scene_.effects, gravity_, load);
}

Diagnostics Simulation::diagnostics() const {
  Diagnostics d;
  const Eigen::Index n = static_cast<Eigen::Index>(w_.particles.size());
  d.step = w_.step;
  d.time = time();
  d.particles = static_cast<int>(n);
  double ke = 0, speed = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double v2 = w_.particles.v.col(i).squaredNorm();
    ke += 0.5 * w_.particles.mass[i] * v2 + 0.25 * w_.particles.mass[i] * w_.particles.radius[i] * w_.particles.radius[i] *
                                      w_.particles.omega[i] * w_.particles.omega[i];
    speed += std::sqrt(v2);
  }
  d.kinetic_energy = ke;
  const double g = scene_.gravity > 0 ? scene_.gravity : 9.81;
  d.mean_speed_ratio = n ? speed / n / std::sqrt(g * w_.particles.meanDiameter()) : 0.0;
  d.max_overlap_ratio = -w_.last.min_gap / r_min_;
  d.contacts = w_.last.pair_contacts;
  d.wall_contacts = w_.last.wall_contacts;
  d.coordination = n ? (2.0 * w_.last.pair_contacts + w_.last.wall_contacts) / n : 0.0;
  const Window w = measurementWindow(
      w_.particles, box_width_, scene_.diagnostics.window_margin_d * w_.particles.meanDiameter());
  d.packing_fraction = packingFraction(w_.particles, w);
  d.neighbor_builds = w_.contacts.builds;
  d.dangerous_builds = w_.contacts.dangerous_builds;
  return d;
}

}  // namespace rhizodem
