#include "rhizodem/core/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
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

// `Kicks` half kicks of velocity Verlet with the disks' forces (1: a step's
// first; 2: the last step's second, then the next step's first, in one pass),
// then the drift by dt. Translation and rotation in two loops: apart, each
// vectorizes (together the 2×N columns and the N-vectors kept GCC from it).
// Returns how far a disk drifted at most (dt·max|v|; NaN if a velocity is not
// finite: the sum keeps a NaN or an overflow, a largest value need not).
template <int Kicks>
double kickDrift(Particles& p, double dt) {
  const Eigen::Index n = static_cast<Eigen::Index>(p.size());
  const double h = 0.5 * dt;
  double* __restrict x = p.x.data();
  double* __restrict v = p.v.data();
  const double* __restrict f = p.f.data();
  const double* __restrict im = p.inv_mass.data();
  double* __restrict th = p.theta.data();
  double* __restrict om = p.omega.data();
  const double* __restrict tq = p.torque.data();
  const double* __restrict ii = p.inv_inertia.data();
  double v2_sum = 0.0, v2_max = 0.0;
#pragma omp simd reduction(+ : v2_sum) reduction(max : v2_max)
  for (Eigen::Index i = 0; i < n; ++i) {
    double vx = v[2 * i], vy = v[2 * i + 1];
    for (int k = 0; k < Kicks; ++k) {
      vx += h * f[2 * i] * im[i];
      vy += h * f[2 * i + 1] * im[i];
    }
    v[2 * i] = vx;
    v[2 * i + 1] = vy;
    x[2 * i] += dt * vx;
    x[2 * i + 1] += dt * vy;
    const double v2 = vx * vx + vy * vy;
    v2_sum += v2;
    v2_max = std::max(v2_max, v2);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    double o = om[i];
    for (int k = 0; k < Kicks; ++k) o += h * tq[i] * ii[i];
    om[i] = o;
    th[i] += dt * o;
  }
  return std::isfinite(v2_sum) ? dt * std::sqrt(v2_max) : std::numeric_limits<double>::quiet_NaN();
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

void Simulation::edit(const std::function<void(Particles&, Root*)>& change) {
  if (planting_)
    throw std::logic_error("Simulation::edit: the root planted at step " +
                           std::to_string(planting_->step) + " is not answered (answerGrowth)");
  const std::size_t n = w_.particles.size();
  Particles before = w_.particles;
  change(w_.particles, w_.root ? &*w_.root : nullptr);
  if (w_.particles.size() != n) {
    const std::size_t made = w_.particles.size();
    w_.particles = std::move(before);
    throw std::invalid_argument("Simulation::edit: the change made " + std::to_string(n) +
                                " disks " + std::to_string(made) +
                                " (undone); disks are removed by removeParticle");
  }
  w_.contacts.build(w_.particles);
  if (w_.root) w_.root_contacts.build(*w_.root, w_.particles, w_.contacts);
  computeForces();
}

void Simulation::setFriction(double mu, double mu_wall) {
  coef_.mu = mu;
  coef_.mu_wall = mu_wall;
  scene_.contact.mu = mu;
  scene_.contact.mu_wall = mu_wall;
}

void Simulation::removeParticle(std::size_t i) {
  // Keep every other contact's spring: the last particle takes index i.
  const int gone = static_cast<int>(i), last = static_cast<int>(w_.particles.size()) - 1;
  std::vector<int> renumber(w_.particles.size());
  for (int k = 0; k <= last; ++k) renumber[k] = k == gone ? -1 : (k == last ? gone : k);
  Particles next = w_.particles;
  next.removeSwapLast(i);
  carrySpringsOver(std::move(next), renumber);
}

void Simulation::sortIntoStrips() {
  if (w_.root) throw std::logic_error("Simulation::sortIntoStrips: not with a root");
  const Particles& p = w_.particles;
  const int n = static_cast<int>(p.size());
  const double strip = 2.0 * p.maxRadius() + w_.contacts.reach();
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  const auto row = [&](int i) { return std::floor(p.x(1, i) / strip); };
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double ra = row(a), rb = row(b);
    if (ra != rb) return ra < rb;
    if (p.x(0, a) != p.x(0, b)) return p.x(0, a) < p.x(0, b);
    return a < b;
  });
  std::vector<int> renumber(n);
  for (int k = 0; k < n; ++k) renumber[order[k]] = k;
  Particles next = p.permuted(order);
  const Eigen::Matrix2Xd f = next.f;
  const Eigen::VectorXd torque = next.torque;
  carrySpringsOver(std::move(next), renumber);
  // Only the numbering changed: the forces the next step starts from are the
  // last step's (a pass now would advance the springs' trial once more).
  w_.particles.f = f;
  w_.particles.torque = torque;
}

