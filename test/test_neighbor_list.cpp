// Cell-list Verlet neighbors against the brute-force oracle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "rhizodem/core/neighbor_list.h"

namespace rhizodem {
namespace {

Particles randomDisks(int n, double rmin, double rmax, double w, double h, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  p.resize(n);
  for (int i = 0; i < n; ++i) {
    p.x(0, i) = w * u(rng);
    p.x(1, i) = h * u(rng);
    p.setDisk(i, std::sqrt(rmin * rmin + (rmax * rmax - rmin * rmin) * u(rng)), 2600);
  }
  return p;
}

// The pairs of a CSR list.
std::vector<std::pair<int, int>> pairsOf(const std::vector<int>& row_start,
                                         const std::vector<int>& nb) {
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i + 1 < row_start.size(); ++i)
    for (int k = row_start[i]; k < row_start[i + 1]; ++k) out.emplace_back(static_cast<int>(i), nb[k]);
  return out;
}

// The whole list (as a checkpoint holds it) and its active entries.
std::vector<std::pair<int, int>> listed(const NeighborList& nl) {
  const NeighborList::State s = nl.state();
  return pairsOf(s.row_start, s.nb);
}
std::vector<std::pair<int, int>> active(const NeighborList& nl) {
  return pairsOf(nl.row_start, nl.nb);
}

struct Case {
  int n;
  double rmin, rmax, skin;
};

class NeighborsEqualBruteForce : public ::testing::TestWithParam<Case> {};

TEST_P(NeighborsEqualBruteForce, OnRandomPolydisperseConfigurations) {
  const Case c = GetParam();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const double w = 0.05;
    Particles p = randomDisks(c.n, c.rmin, c.rmax, w, 0.08, seed);
    NeighborList nl;
    nl.configure(c.skin, 0.0, w);
    nl.build(p);
    auto got = listed(nl);
    auto want = NeighborList::bruteForcePairs(p, c.skin);
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end())) << "rows sorted by (i, j)";
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, NeighborsEqualBruteForce,
                         ::testing::Values(Case{300, 1e-3, 2e-3, 4e-4},
                                           Case{400, 0.4e-3, 2e-3, 2e-4},   // ratio 5
                                           Case{500, 0.2e-3, 2e-3, 1e-4},   // ratio 10
                                           Case{200, 1.5e-3, 1.5e-3, 0.0}));  // monodisperse, no skin

// A list built on p in a box 0.05 m wide.
NeighborList builtOn(const Particles& p, double skin) {
  NeighborList nl;
  nl.configure(skin, 0.0, 0.05);
  nl.build(p);
  return nl;
}

TEST(NeighborList, StaysValidUntilAParticleMovesHalfTheSkin) {
  Particles p = randomDisks(300, 1e-3, 2e-3, 0.05, 0.08, 7);
  const double skin = 4e-4;
  NeighborList nl = builtOn(p, skin);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Move every particle by less than skin/2: no rebuild needed, and every
  // touching pair is still in the list.
  for (std::size_t i = 0; i < p.size(); ++i) {
    Eigen::Vector2d d(u(rng), u(rng));
    p.x.col(i) += 0.49 * skin / 2 * d.normalized();
  }
  EXPECT_FALSE(nl.update(p, 0));
  auto touching = NeighborList::bruteForcePairs(p, 0.0);
  auto got = listed(nl);
  for (const auto& pr : touching)
    EXPECT_TRUE(std::binary_search(got.begin(), got.end(), pr)) << pr.first << "-" << pr.second;
  p.x(0, 17) += 0.51 * skin;
  EXPECT_TRUE(nl.update(p, 0));
}

