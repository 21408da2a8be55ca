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
    : scene_(scene), p_(std::move(particles)), box_width_(box_width) {
  if (p_.size() == 0) throw ConfigError("particles.count: a scene needs at least one particle");
  if (!(box_width_ > 0.0)) throw ConfigError("box.width must be > 0");
  const EffectSet& e = scene_.effects;
  validateEffects(e, "effects");
  const ContactOptions& c = scene_.contact;
  r_min_ = p_.minRadius();
  coef_.kn = c.kn;
  coef_.kt = c.kn * c.kt_over_kn;
  coef_.inv_kt = 1.0 / coef_.kt;
  coef_.damp_n = e.has(Effect::Damping) ? 2.0 * c.alpha_n * std::sqrt(coef_.kn) : 0.0;
  coef_.damp_t =
      e.has(Effect::Damping) ? c.gamma_t_factor * 2.0 * c.alpha_n * std::sqrt(coef_.kt) : 0.0;
  coef_.mu = c.mu;
  coef_.mu_wall = c.mu_wall;
  coef_.fc = e.has(Effect::Cohesion) ? c.cohesion_mg * p_.meanMass() * scene_.gravity : 0.0;
  coef_.debond = e.has(Effect::Cohesion) ? c.debond_distance : 0.0;
  coef_.box_width = box_width_;
  stable_ = rhizodem::stableStep(p_.minMass(), coef_.kn, coef_.kt, c.alpha_n,
                                 e.has(Effect::Damping), e.has(Effect::Friction));
  dt_ = chooseTimeStep(stable_, scene_.time);
  coef_.dt = dt_;
  kernel_ = forceKernelFor(e);
  if (e.has(Effect::Gravity)) gravity_ = Eigen::Vector2d(0.0, -scene_.gravity);
  nl_.configure(scene_.neighbor.skin, coef_.debond, box_width_);
  computeForces();
}

Simulation::Simulation(const Scene& scene, Particles particles, double box_width, SavedSoil saved,
                       const std::string& what)
    : Simulation(scene, std::move(particles), box_width) {
  // The delegated constructor computed forces with empty histories; the
  // saved ones replace them so that the run continues exactly.
  const Eigen::Index n = static_cast<Eigen::Index>(p_.size());
  if (saved.f.cols() != n || saved.torque.size() != n)
    throw ConfigError(what + ": the saved forces are not one per particle");
  if (saved.step < 0) throw ConfigError(what + ": negative step count " + std::to_string(saved.step));
  p_.f = std::move(saved.f);
  p_.torque = std::move(saved.torque);
  if (!nl_.restoreHistories(saved.pairs, saved.walls))
    throw ConfigError(what + ": a pair history names particles that are not neighbors (corrupt sample)");
  step_ = saved.step;
}

void Simulation::stateChanged() {
  nl_.build(p_);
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
  const int gone = static_cast<int>(i), last = static_cast<int>(p_.size()) - 1;
  const auto renumber = [&](int k) { return k == last ? gone : k; };
  std::vector<PairHistory> pairs, walls;
  for (PairHistory h : nl_.pairHistories()) {
    if (h.i == gone || h.j == gone) continue;
    h.i = renumber(h.i);
    h.j = renumber(h.j);
    if (h.i > h.j) std::swap(h.i, h.j);
    pairs.push_back(h);
  }
  for (PairHistory h : nl_.wallHistories()) {
    if (h.i == gone) continue;
    h.i = renumber(h.i);
    walls.push_back(h);
  }
  p_.removeSwapLast(i);
  nl_.reset();
  nl_.build(p_);
  nl_.restoreHistories(pairs, walls);
  computeForces();
}

double Simulation::relaxationTime() const {
  return std::sqrt(p_.meanDiameter() / scene_.gravity);
}

void Simulation::computeForces() {
  updateNeighbors();
  // A force pass advances the tangential springs by δ̇_t·δt in the trial
  // histories only; outside a step nothing commits them, so only the steps
  // change the springs.
  recording_ = record_every_ > 0;
  if (recording_) recorded_ = RecordedContacts();
  forceStage();
  if (recording_) recorded_.step = step_;
  recording_ = false;
}

