// Verlet neighbor list built from cell lists, with a skin: rebuilt when a
// particle moved more than half the skin since the last build (LAMMPS
// neighbor.cpp). A half list in CSR form, rows sorted by (i, j), so the force
// sum order depends only on which pairs touch, not on when the list was built:
// that is what makes save → load → continue bitwise exact.
// Between builds the listed pairs that cannot touch yet are set aside (the
// reserve, docs/MODEL.md §4.3): each particle has a bound on how far it may
// move from its reference position, and a pair farther apart there than
// R_i + R_j + the cohesive reach + b_i + b_j does not touch while both are
// within their bounds. The CSR arrays below hold the other pairs, the active
// ones, in the same order; the force pass evaluates only those. A pair set
// aside adds nothing to any sum and its spring is 0, so the forces are those
// of the whole list to the bit.
// The tangential spring history of each pair lives beside its entry and is
// carried over on rebuild. A force pass reads the committed histories and
// writes the advanced ones into trial buffers; a step commits them once its
// forces are final, so a pass outside a step changes no spring.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rhizodem/core/cell_grid.h"
#include "rhizodem/core/eigen_abi.h"
#include "rhizodem/core/particles.h"

namespace rhizodem {

enum Wall : int { kFloor = 0, kLeftWall = 1, kRightWall = 2 };

struct WallCandidate {
  int i;
  int wall;
};

// The tangential spring of one touching pair (i < j) or wall (j = wall id).
struct PairHistory {
  int i, j;
  double h;
};

class NeighborList {
 public:
  // reach: pairs are listed while |xi − xj| < ri + rj + reach_extra + skin.
  void configure(double skin, double reach_extra, double box_width);

  // Rebuilds the list from the current positions, carrying histories over.
  // Masses are read here: after changing one, rebuild.
  void build(const Particles& p);
  // What a step does before its force pass: rebuilds the list when some
  // particle moved more than skin/2 since the last build (true then); else,
  // when some moved beyond its bound, gives it the bound skin/2 (with every
  // particle that moved more than half its bound) and sets the pairs aside
  // again. A build gives every particle the bound skin/32. Throws
  // SimulationError on a non-finite position.
  bool update(const Particles& p, std::int64_t step);
  // The same, told that no particle moved farther than `travel` [m] since the
  // last call (a bound: δt·max|v| of a drift). A check that finds nothing to do
  // also finds how far every particle may still move before one could be
  // beyond its bound or half the skin; while the travels since then add up to
  // less, the check is skipped (it would find nothing: the same list, the
  // same bits). A non-finite travel makes the next call check.
  bool update(const Particles& p, std::int64_t step, double travel);

  // Non-zero histories of listed pairs and of walls.
  std::vector<PairHistory> pairHistories() const;
  std::vector<PairHistory> wallHistories() const;
  // Sets them on a freshly built list; false if a pair is not listed.
  bool restoreHistories(const std::vector<PairHistory>& pairs,
                        const std::vector<PairHistory>& walls);

  // Makes the last force pass's trial histories the committed ones (a swap).
  // The trial buffers equal the committed ones after build, restoreHistories
  // and setState, and a pass writes every entry that can change: a commit
  // without a pass in between changes nothing.
  void commitHistories() {
    hist.swap(hist_trial);
    wall_hist.swap(wall_hist_trial);
  }

  // Changes the skin; the next build carries the histories over.
  void setSkin(double skin) {
    skin_ = skin;
    quiet_ = 0.0;
  }

  // Forgets every list and history (after particles were added or removed).
  void reset();

  // The particles binned at the reference positions of the rebuild test
  // (the last build's, or those of setState): the root's pair list looks up
  // its candidates here (RootCoupling::build, docs/MODEL.md §6.4).
  const CellGrid& grid() const { return grid_; }
  // The farthest any particle moved from its reference position [m]; 0 when
  // the reference positions are not one per particle.
  double maxDisplacement(const Particles& p) const;

  // Everything a step reads or carries over (a checkpoint): the list, its
  // histories, the build counters and the reference positions of the
  // rebuild test. The cell grid follows from the reference positions and is
  // not in it (setState bins them again), nor are the trial histories: a
  // state is taken between steps.
  struct State {
    std::vector<int> row_start, nb, pair_i;
    std::vector<double> sqrt_meff, hist;
    std::vector<WallCandidate> walls;
    std::vector<double> wall_hist;
    std::int64_t builds = 0, dangerous_builds = 0;
    Eigen::Matrix2Xd x_ref;
  };
  State state() const;
  // Takes a state of a list of `n` particles; ConfigError (naming `what`)
  // when its arrays do not fit together or do not fit n.
  void setState(State s, std::size_t n, const std::string& what);

  // The active entries (all listed ones after setState and
  // restoreHistories, until the next update()).
  std::vector<int> row_start;   // size n + 1
  std::vector<int> nb;          // j of each entry (j > i)
  std::vector<int> pair_i;      // i of each entry (the flat form of row_start)
  std::vector<double> sqrt_meff;  // √(m_i m_j / (m_i + m_j)) of each entry (0 if both fixed)
  std::vector<double> hist;     // tangential spring elongation per entry [m]
  std::vector<double> hist_trial;  // the same as the force pass advanced it
  std::vector<WallCandidate> walls;  // (particle, wall) pairs within reach
  std::vector<double> wall_hist;     // 3 per particle [m]
  std::vector<double> wall_hist_trial;

  std::int64_t builds = 0;
  std::int64_t dangerous_builds = 0;  // a new pair was already touching
  std::int64_t set_asides = 0;        // how often update() set the pairs aside again
  std::int64_t checks_skipped = 0;    // update(p, step, travel) calls that needed no check
  std::size_t listed() const { return nb.size() + reserve_.nb.size(); }

  // The pair pass's packed copy of (R, ω) (force_kernels.cpp), kept
  // here only for its capacity: not part of the list or its state.
  std::vector<double> pack_scratch;

  // All pairs (i < j) within the list's reach, by brute force: the test oracle.
  static std::vector<std::pair<int, int>> bruteForcePairs(const Particles& p, double reach);
  double reach() const { return skin_ + reach_extra_; }
  double skin() const { return skin_; }

 private:
  double skin_ = 0.0;
  double reach_extra_ = 0.0;
  void resetTrialHistories();

  double box_width_ = 0.0;
  Eigen::Matrix2Xd x_ref_;
  // The pairs set aside (in (i, j) order; their springs are 0), each
  // particle's bound [m], and whether the bounds hold (false: nothing is set
  // aside until the next update()).
  struct Reserve {
    std::vector<int> pair_i, nb;
    std::vector<double> sqrt_meff;
  };
  Reserve reserve_;
  std::vector<double> bound_;
  bool set_aside_ = false;
  // How far every particle may move from where the last check that did
  // nothing found it, and how far they may have moved since (update with a
  // travel) [m].
  double quiet_ = 0.0;
  double moved_ = 0.0;
  static constexpr double kStartBound = 1.0 / 32.0;  // × skin
  // Puts the reserve back into the CSR arrays (in order; the caller resets
  // the trial springs) / sets the pairs aside by the current bounds (from
  // the whole list).
  void takeBack();
  void setAside(const Particles& p);
  void checkFinite(const Particles& p, std::int64_t step) const;
  // update's check; with `margins` it also finds how far the particles may
  // still move (quiet_) when it has nothing to do.
  bool check(const Particles& p, std::int64_t step, bool margins);
  double cell_ = 0.0;  // the smallest cell width of the last build [m]
  CellGrid grid_;
};

}  // namespace rhizodem
