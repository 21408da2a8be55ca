// The contact network of the current state, for pictures and messages:
// every touching particle pair with its elastic normal force K_n·overlap and
// its tangential spring force −K_t·δ_t (the dashpots are left out: they
// depend on the half-step velocities of the last force pass).
#pragma once

#include <vector>

#include "rhizodem/core/simulation.h"

namespace rhizodem {

struct ContactRecord {
  int i = 0, j = 0;           // particles (i < j)
  double fn = 0, ft = 0;      // [N]; fn > 0 is compressive
  double cx = 0, cy = 0;      // contact point, midway in the overlap [m]
};

std::vector<ContactRecord> contactNetwork(const Simulation& sim);

// Mean normal force each particle carries over its particle contacts [N].
std::vector<double> meanNormalForce(const Simulation& sim,
                                    const std::vector<ContactRecord>& contacts);

}  // namespace rhizodem