void Simulation::commitHistories() {
  nl_.commitHistories();
  if (root_) coupling_.commitHistories();
}

void Simulation::forceStage() {
  soilForces();
  if (root_) {
    if (policy_.respa) {
      rootFastForces();
    } else if (scene_.diagnostics.energy) {
      // The root's share of the disks' forces, kept apart for the budget.
      if (recording_) recordRootContacts();
      f_before_root_ = p_.f;
      t_before_root_ = p_.torque;
      root_stats_ = coupling_.forces(*root_, p_);
      fast_f_ = p_.f - f_before_root_;
      fast_t_ = p_.torque - t_before_root_;
    } else {
      if (recording_) recordRootContacts();
      root_stats_ = coupling_.forces(*root_, p_);
    }
    updateCapForce();
  }
}

void Simulation::soilForces() {
  p_.f.row(0) = gravity_.x() * p_.mass.transpose();
  p_.f.row(1) = gravity_.y() * p_.mass.transpose();
  p_.torque.setZero();
  if (recording_) {
    recorded_.soil.clear();
    reportSoilContacts(p_, nl_, coef_, scene_.effects, true, recorded_.soil);
  }
  ForceStats s;
  kernel_(p_, nl_, coef_, s);
  last_ = s;
  counters_.friction_evals += s.friction_evals;
  counters_.cohesion_evals += s.cohesion_evals;
  counters_.contact_evals += s.pair_contacts + s.wall_contacts;
}

void Simulation::recordRootContacts() {
  recorded_.root.clear();
  coupling_.report(*root_, p_, true, recorded_.root);
}

void Simulation::integrateFirstHalf() {
  const Eigen::Index n = static_cast<Eigen::Index>(p_.size());
  const double h = 0.5 * dt_, dt = dt_;
  double* __restrict x = p_.x.data();
  double* __restrict v = p_.v.data();
  const double* __restrict f = p_.f.data();
  const double* __restrict im = p_.inv_mass.data();
  double* __restrict th = p_.theta.data();
  double* __restrict w = p_.omega.data();
  const double* __restrict tq = p_.torque.data();
  const double* __restrict ii = p_.inv_inertia.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    v[2 * i] += h * f[2 * i] * im[i];
    v[2 * i + 1] += h * f[2 * i + 1] * im[i];
    x[2 * i] += dt * v[2 * i];
    x[2 * i + 1] += dt * v[2 * i + 1];
    w[i] += h * tq[i] * ii[i];
    th[i] += dt * w[i];
  }
}

void Simulation::integrateSecondHalf() {
  const Eigen::Index n = static_cast<Eigen::Index>(p_.size());
  const double h = 0.5 * dt_;
  double* __restrict v = p_.v.data();
  const double* __restrict f = p_.f.data();
  const double* __restrict im = p_.inv_mass.data();
  double* __restrict w = p_.omega.data();
  const double* __restrict tq = p_.torque.data();
  const double* __restrict ii = p_.inv_inertia.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    v[2 * i] += h * f[2 * i] * im[i];
    v[2 * i + 1] += h * f[2 * i + 1] * im[i];
    w[i] += h * tq[i] * ii[i];
  }
}

bool Simulation::updateNeighbors() {
  const bool rebuild = nl_.needsRebuild(p_, step_);
  if (rebuild) nl_.build(p_);
  if (root_) coupling_.update(*root_, p_, nl_, rebuild);
  return rebuild;
}

StepEvents Simulation::step() {
  if (awaiting_)
    throw std::logic_error("Simulation::step: the growth request of step " +
                           std::to_string(awaiting_->step) + " is not answered (answerGrowth)");
  if (scene_.diagnostics.energy && !ledger_.started()) ledger_.start(energyNow());
  recording_ = record_every_ > 0 && (step_ + 1) % record_every_ == 0;
  if (recording_) recorded_ = RecordedContacts();
  if (root_ && policy_.respa)
    moveRespa();
  else
    moveStage();
  if (new_element_) return awaitGrowth(GrowthRequest::Kind::Mature);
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
  root_->mature(c);
  times_.root += since(t0);
  return endStep();
}