void Simulation::carrySpringsOver(Particles next, const std::vector<int>& renumber) {
  // δ_t does not depend on the pair's order: a pair renumbered j < i swaps.
  std::vector<PairHistory> pairs, walls;
  for (PairHistory h : w_.contacts.pairHistories()) {
    if (renumber[h.i] < 0 || renumber[h.j] < 0) continue;
    h.i = renumber[h.i];
    h.j = renumber[h.j];
    if (h.i > h.j) std::swap(h.i, h.j);
    pairs.push_back(h);
  }
  for (PairHistory h : w_.contacts.wallHistories()) {
    if (renumber[h.i] < 0) continue;
    h.i = renumber[h.i];
    walls.push_back(h);
  }
  w_.particles = std::move(next);
  w_.contacts.reset();
  w_.contacts.build(w_.particles);
  w_.contacts.restoreHistories(pairs, walls);
  computeForces();
}

double Simulation::relaxationTime() const {
  return std::sqrt(w_.particles.meanDiameter() / scene_.gravity);
}

void Simulation::computeForces() {
  updateNeighbors(w_, true);
  // A force pass advances the tangential springs by δ̇_t·δt in the trial
  // histories only; outside a step nothing commits them, so only the steps
  // change the springs.
  recording_ = record_every_ > 0;
  if (recording_) recorded_ = RecordedContacts();
  forceStage(w_);
  if (recording_) recorded_.step = w_.step;
  recording_ = false;
}

void Simulation::commitHistories(World& w) {
  w.contacts.commitHistories();
  if (w.root) w.root_contacts.commitHistories();
}

void Simulation::forceStage(World& w) {
  soilForces(w);
  if (w.root) {
    if (policy_.respa) {
      rootFastForces(w);
    } else if (scene_.diagnostics.energy) {
      // The root's share of the disks' forces, kept apart for the budget.
      if (recording_) recordRootContacts(w);
      f_before_root_ = w.particles.f;
      t_before_root_ = w.particles.torque;
      w.root_stats = w.root_contacts.forces(*w.root, w.particles);
      w.fast_f = w.particles.f - f_before_root_;
      w.fast_t = w.particles.torque - t_before_root_;
    } else {
      if (recording_) recordRootContacts(w);
      w.root_stats = w.root_contacts.forces(*w.root, w.particles);
    }
    updateCapForce(w);
  }
}

void Simulation::soilForces(World& w) {
  // Gravity is where the sums of the force pass start (a plain loop: GCC
  // vectorizes it, Eigen's strided rows it did not).
  const Eigen::Index n = static_cast<Eigen::Index>(w.particles.size());
  const double gx = gravity_.x(), gy = gravity_.y();
  double* __restrict f = w.particles.f.data();
  const double* __restrict m = w.particles.mass.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    f[2 * i] = gx * m[i];
    f[2 * i + 1] = gy * m[i];
  }
  w.particles.torque.setZero();
  if (recording_) {
    recorded_.soil.clear();
    reportSoilContacts(w.particles, w.contacts, coef_, scene_.effects, true, recorded_.soil);
  }
  ForceStats s;
  kernel_(w.particles, w.contacts, coef_, s);
  w.last = s;
  w.counters.friction_evals += s.friction_evals;
  w.counters.cohesion_evals += s.cohesion_evals;
  w.counters.contact_evals += s.pair_contacts + s.wall_contacts;
}

void Simulation::recordRootContacts(const World& w) {
  recorded_.root.clear();
  w.root_contacts.report(*w.root, w.particles, true, recorded_.root);
}

double Simulation::integrateFirstHalf(World& w) { return kickDrift<1>(w.particles, dt_); }

void Simulation::integrateSecondHalf(World& w) {
  const Eigen::Index n = static_cast<Eigen::Index>(w.particles.size());
  const double h = 0.5 * dt_;
  double* __restrict v = w.particles.v.data();
  const double* __restrict f = w.particles.f.data();
  const double* __restrict im = w.particles.inv_mass.data();
  double* __restrict om = w.particles.omega.data();
  const double* __restrict tq = w.particles.torque.data();
  const double* __restrict ii = w.particles.inv_inertia.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    v[2 * i] += h * f[2 * i] * im[i];
    v[2 * i + 1] += h * f[2 * i + 1] * im[i];
  }
  for (Eigen::Index i = 0; i < n; ++i) om[i] += h * tq[i] * ii[i];
}

bool Simulation::updateNeighbors(World& w, bool whole) {
  const bool rebuild = whole || !scene_.neighbor.skip_checks
                           ? w.contacts.update(w.particles, w.step)
                           : w.contacts.update(w.particles, w.step, travel_);
  if (w.root) w.root_contacts.update(*w.root, w.particles, w.contacts, rebuild);
  return rebuild;
}

