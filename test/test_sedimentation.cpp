// Sample preparation: piles come to rest, runs are deterministic, hard
// cases (extreme polydispersity, strong cohesion) stay stable.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "rhizodem/core/contact_report.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/core/lattice.h"
#include "rhizodem/core/packing.h"
#include "rhizodem/core/sedimentation.h"
#include "test_util.h"

namespace rhizodem {
namespace {

Scene smallPile(int n = 150, int columns = 10) {
  Scene s;
  s.particles.count = n;
  s.particles.columns = columns;
  return s;
}

void expectAtRestInTheBox(const Simulation& sim, double overlap_bound) {
  const Diagnostics d = sim.diagnostics();
  EXPECT_LT(d.mean_speed_ratio, sim.scene().settle.speed_ratio * 10);
  EXPECT_LT(d.max_overlap_ratio, overlap_bound);
  EXPECT_GT(d.coordination, 2.5);
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_GT(p.x(1, i), p.radius[i] * (1 - overlap_bound)) << "particle " << i << " below the floor";
    ASSERT_GT(p.x(0, i), 0.0);
    ASSERT_LT(p.x(0, i), sim.boxWidth());
  }
}

TEST(Sedimentation, APileComesToRestInTheBox) {
  Simulation sim = sediment(smallPile(), nullptr);
  expectAtRestInTheBox(sim, 0.05);
  const RemovalRecord pk = measurePacking(sim, 0);
  EXPECT_GT(pk.phi, 0.75);
  EXPECT_LT(pk.phi, 0.9);
}

TEST(Sedimentation, ContactNetworkCarriesMoreForceDeeperInThePile) {
  const Simulation sim = sediment(smallPile(), nullptr);
  const ContactNetwork net = contactNetwork(sim);
  std::int64_t pairs = 0, walls = 0;
  for (const ContactRecord& c : net.contacts) {
    ASSERT_GT(c.fn, 0.0);
    pairs += c.kind == ContactKind::Pair;
    walls += c.kind == ContactKind::Wall;
  }
  EXPECT_EQ(pairs, sim.lastForceStats().pair_contacts);
  EXPECT_EQ(walls, sim.lastForceStats().wall_contacts);
  EXPECT_EQ(pairs + walls, static_cast<std::int64_t>(net.contacts.size()));
  // The weight above grows with depth: the bottom third carries more.
  const auto mean = meanNormalForce(sim, net);
  const double top = surfaceHeight(sim.particles());
  double low = 0, high = 0;
  int nl = 0, nh = 0;
  for (std::size_t i = 0; i < mean.size(); ++i) {
    const double y = sim.particles().x(1, i);
    if (y < top / 3) low += mean[i], ++nl;
    if (y > 2 * top / 3) high += mean[i], ++nh;
  }
  ASSERT_GT(nl, 0);
  ASSERT_GT(nh, 0);
  EXPECT_GT(low / nl, 2.0 * high / nh);
}

TEST(Sedimentation, SameSceneAndSeedGiveTheSameFinalState) {
  const Simulation a = sediment(smallPile(), nullptr);
  const Simulation b = sediment(smallPile(), nullptr);
  EXPECT_EQ(a.stepCount(), b.stepCount());
  EXPECT_EQ(test::stateHash(a.particles()), test::stateHash(b.particles()));
  Scene other = smallPile();
  other.particles.seed = 2;
  const Simulation c = sediment(other, nullptr);
  EXPECT_NE(test::stateHash(a.particles()), test::stateHash(c.particles()));
}

TEST(Sedimentation, ExtremePolydispersityStaysStable) {
  Scene s = smallPile(250, 10);
  s.particles.r_min = 0.2e-3;  // R_max / R_min = 10
  Simulation sim = sediment(s, nullptr);
  expectAtRestInTheBox(sim, 0.2);
  EXPECT_EQ(sim.neighbors().dangerous_builds, 0);
}

TEST(Sedimentation, StrongCohesionStaysStable) {
  Scene s = smallPile();
  s.effects = s.effects.with(Effect::Cohesion);
  s.contact.cohesion_mg = 25.0;
  Simulation sim = sediment(s, nullptr);
  expectAtRestInTheBox(sim, 0.05);
  // Strong adhesion supports a looser packing than the cohesionless pile.
  const double phi_coh = measurePacking(sim, 0).phi;
  const double phi_dry = measurePacking(sediment(smallPile(), nullptr), 0).phi;
  EXPECT_LT(phi_coh, phi_dry);
}

TEST(Sedimentation, NotSettlingInTimeIsAClearError) {
  Scene s = smallPile();
  s.settle.max_time = 0.01;
  try {
    sediment(s, nullptr);
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("settle.max_time"), std::string::npos) << e.what();
  }
}