StepEvents Simulation::awaitGrowth(GrowthRequest::Kind kind) {
  awaiting_ = growthRequest(*root_, kind);
  StepEvents e;
  e.growth = awaiting_;
  return e;
}

GrowthRequest Simulation::growthRequest(const Root& root, GrowthRequest::Kind kind) const {
  GrowthRequest r = root.request(kind, step_);
  r.mean_diameter = p_.meanDiameter();
  r.relaxation_time = relaxationTime();
  return r;
}

StepEvents Simulation::endStep() {
  if (root_ && policy_.respa)
    settleRespa();
  else
    settleStage();
  ++step_;
  if (recording_) recorded_.step = step_;
  recording_ = false;
  checkStability();
  if (scene_.diagnostics.energy) {
    const double c0 = threadCpu();
    ledger_.add(energyNow(), dt_);
    times_.energy += threadCpu() - c0;
  }
  StepEvents e;
  e.stepped = true;
  if (root_) {
    // The forces were computed at the new positions: they belong to the new step.
    cap_.step = step_;
    cap_.time = time();
    e.new_element = new_element_;
    e.record_due = step_ % scene_.root.record_interval == 0;
  }
  return e;
}

void Simulation::moveStage() {
  auto t0 = Clock::now();
  integrateFirstHalf();
  times_.integrate += since(t0);

  if (root_) {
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
  if (root_) root_->kickSlow(0.5 * dt_);
  times_.integrate += since(t0);
}

void Simulation::checkStability() const {
  const double overlap = -last_.min_gap / r_min_;
  if (overlap > scene_.diagnostics.max_overlap) {
    std::ostringstream os;
    os << "unstable run: at step " << step_ << " (t = " << time() << " s) the overlap of particle "
       << last_.worst_i << " with " << last_.worst_j.describe() << " is " << overlap << " R_min, above diagnostics.max_overlap = "
       << scene_.diagnostics.max_overlap
       << " (K_n too soft for the load, or δt too large: δt = " << dt_
       << " s, stable bound " << stable_.bound << " s)";
    throw SimulationError(os.str());
  }
  if (root_) checkRootStability();
}

void Simulation::failNonFinite() const {
  const auto check = [this](const Eigen::Ref<const Eigen::MatrixXd>& m, const char* what) {
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = 0; r < m.rows(); ++r)
        if (!std::isfinite(m(r, c))) {
          std::ostringstream os;
          os << "unstable run: non-finite " << what << " of particle " << c << " at step "
             << step_ << " (t = " << time() << " s, δt = " << dt_ << " s, stable bound "
             << stable_.bound << " s)";
          throw SimulationError(os.str());
        }
  };
  check(p_.x, "position");
  check(p_.v, "velocity");
  check(p_.f, "force");
  check(p_.omega.transpose(), "spin");
  check(p_.theta.transpose(), "rotation");
  throw SimulationError("unstable run: non-finite kinetic energy at step " +
                        std::to_string(step_));
}