void Simulation::checkFits(const World& w, const char* who) const {
  if (&w == &w_) return;
  if (w.particles.size() != w_.particles.size() || w.root.has_value() != w_.root.has_value())
    throw std::invalid_argument(std::string(who) + ": the World has " +
                                std::to_string(w.particles.size()) + " particles and " +
                                (w.root ? "a root" : "no root") + ", this run's set-up " +
                                std::to_string(w_.particles.size()) + " and " +
                                (w_.root ? "a root" : "none"));
}

StepEvents Simulation::step(World& w) {
  if (planting_)
    throw std::logic_error("Simulation::step: the root planted at step " +
                           std::to_string(planting_->step) + " is not answered (answerGrowth)");
  checkFits(w, "Simulation::step");
  if (w.root && w.root->maturationDue()) {
    StepEvents e;
    e.growth = growthRequest(w, *w.root, GrowthRequest::Kind::Mature);
    return e;
  }
  return wholeStep(w, false);
}

StepEvents Simulation::answerGrowth(const GrowthCommand& c) {
  if (!planting_) return answerGrowth(w_, c);
  if (c.step != planting_->step)
    throw ConfigError("growth command for step " + std::to_string(c.step) +
                      " answers the request of step " + std::to_string(planting_->step));
  finishPlanting(c);
  planting_.reset();
  return {};
}

StepEvents Simulation::answerGrowth(World& w, const GrowthCommand& c) {
  if (planting_)
    throw std::logic_error("Simulation::answerGrowth: the root planted at step " +
                           std::to_string(planting_->step) + " is not answered yet");
  checkFits(w, "Simulation::answerGrowth");
  if (!w.root || !w.root->maturationDue())
    throw std::logic_error("Simulation::answerGrowth: no growth request is open");
  if (c.step != w.step)
    throw ConfigError("growth command for step " + std::to_string(c.step) +
                      " answers the request of step " + std::to_string(w.step));
  const auto t0 = Clock::now();
  w.root->mature(c);
  // The new body gets its pairs now: the root's sub-steps (time.root_respa)
  // use the list before the step's own update. A disk the new list adds was
  // beyond reach of the last pass, so its root force there was zero.
  const std::vector<int> before = w.root_contacts.particles();
  w.root_contacts.update(*w.root, w.particles, w.contacts, false);
  if (w.fast_f.cols() == static_cast<Eigen::Index>(w.particles.size())) {
    std::vector<char> was(w.particles.size(), 0);
    for (int i : before) was[i] = 1;
    for (int i : w.root_contacts.particles())
      if (!was[i]) {
        w.fast_f.col(i).setZero();
        w.fast_t[i] = 0.0;
      }
  }
  times_.root += since(t0);
  return wholeStep(w, true);
}

std::optional<GrowthRequest> Simulation::openGrowthRequest() const {
  if (planting_) return planting_;
  if (w_.root && w_.root->maturationDue())
    return growthRequest(w_, *w_.root, GrowthRequest::Kind::Mature);
  return std::nullopt;
}

StepEvents Simulation::wholeStep(World& w, bool matured) {
  if (scene_.diagnostics.energy && !w.ledger.started()) w.ledger.start(energyNow(w));
  recording_ = record_every_ > 0 && (w.step + 1) % record_every_ == 0;
  if (recording_) recorded_ = RecordedContacts();
  if (w.root && policy_.respa)
    moveRespa(w);
  else
    moveStage(w);
  StepEvents e = endStep(w);
  e.new_element = matured;
  return e;
}

GrowthRequest Simulation::growthRequest(const World& w, const Root& root, GrowthRequest::Kind kind) const {
  GrowthRequest r = root.request(kind, w.step);
  r.mean_diameter = w.particles.meanDiameter();
  r.relaxation_time = relaxationTime();
  return r;
}

StepEvents Simulation::endStep(World& w) {
  if (w.root && policy_.respa)
    settleRespa(w);
  else
    settleStage(w);
  ++w.step;
  if (recording_) recorded_.step = w.step;
  recording_ = false;
  checkStability(w);
  if (scene_.diagnostics.energy) {
    const double c0 = threadCpu();
    w.ledger.add(energyNow(w), dt_);
    times_.energy += threadCpu() - c0;
  }
  StepEvents e;
  e.stepped = true;
  if (w.root) {
    // The forces were computed at the new positions: they belong to the new step.
    w.cap.step = w.step;
    w.cap.time = timeOf(w);
    e.record_due = w.step % scene_.root.record_interval == 0;
  }
  return e;
}

void Simulation::moveStage(World& w) {
  auto t0 = Clock::now();
  travel_ = integrateFirstHalf(w);
  times_.integrate += since(t0);

  if (w.root) {
    t0 = Clock::now();
    rootMotionStage(w);
    times_.root += since(t0);
  }
}

