// The root stages of the step: RESPA sub-stepping of the stiff joints inside
// the soil step, growth, and the cap force (docs/MODEL.md §6.6, §7, §8.1).
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth_limits.h"
#include "rhizodem/core/simulation.h"

namespace rhizodem {

void Simulation::adoptRunScene(const Scene& run_scene) {
  const Scene merged = growScene(scene_, run_scene);
  scene_ = merged;
  validateEffects(scene_.effects, "effects");
  dt_ = chooseTimeStep(stable_, scene_.time);
  coef_.dt = dt_;
  w_.contacts.setSkin(scene_.neighbor.skin);
  w_.contacts.build(w_.particles);
  w_.step = 0;  // a new run, with its own δt: its clock starts at zero
  w_.ledger = EnergyLedger();  // and its own energy budget, from its first step
}

namespace {

// Height of the seed's centre when it rests on the disks under x.
double seedRestingHeight(const Particles& p, double x, double r) {
  double y = r;  // on the floor if nothing is below
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double reach = p.radius[i] + r, dx = p.x(0, i) - x;
    if (std::fabs(dx) < reach) y = std::max(y, p.x(1, i) + std::sqrt(reach * reach - dx * dx));
  }
  return y;
}

}  // namespace

Root Simulation::seededRoot(bool rigid, std::optional<Eigen::Vector2d> seed_at,
                            double& surface) const {
  if (!scene_.effects.has(Effect::Root))
    throw ConfigError("effects: a root needs effect 'root'; got [" + scene_.effects.describe() + "]");
  const RootOptions& o = scene_.root;
  const double d_gap = o.diameter / o.gap_ratio;
  if (d_gap / 2 >= r_min_)
    throw ConfigError("root.gap_ratio = " + std::to_string(o.gap_ratio) +
                      " gives d_gap/2 = " + std::to_string(d_gap / 2) +
                      " m, not less than the smallest particle radius " + std::to_string(r_min_) +
                      " m (the reduced radius R_p − d_gap/2 must stay > 0)");
  const double rr = o.diameter / 2;
  if (!seed_at && (o.seed_x * box_width_ < rr || o.seed_x * box_width_ > box_width_ - rr)) {
    std::ostringstream os;
    os << "root.seed_x = " << o.seed_x << " puts the seed (radius " << rr
       << " m) into a side wall of the " << box_width_ << " m wide box; allowed: "
       << rr / box_width_ << " <= root.seed_x <= " << 1 - rr / box_width_;
    throw ConfigError(os.str());
  }
  const Eigen::Vector2d seed =
      seed_at ? *seed_at
              : Eigen::Vector2d(o.seed_x * box_width_,
                                seedRestingHeight(w_.particles, o.seed_x * box_width_, rr));
  surface = seed.y() - rr;
  return Root(o, rigid, seed, coef_.kn, 0.0);
}

StepPolicy Simulation::rootStepPolicy(const Root& root) const {
  const RootOptions& o = scene_.root;
  const StableStep contact = rootContactStep(
      root.rigid() ? INFINITY : root.minMass(), w_.particles.minMass(), coef_.kn, scene_.contact.alpha_n,
      scene_.effects.has(Effect::Damping), scene_.effects.has(Effect::Friction));
  const StepPolicy policy =
      chooseStepPolicy(stable_, contact, root.jointStep(), o.substeps, o.contact_substeps,
                       tipAdvanceStepLimit(o, root.growthRate(), r_min_), scene_.time);
  checkGrowthLimits({o, root.rigid(), root.growthRate(), policy.dt, r_min_});
  return policy;
}

GrowthRequest Simulation::plantRoot(bool rigid, std::optional<Eigen::Vector2d> seed) {
  if (planting_)
    throw std::logic_error("Simulation::plantRoot: the root planted at step " +
                           std::to_string(planting_->step) + " is not answered (answerGrowth)");
  w_.root = seededRoot(rigid, seed, surface_);
  planting_ = growthRequest(w_, *w_.root, GrowthRequest::Kind::Start);
  return *planting_;
}

void Simulation::checkRoot(bool rigid, std::optional<Eigen::Vector2d> seed) const {
  double surface = 0;
  Root root = seededRoot(rigid, seed, surface);
  root.apply(GrowthRules(scene_.root).decide(growthRequest(w_, root, GrowthRequest::Kind::Start)));
  rootStepPolicy(root);
}

