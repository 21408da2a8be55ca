// The contact network of the current state, for pictures, messages and
// snapshots: particle pairs (and pairs within the cohesive reach), particle–
// wall contacts and the root's contacts (particles, walls, itself), each with
// its elastic, damping, cohesive and tangential parts (contact_record.h).
//
// The dashpots depend on the velocities the force pass saw (v(t + δt/2)),
// which the state at the end of a step no longer holds: the parts are exact
// only for a step whose pass was recorded (Simulation::setContactRecordInterval,
// `exact` below). Otherwise the network is read off the state: elastic and
// cohesive parts as the pass had them, tangential the spring's −K_t·δ_t, no
// dashpots.
#pragma once

#include <vector>

#include "rhizodem/core/contact_record.h"
#include "rhizodem/core/simulation.h"

namespace rhizodem {

struct ContactNetwork {
  std::vector<ContactRecord> contacts;  // pairs, walls, then the root's
  bool exact = false;  // the parts are those of the force pass of this step
};

// The recorded network when this step's pass was recorded, else the state's.
ContactNetwork contactNetwork(const Simulation& sim);
// Always read off the state (exact = false), recorded or not.
ContactNetwork stateContactNetwork(const Simulation& sim);

// The soil's contacts (pairs, walls) appended to `out`, changing nothing: with
// `pass`, called just before the soil's force kernel with the same state,
// they are that pass's; without, read off the state after one (see above).
void reportSoilContacts(const Particles& p, const NeighborList& nl, const ContactCoefficients& c,
                        EffectSet effects, bool pass, std::vector<ContactRecord>& out);

// Mean elastic normal force each particle carries over its touching particle
// (Pair, fn > 0) contacts [N].
std::vector<double> meanNormalForce(const Simulation& sim, const ContactNetwork& net);

}  // namespace rhizodem
