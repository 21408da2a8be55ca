// One contact of the contact network, with the parts of its force, as the
// contact reports (contact_report.h) and the recorded force passes
// (Simulation::setContactRecordInterval) give it.
#pragma once

#include <cstdint>
#include <vector>

namespace rhizodem {

// What touches what. i is always the first body, j the second:
//   Pair      particle i – particle j (i < j)
//   Wall      particle i – wall j (kFloor, kLeftWall, kRightWall)
//   Root      particle i – root body j (0 = seed, the last = meristem)
//   RootWall  root body i (one of its end caps) – wall j
//   RootSelf  root body i – root body j (non-adjacent, j > i + 1)
enum class ContactKind : std::uint8_t { Pair = 0, Wall = 1, Root = 2, RootWall = 3, RootSelf = 4 };

const char* contactKindName(ContactKind k);

// The force on i is  (fn + fd + fc) n + ft t,  t = (−n_y, n_x); j feels the
// opposite (a wall nothing).
struct ContactRecord {
  int i = 0, j = 0;
  double fn = 0;          // elastic normal force K_n·overlap [N] (> 0 compressive)
  double ft = 0;          // tangential force [N] (spring and dashpot, Coulomb-capped)
  double cx = 0, cy = 0;  // contact point, midway in the overlap (or the cohesive gap) [m]
  ContactKind kind = ContactKind::Pair;
  double fd = 0;          // normal dashpot force [N]
  double fc = 0;          // cohesive (adhesion) force [N], ≤ 0
  double nx = 0, ny = 0;  // unit normal, from j towards i
  // The branch line, a on i's side and b on j's side [m]: the two centres of
  // a pair, a particle's centre and its foot on the wall, a particle's centre
  // and the closest point of the root's axis, an end cap's centre and its
  // foot on the wall, the closest points of two root axes.
  double ax = 0, ay = 0, bx = 0, by = 0;
  bool sliding = false;   // at the Coulomb limit

  double normal() const { return fn + fd + fc; }
};

// The contacts of one force pass, recorded while it ran (see
// Simulation::setContactRecordInterval): soil (pairs, walls) and root
// (particles, walls, itself). step is the step whose forces they are, −1
// when nothing was recorded yet.
struct RecordedContacts {
  std::int64_t step = -1;
  std::vector<ContactRecord> soil, root;
};

}  // namespace rhizodem