TEST(Removal, RemovingADiskKeepsEveryOtherContactsSpring) {
  Simulation sim = sediment(smallPile(), nullptr);
  const Particles before = sim.particles();
  const auto hist = sim.neighbors().pairHistories();
  ASSERT_GT(hist.size(), 100u);
  const std::size_t gone = 37;
  sim.removeParticle(gone);
  // Particles keep their positions; find each old pair by its centres.
  const auto key = [](const Particles& p, int i) {
    return std::make_pair(p.x(0, i), p.x(1, i));
  };
  std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, double> after;
  for (const PairHistory& h : sim.neighbors().pairHistories()) {
    auto a = key(sim.particles(), h.i), b = key(sim.particles(), h.j);
    if (b < a) std::swap(a, b);
    after[std::make_pair(a, b)] = h.h;
  }
  int kept = 0;
  for (const PairHistory& h : hist) {
    if (h.i == static_cast<int>(gone) || h.j == static_cast<int>(gone)) continue;
    auto a = key(before, h.i), b = key(before, h.j);
    if (b < a) std::swap(a, b);
    const auto it = after.find(std::make_pair(a, b));
    ASSERT_TRUE(it != after.end()) << "pair " << h.i << "-" << h.j << " lost its spring";
    EXPECT_EQ(it->second, h.h);
    ++kept;
  }
  EXPECT_GT(kept, 100);
}