// update(p, step, travel) skips its check only while the travels it was told
// add up to less than what the last check found every particle may still
// move; a check that acts, or a travel that is not finite, ends that.
TEST(NeighborList, SkipsTheCheckOnlyWhileNoParticleCanBeBeyondItsBound) {
  Particles p = randomDisks(300, 1e-3, 2e-3, 0.05, 0.08, 7);
  const double skin = 4e-4;
  NeighborList nl = builtOn(p, skin);
  EXPECT_FALSE(nl.update(p, 0));  // the first setting aside after the build
  EXPECT_FALSE(nl.update(p, 1));  // a check without a travel finds no margin:
  EXPECT_FALSE(nl.update(p, 1, 0.0));  // the next one checks, and finds skin/32
  EXPECT_EQ(nl.checks_skipped, 0);
  const std::int64_t asides = nl.set_asides;
  // Told the truth: 31 moves of skin/1024 each stay within skin/32.
  for (int k = 0; k < 31; ++k) {
    p.x(0, 5) += skin / 1024;
    EXPECT_FALSE(nl.update(p, 2 + k, skin / 1024));
  }
  EXPECT_EQ(nl.checks_skipped, 31);
  EXPECT_EQ(nl.set_asides, asides);
  // The next move could take particle 5 beyond skin/32: the list checks and
  // gives it the bound skin/2.
  p.x(0, 5) += skin / 1024;
  EXPECT_FALSE(nl.update(p, 33, skin / 1024));
  EXPECT_EQ(nl.checks_skipped, 31);
  EXPECT_EQ(nl.set_asides, asides + 1);
  // After a check that acted, the next one checks too, and finds nothing.
  EXPECT_FALSE(nl.update(p, 34, 0.0));
  EXPECT_EQ(nl.checks_skipped, 31);
  EXPECT_FALSE(nl.update(p, 35, 0.0));
  EXPECT_EQ(nl.checks_skipped, 32);
  // A travel that is not finite makes it check: the move beyond half the
  // skin rebuilds.
  p.x(0, 5) += skin;
  const std::int64_t builds = nl.builds;
  EXPECT_TRUE(nl.update(p, 36, std::nan("")));
  EXPECT_EQ(nl.builds, builds + 1);
  // A travel of exactly what was left checks (the skip needs less).
  EXPECT_FALSE(nl.update(p, 37, 0.0));
  EXPECT_FALSE(nl.update(p, 38, 0.0));
  const std::int64_t skipped = nl.checks_skipped;
  EXPECT_FALSE(nl.update(p, 39, skin / 32));
  EXPECT_EQ(nl.checks_skipped, skipped);
}

TEST(NeighborList, HistoriesSurviveARebuild) {
  Particles p = randomDisks(200, 1e-3, 2e-3, 0.04, 0.04, 11);
  NeighborList nl;
  nl.configure(4e-4, 0.0, 0.04);
  nl.build(p);
  // Springs on the touching pairs (a pair apart has none).
  std::vector<PairHistory> springs;
  for (const auto& [i, j] : NeighborList::bruteForcePairs(p, 0.0))
    springs.push_back({i, j, 1e-9 * (i + 1) + 1e-12 * j});
  ASSERT_GT(springs.size(), 50u);
  ASSERT_TRUE(nl.restoreHistories(springs, {}));
  const auto before = listed(nl);
  nl.build(p);
  EXPECT_EQ(listed(nl), before);
  const std::vector<PairHistory> after = nl.pairHistories();
  ASSERT_EQ(after.size(), springs.size());
  for (std::size_t k = 0; k < after.size(); ++k) {
    EXPECT_EQ(after[k].i, springs[k].i);
    EXPECT_EQ(after[k].j, springs[k].j);
    EXPECT_EQ(after[k].h, springs[k].h);
  }
  EXPECT_EQ(nl.dangerous_builds, 0);
}

