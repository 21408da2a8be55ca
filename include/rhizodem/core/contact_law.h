// The contact law of docs/MODEL.md §3 as a compile-time composition of effects.
// `forceKernelFor(effects)` returns a kernel specialized for the scene's
// effect set, chosen once per run: a disabled effect has no code in the loop.
#pragma once

#include <cstdint>

#include "rhizodem/core/body_id.h"
#include "rhizodem/core/effects.h"
#include "rhizodem/core/neighbor_list.h"
#include "rhizodem/core/particles.h"

namespace rhizodem {

// Coefficients derived once from the scene (units SI).
struct ContactCoefficients {
  double kn = 0, kt = 0, inv_kt = 0;
  double damp_n = 0;   // 2 α_n √K_n: f_d = −damp_n √m_eff δ̇_n
  double damp_t = 0;   // γ_t factor · 2 α_n √K_t
  double mu = 0, mu_wall = 0;
  double fc = 0;       // adhesion [N]
  double debond = 0;   // δ_c [m]
  double dt = 0;
  double box_width = 0;
};

// What a force pass saw; counters are per pass, filled by the kernel.
struct ForceStats {
  std::int64_t pair_contacts = 0;  // touching particle pairs
  std::int64_t wall_contacts = 0;
  std::int64_t sliding = 0;        // contacts at the Coulomb limit
  std::int64_t friction_evals = 0; // contacts that evaluated the friction law
  std::int64_t cohesion_evals = 0; // contacts that applied adhesion
  double min_gap = 0;              // most negative δ_n seen [m]
  int worst_i = -1;                // its particle...
  BodyId worst_j;                  // ...and what that particle overlaps (a particle or a wall)
};

using ForceKernel = void (*)(Particles&, NeighborList&, const ContactCoefficients&, ForceStats&);

// The kernel for this effect set (gravity is not a contact effect and is
// applied by the integrator).
ForceKernel forceKernelFor(EffectSet effects);

}  // namespace rhizodem