TEST(Removal, SortingIntoStripsKeepsEveryDiskAndSpring) {
  // A settled pile, its disks numbered at random, a few hundred steps on so
  // that the springs are loaded.
  const Simulation pile = sediment(smallPile(), nullptr);
  std::vector<int> shuffle(pile.particles().size());
  for (std::size_t k = 0; k < shuffle.size(); ++k) shuffle[k] = static_cast<int>(k);
  std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(7));
  Simulation unsorted(pile.scene(), pile.particles().permuted(shuffle), pile.boxWidth());
  unsorted.run(300);
  Simulation sim = unsorted;
  const Particles before = unsorted.particles();
  const auto hist = sim.neighbors().pairHistories();
  const auto wall_hist = sim.neighbors().wallHistories();
  ASSERT_GT(hist.size(), 100u);
  ASSERT_GT(wall_hist.size(), 5u);
  sim.sortIntoStrips();
  const Particles& p = sim.particles();
  ASSERT_EQ(p.size(), before.size());
  // Each disk once, with its state and forces; the new number of each old one.
  std::map<std::pair<double, double>, int> at;
  for (std::size_t k = 0; k < p.size(); ++k) at[{p.x(0, k), p.x(1, k)}] = static_cast<int>(k);
  ASSERT_EQ(at.size(), p.size());
  std::vector<int> now(before.size());
  int renumbered = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const auto it = at.find({before.x(0, i), before.x(1, i)});
    ASSERT_TRUE(it != at.end()) << "disk " << i << " lost";
    const int k = it->second;
    now[i] = k;
    renumbered += k != static_cast<int>(i);
    EXPECT_EQ(p.v.col(k), before.v.col(i));
    EXPECT_EQ(p.omega[k], before.omega[i]);
    EXPECT_EQ(p.theta[k], before.theta[i]);
    EXPECT_EQ(p.radius[k], before.radius[i]);
    EXPECT_EQ(p.mass[k], before.mass[i]);
    EXPECT_EQ(p.f.col(k), before.f.col(i));
    EXPECT_EQ(p.torque[k], before.torque[i]);
  }
  EXPECT_GT(renumbered, static_cast<int>(before.size()) * 9 / 10);
  std::map<std::pair<int, int>, double> springs;
  for (const PairHistory& h : sim.neighbors().pairHistories()) springs[{h.i, h.j}] = h.h;
  EXPECT_EQ(springs.size(), hist.size());
  for (const PairHistory& h : hist) {
    const int a = std::min(now[h.i], now[h.j]), b = std::max(now[h.i], now[h.j]);
    const auto it = springs.find({a, b});
    ASSERT_TRUE(it != springs.end()) << "pair " << h.i << "-" << h.j << " lost its spring";
    EXPECT_EQ(it->second, h.h);
  }
  std::map<std::pair<int, int>, double> walls;
  for (const PairHistory& h : sim.neighbors().wallHistories()) walls[{h.i, h.j}] = h.h;
  EXPECT_EQ(walls.size(), wall_hist.size());
  for (const PairHistory& h : wall_hist) EXPECT_EQ(walls[std::make_pair(now[h.i], h.j)], h.h);
  // Strips of the neighbor cell's height, bottom to top, each by x: a listed
  // pair is in one strip or in two neighboring ones.
  const double strip = 2.0 * p.maxRadius() + sim.neighbors().reach();
  const auto row = [&](int k) { return std::floor(p.x(1, k) / strip); };
  for (std::size_t k = 1; k < p.size(); ++k) {
    const int a = static_cast<int>(k) - 1, b = static_cast<int>(k);
    ASSERT_TRUE(row(a) < row(b) || (row(a) == row(b) && p.x(0, a) <= p.x(0, b))) << "disk " << k;
  }
  const NeighborList::State list = sim.neighbors().state();
  for (std::size_t e = 0; e < list.nb.size(); ++e) {
    const double d = row(list.nb[e]) - row(list.pair_i[e]);
    EXPECT_TRUE(d == 0.0 || d == 1.0) << list.pair_i[e] << "-" << list.nb[e];
  }
  // The run goes on as the other numbering's, to the rounding of sums taken
  // in another order.
  sim.run(2000);
  unsorted.run(2000);
  // (Measured: 8e-14 R_min apart after the disks moved 7e-3 R_min.)
  double far = 0;
  for (std::size_t i = 0; i < before.size(); ++i)
    far = std::max(far, (sim.particles().x.col(now[i]) - unsorted.particles().x.col(i)).norm());
  EXPECT_LT(far, 1e-9 * p.minRadius());
}

TEST(Removal, RecordsPhiAfterEachRemovalAndRelaxation) {
  Scene s = smallPile(200, 10);
  s.kind = SceneKind::Removal;
  s.removal.removals = 4;
  Lattice lat = triangularLattice(s.particles);
  Simulation sim(s, lat.particles, lat.box_width);
  std::vector<RemovalRecord> rows;
  const auto out = removalRelaxation(sim, nullptr, [&](const RemovalRecord& r) { rows.push_back(r); });
  ASSERT_EQ(out.size(), 5u);
  ASSERT_EQ(rows.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(out[k].removed, k);
    EXPECT_EQ(out[k].particles, 200 - k);
    EXPECT_GT(out[k].phi, 0.7);
    EXPECT_EQ(out[k].layers.size(), 8u);
  }
  EXPECT_EQ(sim.scene().contact.mu, 0.4) << "friction restored after pouring with mu = 0";
}

}  // namespace
}  // namespace rhizodem
