// Root–particle contacts: geometry, the gap parameter, deflection by and
// pushing of disks, and the penetrometer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rhizodem/core/growth.h"
#include "rhizodem/core/geometry.h"
#include "rhizodem/core/neighbor_list.h"
#include "rhizodem/core/root_coupling.h"
#include "root_fixture.h"

namespace rhizodem {
namespace {

using test::growTo;

TEST(RootGeometry, ClosestPointsMatchBruteForceOnRandomCases) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int samples = 4000;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector2d a(u(rng), u(rng)), b = a + 0.5 * Eigen::Vector2d(u(rng), u(rng));
    const Eigen::Vector2d p(u(rng), u(rng));
    const double t = closestOnSegment(a, b, p);
    double best = INFINITY;
    for (int i = 0; i <= samples; ++i)
      best = std::min(best, (a + (double(i) / samples) * (b - a) - p).norm());
    EXPECT_LE((a + t * (b - a) - p).norm(), best + 1e-12) << "case " << k;
    EXPECT_NEAR((a + t * (b - a) - p).norm(), best, 1e-3 * (b - a).norm()) << "case " << k;

    const Eigen::Vector2d c(u(rng), u(rng)), d = c + 0.5 * Eigen::Vector2d(u(rng), u(rng));
    double s, tt;
    closestSegmentSegment(a, b, c, d, s, tt);
    const double got = (a + s * (b - a) - c - tt * (d - c)).norm();
    double brute = INFINITY;
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 200; ++j)
        brute = std::min(brute, (a + (i / 200.0) * (b - a) - c - (j / 200.0) * (d - c)).norm());
    EXPECT_LE(got, brute + 1e-12) << "segment case " << k;
    EXPECT_NEAR(got, brute, 1e-2 * ((b - a).norm() + (d - c).norm())) << "segment case " << k;
  }
}

TEST(RootGeometry, SpherolineMassAndInertiaMatchARasterIntegration) {
  const double L = 1e-3, R = 0.5e-3, rho = 1000;
  const int n = 1000;
  const double h = (L + 2 * R) / n;
  double m = 0, inertia = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -L / 2 - R + (i + 0.5) * h, y = -R + (j + 0.5) * h * (2 * R) / (L + 2 * R);
      const double cell = h * h * (2 * R) / (L + 2 * R);
      const double dx = std::max(0.0, std::fabs(x) - L / 2);
      if (dx * dx + y * y > R * R) continue;
      m += rho * cell;
      inertia += rho * cell * (x * x + y * y);
    }
  EXPECT_NEAR(spherolineMass(L, R, rho), m, 2e-3 * m);
  EXPECT_NEAR(spherolineInertia(L, R, rho), inertia, 3e-3 * inertia);
  EXPECT_NEAR(spherolineInertia(0, R, rho), 0.5 * spherolineMass(0, R, rho) * R * R, 1e-20);
}

// Two touching disks (radius 1.5 mm) across the root's path, 5 mm below the seed.
struct GapRun {
  std::int64_t max_contacts = 0;
  double final_separation = 0, tip_depth = 0;
};

GapRun growBetweenTwoDisks(double s, bool fixed) {
  Scene scene = test::rootScene();
  scene.root.gap_ratio = s;
  const double R = 1.5e-3, x0 = 0.02, y0 = 0.01;
  Simulation sim(scene, test::disksAt({{x0 - R, y0, R}, {x0 + R, y0, R}}, fixed), 0.04);
  addRoot(sim, false, Eigen::Vector2d(x0, y0 + 5e-3));
  GapRun out;
  while (sim.capForce().depth < 10e-3) {
    stepWithRules(sim);
    out.max_contacts = std::max<std::int64_t>(out.max_contacts, sim.lastRootStats().particle_contacts);
  }
  out.final_separation = (sim.particles().x.col(1) - sim.particles().x.col(0)).norm();
  out.tip_depth = sim.capForce().depth;
  return out;
}

TEST(RootGap, WithSBelowOneTheRootPassesBetweenTouchingDisksWithoutTouching) {
  const GapRun r = growBetweenTwoDisks(0.8, true);  // d_gap = 1.25 mm > d_root
  EXPECT_EQ(r.max_contacts, 0);
  EXPECT_GE(r.tip_depth, 10e-3);
}