void Simulation::finishPlanting(const GrowthCommand& c) {
  w_.root->apply(c);
  const RootOptions& o = scene_.root;
  policy_ = rootStepPolicy(*w_.root);
  stable_ = policy_.outer;
  joint_ = policy_.inner;
  dt_ = policy_.dt;
  substeps_ = policy_.substeps;
  coef_.dt = dt_;
  w_.root_contacts.configure(coef_, scene_.effects, o.diameter / o.gap_ratio / 2, o.mu_cap, o.mu_mature,
                      scene_.neighbor.skin, Eigen::Vector2d(0.0, -scene_.gravity));
  if (policy_.respa) w_.root_contacts.setStep(dt_ / policy_.contact_substeps);
  w_.root_contacts.build(*w_.root, w_.particles, w_.contacts);
  computeForces();
}

// The root's part of the motion: slow half kick, joint sub-steps, growth
// (an element that reaches ℓ_g matures at the start of the next step).
void Simulation::rootMotionStage(World& w) {
  w.root->kickSlow(0.5 * dt_);
  if (!w.root->rigid()) w.root->integrateJoints(dt_, substeps_);
  w.root->elongate(dt_);
}

void Simulation::updateCapForce(World& w) {
  const RootBody& m = w.root->meristem();
  w.cap.step = w.step;
  w.cap.time = timeOf(w);
  w.cap.force = w.root_stats.cap_force;
  w.cap.axial = -w.root_stats.cap_force.dot(m.axis());
  w.cap.contacts = w.root_stats.cap_contacts;
  w.cap.tip = w.root->tip();
  w.cap.depth = surface_ - w.cap.tip.y();
  w.cap.elements = w.root->elements();
}

void Simulation::checkRootStability(const World& w) const {
  for (std::size_t b = 0; b < w.root->bodies.size(); ++b) {
    const RootBody& body = w.root->bodies[b];
    if (!body.c.allFinite() || !std::isfinite(body.alpha) || !body.v.allFinite() ||
        !std::isfinite(body.w)) {
      std::ostringstream os;
      os << "unstable run: non-finite state of root body " << b << " of " << w.root->elements()
         << " at step " << w.step << " (δt = " << dt_ << " s with " << substeps_
         << " joint sub-steps; joint bound " << joint_.bound << " s)";
      throw SimulationError(os.str());
    }
  }
  if (!w.root->rigid()) checkJoints(w);
  const double scale = std::min(r_min_, w.root->radius());
  const double overlap = -w.root_stats.min_gap / scale;
  if (overlap > scene_.diagnostics.max_overlap) {
    std::ostringstream os;
    os << "unstable run: at step " << w.step << " (t = " << timeOf(w) << " s) root body "
       << w.root_stats.worst_body << " overlaps " << w.root_stats.worst_other.describe() << " by " << overlap << " min(R_min, R_r), above diagnostics.max_overlap = "
       << scene_.diagnostics.max_overlap << " (the root pushes harder than K_n can hold: lower "
       << "root.kb or the growth rate, or raise contact.kn)";
    throw SimulationError(os.str());
  }
}

void Simulation::checkJoints(const World& w) const {
  // A joint's two points coincide at rest and are K_e (≥ K_n) stiff: a gap of
  // a sizeable fraction of R_r means the joint springs blow up.
  const double limit = scene_.diagnostics.max_overlap * w.root->radius();
  const std::vector<RootBody>& b = w.root->bodies;
  Eigen::Vector2d start, end, end_before;
  b[0].ends(start, end_before);
  for (std::size_t k = 1; k < b.size(); ++k) {
    b[k].ends(start, end);
    const double gap = (end_before - start).norm();
    end_before = end;
    if (gap > limit) {
      std::ostringstream os;
      os << "unstable run: at step " << w.step << " (t = " << timeOf(w) << " s) joint " << k
         << " (root body " << k - 1 << " to root body " << k << " of " << w.root->elements()
         << ") is stretched by " << gap / w.root->radius()
         << " R_r, above diagnostics.max_overlap = " << scene_.diagnostics.max_overlap
         << " (the joint springs are not resolved: joint step δt/substeps = " << dt_ / substeps_
         << " s, joint bound " << joint_.bound << " s)";
      throw SimulationError(os.str());
    }
  }
}

}  // namespace rhizodem
