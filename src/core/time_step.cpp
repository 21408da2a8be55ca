#include "rhizodem/core/time_step.h"

#include <cmath>
#include <sstream>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth_limits.h"

namespace rhizodem {

// Measured (test/test_step_stability.cpp): the single modes the bounds are
// made of go unstable at 1.0–1.35 × their bound (soil contact 1.0 undamped,
// 1.1 damped; root contact 1.1; joint 1.35), and stop with a diagnosis. A
// settled bed is worse and silent: its disks, squeezed by several contacts,
// heat up from 0.66 × the bound (0.64 stays at rest) with every overlap still
// small, so no guard fires. Half the bound stays below that onset.
const double kSafeStepFraction = 0.5;

StableStep stableStep(double m_min, double kn, double kt, double alpha_n, bool damping,
                      bool friction) {
  StableStep s;
  const double wn2 = 2.0 * kn / m_min;
  const double wt2 = friction ? 6.0 * kt / m_min : 0.0;
  s.omega_max = std::sqrt(std::max(wn2, wt2));
  s.limited_by = wt2 > wn2 ? "tangential contact spring K_t on the lightest disk (with spin)"
                           : "normal contact spring K_n on the lightest disk";
  const double zeta = damping ? alpha_n : 0.0;
  s.bound = 2.0 / s.omega_max * (std::sqrt(1.0 + zeta * zeta) - zeta);
  return s;
}

double chooseTimeStep(const StableStep& s, const TimeOptions& t) {
  if (!(t.dt > 0.0)) return t.safety * s.bound;
  const double largest = kSafeStepFraction * s.bound;
  if (t.dt > largest && !t.unsafe) {
    std::ostringstream os;
    os << "time.dt = " << t.dt << " s exceeds " << kSafeStepFraction << " x the stable bound "
       << s.bound << " s (set by the " << s.limited_by << "); the largest allowed is time.dt = "
       << largest << " s, or 0 for the default " << t.safety
       << " x bound (time.unsafe: 1 runs it anyway and records that it did)";
    throw ConfigError(os.str());
  }
  return t.dt;
}

int chooseSubsteps(double dt, const StableStep& joint, int requested, const TimeOptions& t) {
  if (!std::isfinite(joint.bound)) return requested > 0 ? requested : 1;
  if (requested <= 0) return std::max(1, static_cast<int>(std::ceil(dt / (t.safety * joint.bound))));
  const double largest = kSafeStepFraction * joint.bound;
  if (dt / requested > largest && !t.unsafe) {
    std::ostringstream os;
    os << "root.substeps = " << requested << " gives a joint step δt/substeps = "
       << dt / requested << " s above " << kSafeStepFraction
       << " x the joint stability bound " << joint.bound << " s (set by " << joint.limited_by
       << "); the largest allowed joint step is " << largest << " s: use root.substeps >= "
       << std::ceil(dt / largest)
       << ", 0 (automatic) or raise root.mass_scale (time.unsafe: 1 runs it anyway and records "
          "that it did)";
    throw ConfigError(os.str());
  }
  return requested;
}

StableStep rootContactStep(double m_root, double m_particle, double kn, double alpha_n,
                           bool damping, bool friction) {
  StableStep s;
  const double inv_r = std::isfinite(m_root) ? 1.0 / m_root : 0.0;
  const double w2 = kn * (friction ? 4.0 * inv_r + 3.0 / m_particle : inv_r + 1.0 / m_particle);
  const double zeta = damping ? alpha_n : 0.0;
  s.omega_max = std::sqrt(w2);
  s.bound = 2.0 / s.omega_max * (std::sqrt(1 + zeta * zeta) - zeta);
  std::ostringstream os;
  os << "root–particle contact on the lightest root body (mass " << m_root << " kg)";
  s.limited_by = os.str();
  return s;
}

namespace {

const StableStep& tighter(const StableStep& a, const StableStep& b) {
  return b.bound < a.bound ? b : a;
}

}  // namespace

int chooseContactSubsteps(double dt, const StableStep& contact, int requested,
                          const TimeOptions& t) {
  if (!std::isfinite(contact.bound)) return requested > 0 ? requested : 1;
  if (requested <= 0)
    return std::max(1, static_cast<int>(std::ceil(dt / (t.safety * contact.bound))));
  const double largest = kSafeStepFraction * contact.bound;
  if (dt / requested > largest && !t.unsafe) {
    std::ostringstream os;
    os << "root.contact_substeps = " << requested << " gives a root-contact sub-step "
       << dt / requested << " s above " << kSafeStepFraction << " x its stability bound "
       << contact.bound << " s (set by the " << contact.limited_by
       << "); use root.contact_substeps >= " << std::ceil(dt / largest)
       << ", 0 (automatic) or raise root.mass_scale (time.unsafe: 1 runs it anyway and records "
          "that it did)";
    throw ConfigError(os.str());
  }
  return requested;
}

StepPolicy chooseStepPolicy(const StableStep& soil, const StableStep& root_contact,
                            const StableStep& joint, int requested_substeps,
                            int requested_contact_substeps, double growth_limit,
                            const TimeOptions& t) {
  StepPolicy p;
  p.respa = t.root_respa != 0;
  p.soil = soil;
  p.root_contact = root_contact;
  p.joint = joint;
  p.outer = p.respa ? soil : tighter(soil, root_contact);
  p.inner = joint;
  p.dt = chooseTimeStep(p.outer, t);
  p.growth_limit = growth_limit;
  if (!(t.dt > 0.0) && p.dt > growth_limit) {
    p.dt = growth_limit;
    p.growth_capped = true;
  }
  p.contact_substeps =
      p.respa ? chooseContactSubsteps(p.dt, root_contact, requested_contact_substeps, t) : 1;
  const int joint_steps = chooseSubsteps(p.dt, joint, requested_substeps, t);
  p.joint_substeps = (joint_steps + p.contact_substeps - 1) / p.contact_substeps;
  p.substeps = p.contact_substeps * p.joint_substeps;
  return p;
}

std::string StepPolicy::describe() const {
  std::ostringstream os;
  os << "dt " << dt << " s = " << dt / outer.bound << " x bound " << outer.bound << " s, set by the "
     << outer.limited_by;
  if (growth_capped)
    os << ", capped by the root's growth (the tip advances at most " << kMaxTipAdvance
       << " min(R_min, R_r) per step; time.safety would give more)";
  os << "\n";
  if (respa) {
    const double h = dt / contact_substeps;
    os << contact_substeps << " root-contact sub-steps of " << h << " s = "
       << h / root_contact.bound << " x bound " << root_contact.bound << " s, set by the "
       << root_contact.limited_by << " (root contacts and the disks touching the root)\n";
  }
  os << substeps << " joint sub-steps of " << dt / substeps << " s = " << dt / substeps / inner.bound
     << " x bound " << inner.bound << " s, set by " << inner.limited_by;
  return os.str();
}

std::string StepPolicy::yaml() const {
  const auto quoted = [](const std::string& text) {
    std::string q = "'";
    for (char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
  };
  std::ostringstream os;
  os.precision(6);
  os << "root_respa: " << (respa ? 1 : 0) << "  # 1: root contacts on their own sub-step level\n"
     << "dt_bound: " << outer.bound << "  # s\ndt_limited_by: " << quoted(outer.limited_by) << "\n"
     << "dt_growth_capped: " << (growth_capped ? 1 : 0)
     << "  # 1: the automatic dt is the root growth's limit, below time.safety x dt_bound\n"
     << "contact_substeps: " << contact_substeps << "  # root-contact sub-steps per step\n"
     << "contact_substep_bound: " << root_contact.bound
     << "  # s\ncontact_substep_limited_by: " << quoted(root_contact.limited_by) << "\n"
     << "substep_bound: " << inner.bound << "  # s (joint sub-steps)\nsubstep_limited_by: "
     << quoted(inner.limited_by) << "\n";
  return os.str();
}

}  // namespace rhizodem