TEST(RootGap, WithSAboveOneTheRootMustPushTheDisksApart) {
  const GapRun r = growBetweenTwoDisks(1.54, false);  // d_gap = 0.65 mm < d_root
  EXPECT_GT(r.max_contacts, 0);
  const double d_root = 1e-3, d_gap = d_root / 1.54;
  EXPECT_GT(r.final_separation, 3e-3 + 0.9 * (d_root - d_gap)) << "the disks were pushed apart";
}

TEST(RootDeflection, ASoftRootIsDeflectedByAFixedDiskInItsPath) {
  Scene scene = test::rootScene(1e-4);
  const double x0 = 0.02, y0 = 0.01;
  Simulation sim(scene, test::disksAt({{x0 + 0.8e-3, y0, 1.5e-3}}, true), 0.04);
  addRoot(sim, false, Eigen::Vector2d(x0, y0 + 4e-3));
  growTo(sim, 9e-3);
  const Root& r = sim.root();
  EXPECT_LT(r.tip().x(), x0 - 1e-3) << "the tip went round the disk on the free side";
  EXPECT_LT(r.tip().y(), y0) << "and passed below it";
  EXPECT_GT(sim.capForce().depth, 8e-3);
}

TEST(RootDeflection, AStiffRootPushesAFreeDiskAway) {
  Scene scene = test::rootScene(10.0);
  const double x0 = 0.02, y0 = 0.01;
  Simulation sim(scene, test::disksAt({{x0 + 0.5e-3, y0, 1.5e-3}}, false), 0.04);
  addRoot(sim, false, Eigen::Vector2d(x0, y0 + 4e-3));
  growTo(sim, 7e-3);
  EXPECT_GT((sim.particles().x.col(0) - Eigen::Vector2d(x0 + 0.5e-3, y0)).norm(), 1e-3)
      << "the disk was pushed out of the way";
  EXPECT_NEAR(sim.root().tip().x(), x0, 0.2e-3) << "the stiff root stays nearly straight";
}

TEST(Penetrometer, ResistsMoreThanASoftRootInTheSameSample) {
  const Simulation sample = test::smallSample();
  RootOptions o;
  o.tau_over_tg = 5;
  o.max_depth = 8e-3;
  o.kb = 0.01;
  Simulation bar = test::plantedIn(sample, o, SceneKind::Penetrometer);
  Simulation soft = test::plantedIn(sample, o, SceneKind::Grow);
  const GrowthSummary hb = runGrowth(bar, {}, nullptr);
  const GrowthSummary sb = runGrowth(soft, {}, nullptr);
  EXPECT_EQ(hb.stop_reason, "depth");
  EXPECT_EQ(sb.stop_reason, "depth");
  EXPECT_EQ(bar.root().elements(), 1) << "the bar never splits";
  EXPECT_NEAR(bar.root().meristem().alpha, -M_PI / 2, 0.0) << "and never turns";
  EXPECT_GT(hb.mean_f, 0.0);
  EXPECT_GT(hb.mean_f, sb.mean_f) << "hardness H = the bar's mean force exceeds the soft root's";
}