void Simulation::run(std::int64_t steps) {
  const int interval = std::max(1, scene_.diagnostics.interval);
  for (std::int64_t k = 0; k < steps; ++k) {
    if (step().growth)
      throw std::logic_error("Simulation::run: the root asks for its growth rules; a root run "
                             "needs a driver that answers them (runGrowth, growth.h)");
    if (step_ % interval == 0) {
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
  s.step = step_;
  s.x = p_.x;
  s.v = p_.v;
  s.f = p_.f;
  s.theta = p_.theta;
  s.omega = p_.omega;
  s.torque = p_.torque;
  s.neighbors = nl_.state();
  s.last = last_;
  s.counters = counters_;
  s.times = times_;
  s.has_root = root_.has_value();
  if (root_) {
    s.root = root_->state();
    s.coupling = coupling_.state();
    s.root_stats = root_stats_;
    s.cap = cap_;
    s.fast_f = fast_f_;
    s.fast_t = fast_t_;
    s.new_element = new_element_;
  }
  s.ledger = ledger_.state();
  return s;
}

void Simulation::restoreState(State s, const std::string& what) {
  const Eigen::Index n = static_cast<Eigen::Index>(p_.size());
  if (s.x.cols() != n || s.v.cols() != n || s.f.cols() != n || s.theta.size() != n ||
      s.omega.size() != n || s.torque.size() != n)
    throw ConfigError(what + ": the state holds " + std::to_string(s.x.cols()) +
                      " particles, this run has " + std::to_string(n));
  if (s.has_root != root_.has_value())
    throw ConfigError(what + ": the state is of a run " + (s.has_root ? "with" : "without") +
                      " a root, this run has " + (root_ ? "one" : "none"));
  if (s.step < 0) throw ConfigError(what + ": negative step count " + std::to_string(s.step));
  if (root_) {
    const bool sized = s.fast_f.cols() == 0 || (s.fast_f.cols() == n && s.fast_t.size() == n);
    if (!sized) throw ConfigError(what + ": the root's forces on the disks are not one per particle");
    const std::size_t bodies = s.root.bodies.size();
    root_->setState(std::move(s.root), what);
    coupling_.setState(std::move(s.coupling), bodies, p_.size(), what);
    root_stats_ = s.root_stats;
    cap_ = s.cap;
    fast_f_ = std::move(s.fast_f);
    fast_t_ = std::move(s.fast_t);
    new_element_ = s.new_element;
  }
  nl_.setState(std::move(s.neighbors), p_.size(), what);
  step_ = s.step;
  p_.x = std::move(s.x);
  p_.v = std::move(s.v);
  p_.f = std::move(s.f);
  p_.theta = std::move(s.theta);
  p_.omega = std::move(s.omega);
  p_.torque = std::move(s.torque);
  last_ = s.last;
  counters_ = s.counters;
  times_ = s.times;
  ledger_.setState(s.ledger);
}

EnergySnapshot Simulation::energyNow() const {
  RootLoad load;
  if (root_) {
    load.force = &fast_f_;
    load.torque = &fast_t_;
    if (policy_.respa) load.ids = &coupling_.particles();
  }
  return energySnapshot(p_, nl_, coef_, scene_.effects, gravity_, load);
}

Diagnostics Simulation::diagnostics() const {
  Diagnostics d;
  const Eigen::Index n = static_cast<Eigen::Index>(p_.size());
  d.step = step_;
  d.time = time();
  d.particles = static_cast<int>(n);
  double ke = 0, speed = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double v2 = p_.v.col(i).squaredNorm();
    ke += 0.5 * p_.mass[i] * v2 + 0.25 * p_.mass[i] * p_.radius[i] * p_.radius[i] *
                                      p_.omega[i] * p_.omega[i];
    speed += std::sqrt(v2);
  }
  d.kinetic_energy = ke;
  const double g = scene_.gravity > 0 ? scene_.gravity : 9.81;
  d.mean_speed_ratio = n ? speed / n / std::sqrt(g * p_.meanDiameter()) : 0.0;
  d.max_overlap_ratio = -last_.min_gap / r_min_;
  d.contacts = last_.pair_contacts;
  d.wall_contacts = last_.wall_contacts;
  d.coordination = n ? (2.0 * last_.pair_contacts + last_.wall_contacts) / n : 0.0;
  const Window w = measurementWindow(
      p_, box_width_, scene_.diagnostics.window_margin_d * p_.meanDiameter());
  d.packing_fraction = packingFraction(p_, w);
  d.neighbor_builds = nl_.builds;
  d.dangerous_builds = nl_.dangerous_builds;
  return d;
}

}  // namespace rhizodem