// The pairs set aside are listed pairs that do not touch while every disk
// is within its bound: after each update() the active entries hold every
// touching pair, active and set aside together are the whole list, and a
// disk beyond its bound (skin/32 after a build) sets the pairs aside again.
TEST(NeighborList, PairsSetAsideDoNotTouch) {
  Particles p = randomDisks(300, 1e-3, 2e-3, 0.05, 0.08, 7);
  const double skin = 4e-4;
  NeighborList nl;
  nl.configure(skin, 0.0, 0.05);
  nl.build(p);
  const auto whole = listed(nl);
  EXPECT_LT(active(nl).size(), whole.size()) << "a build sets the pairs apart aside";
  const Particles start = p;
  for (int step = 1; step <= 40; ++step) {
    for (std::size_t i = 0; i < p.size(); ++i) {  // disk i drifts at its own speed
      const double reach = 0.49 * skin / 2 * (i % 7) / 6.0;
      p.x(0, i) = start.x(0, i) + reach * step / 40.0 * std::cos(1.3 * i);
      p.x(1, i) = start.x(1, i) + reach * step / 40.0 * std::sin(1.3 * i);
    }
    ASSERT_FALSE(nl.update(p, step));
    EXPECT_EQ(listed(nl), whole) << "step " << step;
    const auto act = active(nl);
    for (const auto& pr : NeighborList::bruteForcePairs(p, 0.0))
      EXPECT_TRUE(std::binary_search(act.begin(), act.end(), pr))
          << "touching pair " << pr.first << "-" << pr.second << " set aside at step " << step;
  }
  EXPECT_GT(nl.set_asides, 0);
  EXPECT_LT(active(nl).size(), whole.size()) << "the slow disks' pairs stay aside";
  p.x(0, 17) = start.x(0, 17) + 0.51 * skin;
  EXPECT_TRUE(nl.update(p, 41));
  EXPECT_EQ(nl.builds, 2);
}

// The trial histories follow a rebuild's remap: a commit with no force pass
// after the rebuild keeps every committed spring.
TEST(NeighborList, TrialHistoriesFollowARebuild) {
  Particles p = randomDisks(200, 1e-3, 2e-3, 0.04, 0.04, 11);
  NeighborList nl;
  nl.configure(4e-4, 0.0, 0.04);
  nl.build(p);
  std::vector<PairHistory> pairs, walls;
  for (const auto& [i, j] : listed(nl)) pairs.push_back({i, j, 1e-9 * (i + 1) + 1e-12 * j});
  for (int i = 0; i < 200; i += 7) walls.push_back({i, i % 3, -1e-9 * (i + 1)});
  ASSERT_TRUE(nl.restoreHistories(pairs, walls));
  p.x(0, 17) += 0.3e-3;
  nl.build(p);
  const auto hist = nl.hist, wall_hist = nl.wall_hist;
  nl.commitHistories();
  EXPECT_EQ(nl.hist, hist);
  EXPECT_EQ(nl.wall_hist, wall_hist);
  EXPECT_GT(nl.pairHistories().size(), pairs.size() / 2) << "the rebuild kept the springs";
}

TEST(NeighborList, WallCandidatesAreTheDisksNearFloorAndWalls) {
  Particles p;
  p.resize(4);
  const double r = 1e-3, w = 0.02;
  p.x.col(0) << 0.01, r + 1e-4;   // near the floor
  p.x.col(1) << r + 1e-4, 0.01;   // near the left wall
  p.x.col(2) << w - r, 0.01;      // touching the right wall
  p.x.col(3) << 0.01, 0.01;       // far from all
  for (int i = 0; i < 4; ++i) p.setDisk(i, r, 2600);
  NeighborList nl;
  nl.configure(4e-4, 0.0, w);
  nl.build(p);
  ASSERT_EQ(nl.walls.size(), 3u);
  EXPECT_EQ(nl.walls[0].i, 0);
  EXPECT_EQ(nl.walls[0].wall, kFloor);
  EXPECT_EQ(nl.walls[1].wall, kLeftWall);
  EXPECT_EQ(nl.walls[2].wall, kRightWall);
}

}  // namespace
}  // namespace rhizodem