// The pair list looked up in the soil's cell grid is the scan of every
// particle against every body (docs/MODEL.md §6.4), in (particle, body)
// order, also after the particles moved since the grid was binned.
TEST(RootPairList, EqualsTheScanOfEveryParticleAgainstEveryBody) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double w = 0.04, h = 0.03, skin = 4e-4, shrink = 0.3e-3;
  Particles p;
  p.resize(2000);
  for (int i = 0; i < 2000; ++i) {
    p.x(0, i) = w * u(rng);
    p.x(1, i) = h * u(rng);
    p.setDisk(static_cast<std::size_t>(i), 0.5e-3 + 1e-3 * u(rng), 2600);
  }
  NeighborList soil;
  soil.configure(skin, 0.0, w);
  soil.build(p);
  for (int i = 0; i < 2000; ++i) {  // moves of up to half a skin, as between rebuilds
    const double a = 2 * M_PI * u(rng), d = 0.5 * skin * u(rng);
    p.x.col(i) += d * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  RootOptions o;
  Root root(o, false, Eigen::Vector2d(0.5 * w, 0.9 * h), 1e6, 0.01);
  RootBody proto = root.bodies[1];
  Eigen::Vector2d tip = root.bodies[0].c;
  for (int k = 0; k < 12; ++k) {  // a wavy root, partly above the disks' grid
    RootBody b = proto;
    b.alpha = -M_PI / 2 + 0.8 * std::sin(k);
    b.length = k == 11 ? 0.4e-3 : o.element_length;
    b.c = tip + 0.5 * b.length * b.axis();
    tip = b.c + 0.5 * b.length * b.axis();
    root.bodies.push_back(b);
  }
  root.bodies[2].c.y() += 0.2 * h;
  ContactCoefficients coef;
  coef.kn = 1e6;
  coef.dt = 1e-6;
  coef.box_width = w;
  RootCoupling c;
  c.configure(coef, EffectSet().with(Effect::Elastic).with(Effect::Root), shrink, 0.0, 0.4, skin,
              Eigen::Vector2d(0.0, -9.81));
  c.build(root, p, soil);
  const RootCoupling::State got = c.state();

  std::vector<int> part, body;
  const double rr = root.radius();
  Eigen::Vector2d lo = root.bodies[0].c, hi = lo;
  for (const RootBody& b : root.bodies) {
    lo = lo.cwiseMin(b.start()).cwiseMin(b.end());
    hi = hi.cwiseMax(b.start()).cwiseMax(b.end());
  }
  lo.array() -= rr + p.maxRadius() + skin;
  hi.array() += rr + p.maxRadius() + skin;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d x = p.x.col(i);
    if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) continue;
    const double reach = p.radius[i] - shrink + rr + skin;
    for (std::size_t b = 0; b < root.bodies.size(); ++b) {
      const Eigen::Vector2d a = root.bodies[b].start(), e = root.bodies[b].end();
      const Eigen::Vector2d q = a + closestOnSegment(a, e, x) * (e - a);
      if ((x - q).squaredNorm() >= reach * reach) continue;
      part.push_back(i);
      body.push_back(static_cast<int>(b));
    }
  }
  EXPECT_GT(part.size(), 50u);
  EXPECT_EQ(got.part, part);
  EXPECT_EQ(got.body, body);
}

// Simulation::edit: a disk placed by hand beside the root is in the root's
// pair list and pushed at once (the lists and forces follow the change); a
// change of the disk count is refused and undone.
TEST(RootContact, ADiskPlacedByEditIsListedAndPushedAtOnce) {
  const double r = 1.5e-3;
  Scene scene = test::rootScene(1.0, 0.05);
  Simulation sim(scene, test::disks({{0.9, 0.9, r}}), 1.0);
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  EXPECT_TRUE(sim.rootCoupling().particles().empty());
  const Eigen::Vector2d c = sim.root().bodies[sim.root().meristemIndex()].c;
  // Against the root a disk has its reduced radius R_p − d_gap/2
  // (docs/MODEL.md §6.4).
  const double reduced = r - sim.root().radius() / scene.root.gap_ratio, overlap = 1e-5;
  sim.edit([&](Particles& p, Root* root) {
    ASSERT_NE(root, nullptr);
    p.x.col(0) = c + Eigen::Vector2d(sim.root().radius() + reduced - overlap, 0.0);
  });
  ASSERT_EQ(sim.rootCoupling().particles().size(), 1u);
  EXPECT_GE(sim.lastRootStats().particle_contacts, 1);
  EXPECT_LT(sim.capForce().force.x(), 0.0) << "the disk pushes the meristem along -x";
  const Eigen::Vector2d x = sim.particles().x.col(0);
  try {
    sim.edit([](Particles& p, Root*) { p.removeSwapLast(0); });
    FAIL() << "a change of the disk count was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("removeParticle"), std::string::npos) << e.what();
  }
  ASSERT_EQ(sim.particles().size(), 1u);
  EXPECT_EQ(Eigen::Vector2d(sim.particles().x.col(0)), x);
}

}  // namespace
}  // namespace rhizodem
