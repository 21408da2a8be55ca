// The largest stable time step of a scene from its stiffnesses and masses.
#pragma once

#include <string>

namespace rhizodem {

struct StableStep {
  double bound = 0;      // largest stable δt [s]
  double omega_max = 0;  // highest contact frequency [rad/s]
  std::string limited_by;  // which stiffness/mass set it
};

// Velocity-Verlet bound 2/ω (√(1+ζ²) − ζ) for the stiffest contact mode of
// the lightest disk: normal ω² = 2 K_n/m_min (two equal disks), tangential
// with spin ω² = 6 K_t/m_min (1/m_eff = 3/m_i + 3/m_j for disks, I = mR²/2);
// ζ = α_n when damping is on. A disk squeezed by several contacts can exceed
// this, hence the safety fraction.
StableStep stableStep(double m_min, double kn, double kt, double alpha_n, bool damping,
                      bool friction);

// δt to use: `requested` if given (> 0), else safety · bound. Throws
// ConfigError naming both numbers if `requested` exceeds the bound.
double chooseTimeStep(const StableStep& s, double requested, double safety);

}  // namespace rhizodem