void Simulation::settleStage(World& w) {
  auto t0 = Clock::now();
  updateNeighbors(w);
  times_.neighbors += since(t0);

  t0 = Clock::now();
  forceStage(w);
  commitHistories(w);  // the step's forces are final
  times_.forces += since(t0);

  t0 = Clock::now();
  integrateSecondHalf(w);
  if (w.root) w.root->kickSlow(0.5 * dt_);
  times_.integrate += since(t0);
}

void Simulation::checkStability(const World& w) const {
  const double overlap = -w.last.min_gap / r_min_;
  if (overlap > scene_.diagnostics.max_overlap) {
    std::ostringstream os;
    os << "unstable run: at step " << w.step << " (t = " << timeOf(w) << " s) the overlap of particle "
       << w.last.worst_i << " with " << w.last.worst_j.describe() << " is " << overlap << " R_min, above diagnostics.max_overlap = "
       << scene_.diagnostics.max_overlap
       << " (K_n too soft for the load, or δt too large: δt = " << dt_
       << " s, stable bound " << stable_.bound << " s)";
    throw SimulationError(os.str());
  }
  if (w.root) checkRootStability(w);
}

void Simulation::failNonFinite(const World& w) const {
  const auto check = [this, &w](const Eigen::Ref<const Eigen::MatrixXd>& m, const char* what) {
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = 0; r < m.rows(); ++r)
        if (!std::isfinite(m(r, c))) {
          std::ostringstream os;
          os << "unstable run: non-finite " << what << " of particle " << c << " at step "
             << w.step << " (t = " << timeOf(w) << " s, δt = " << dt_ << " s, stable bound "
             << stable_.bound << " s)";
          throw SimulationError(os.str());
        }
  };
  check(w.particles.x, "position");
  check(w.particles.v, "velocity");
  check(w.particles.f, "force");
  check(w.particles.omega.transpose(), "spin");
  check(w.particles.theta.transpose(), "rotation");
  throw SimulationError("unstable run: non-finite kinetic energy at step " +
                        std::to_string(w.step));
}

double Simulation::integrateBetweenSteps(World& w) { return kickDrift<2>(w.particles, dt_); }

void Simulation::steps(std::int64_t k) {
  if (w_.root || planting_ || scene_.diagnostics.energy || record_every_ > 0) {
    for (std::int64_t s = 0; s < k; ++s)
      if (step().growth)
        throw std::logic_error("Simulation::steps: the root asks for its growth rules; a root "
                               "run needs a driver that answers them (runGrowth, growth.h)");
    return;
  }
  if (k <= 0) return;
  World& w = w_;
  auto t0 = Clock::now();
  double travel = integrateFirstHalf(w);  // how far a disk drifted since the last check
  times_.integrate += since(t0);
  for (std::int64_t s = 0;; ++s) {
    t0 = Clock::now();
    if (scene_.neighbor.skip_checks)
      w.contacts.update(w.particles, w.step, travel);
    else
      w.contacts.update(w.particles, w.step);
    times_.neighbors += since(t0);
    t0 = Clock::now();
    forceStage(w);
    commitHistories(w);
    times_.forces += since(t0);
    ++w.step;
    t0 = Clock::now();
    if (s + 1 == k) {
      integrateSecondHalf(w);
      times_.integrate += since(t0);
      checkStability(w);
      return;
    }
    try {
      checkStability(w);
    } catch (...) {
      integrateSecondHalf(w);  // a stopped run ends with whole steps, as step() leaves it
      throw;
    }
    travel = integrateBetweenSteps(w);
    times_.integrate += since(t0);
  }
}

void Simulation::run(std::int64_t steps) {
  const int interval = std::max(1, scene_.diagnostics.interval);
  for (std::int64_t k = 0; k < steps;) {
    // As many steps at once as there are to the next diagnostics.
    const std::int64_t n = std::min<std::int64_t>(steps - k, interval - w_.step % interval);
    this->steps(n);
    k += n;
    if (w_.step % interval == 0) {
      const Diagnostics d = diagnostics();
      if (!std::isfinite(d.kinetic_energy)) failNonFinite(w_);
      if (observer_) observer_(d);
    }
  }
}

Simulation::State Simulation::state() const {
  if (planting_)
    throw std::logic_error("Simulation::state: the root planted at step " +
                           std::to_string(planting_->step) + " is not answered (answerGrowth)");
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

EnergySnapshot Simulation::energyNow(const World& w) const {
  RootLoad load;
  if (w.root) {
    load.force = &w.fast_f;
    load.torque = &w.fast_t;
    if (policy_.respa) load.ids = &w.root_contacts.particles();
  }
  return energySnapshot(w.particles, w.contacts, coef_, scene_.effects, gravity_, load);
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
