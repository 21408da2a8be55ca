// The largest stable time step of a scene from its stiffnesses and masses,
// and the checks of a user-given δt or joint sub-step count against it.
#pragma once

#include <cmath>
#include <string>

#include "rhizodem/core/scene.h"

namespace rhizodem {

struct StableStep {
  double bound = 0;      // largest stable δt [s]
  double omega_max = 0;  // highest contact frequency [rad/s]
  std::string limited_by;  // which stiffness/mass set it
};

// The largest fraction of a stable bound that a user-given time.dt, or the
// joint step δt/root.substeps, may take unless time.unsafe = 1.
extern const double kSafeStepFraction;

// Velocity-Verlet bound 2/ω (√(1+ζ²) − ζ) for the stiffest contact mode of
// the lightest disk: normal ω² = 2 K_n/m_min (two equal disks), tangential
// with spin ω² = 6 K_t/m_min (1/m_eff = 3/m_i + 3/m_j for disks, I = mR²/2);
// ζ = α_n when damping is on. A disk squeezed by several contacts can exceed
// this, hence the safety fraction.
StableStep stableStep(double m_min, double kn, double kt, double alpha_n, bool damping,
                      bool friction);

// δt to use: time.dt if given (> 0), else time.safety · bound. Throws
// ConfigError naming the bound, what sets it, the value and the largest
// allowed if a given δt exceeds kSafeStepFraction · bound (unless time.unsafe).
double chooseTimeStep(const StableStep& s, const TimeOptions& t);

// Joint sub-steps per step of δt: `requested` if given (> 0), else
// ⌈δt / (time.safety · joint bound)⌉ (1 without joint springs). Throws
// ConfigError, as chooseTimeStep, if a given count makes the joint step
// δt/substeps exceed kSafeStepFraction · the joint bound (unless time.unsafe).
int chooseSubsteps(double dt, const StableStep& joint, int requested, const TimeOptions& t);

// Bound of a root–particle contact: the lightest root body (mass m_root, or
// immobile if m_root is infinite) against the lightest disk, with the
// spin/lever term (~4/m for a spheroline end, 3/m for a disk) when friction is on.
StableStep rootContactStep(double m_root, double m_particle, double kn, double alpha_n,
                           bool damping, bool friction);

// Root-contact sub-steps per step (time.root_respa): `requested` if given
// (> 0), else ⌈δt / (time.safety · contact bound)⌉; ConfigError, as
// chooseTimeStep, if a given count is beyond kSafeStepFraction of the bound.
int chooseContactSubsteps(double dt, const StableStep& contact, int requested,
                          const TimeOptions& t);

// The time-step policy of a root run, in up to three levels: δt for the
// soil; with time.root_respa, `contact_substeps` sub-steps of δt for the
// root's contacts and the disks touching it; inside those, the joint
// springs' sub-steps (`substeps` per δt in all). Each level is chosen against
// the bound that limits it.
struct StepPolicy {
  bool respa = false;       // root contacts on their own sub-step level
  StableStep soil;          // soil contacts on the lightest disk
  StableStep root_contact;  // the lightest root body against the lightest disk
  StableStep joint;         // the joint springs
  StableStep outer;         // what δt was chosen against
  StableStep inner;         // what the joint sub-step was chosen against (the joints)
  double dt = 0;
  // The largest δt the root's growth allows (tipAdvanceStepLimit; infinite
  // without growth) and whether it, not time.safety · outer.bound, set an
  // automatic δt.
  double growth_limit = INFINITY;
  bool growth_capped = false;
  int contact_substeps = 1;  // root-contact sub-steps per δt (1 without respa)
  int joint_substeps = 1;    // joint sub-steps per root-contact sub-step
  int substeps = 1;          // joint sub-steps per δt: contact_substeps · joint_substeps
  // One line per level: its step, the bound and what sets it.
  std::string describe() const;
  // The same as YAML lines (root_respa, dt_bound, dt_limited_by, dt_growth_capped,
  // contact_substeps, contact_substep_bound, contact_substep_limited_by,
  // substep_bound, substep_limited_by) for summaries and bags.
  std::string yaml() const;
};

// Without respa δt follows min(soil, root contact); with it δt follows the
// soil and the root-contact sub-steps the root contacts. An automatic δt
// (time.dt = 0) is capped at `growth_limit`, the largest the tip's growth
// allows; a given one is left as it is (checkGrowthLimits refuses it). The joint sub-steps
// follow the joints (a given root.substeps, joint sub-steps per δt, is
// rounded up to a multiple of the contact sub-steps). Given counts are
// checked as in chooseTimeStep and chooseSubsteps.
StepPolicy chooseStepPolicy(const StableStep& soil, const StableStep& root_contact,
                            const StableStep& joint, int requested_substeps,
                            int requested_contact_substeps, double growth_limit,
                            const TimeOptions& t);

}  // namespace rhizodem
