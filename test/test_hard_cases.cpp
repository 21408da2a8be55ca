// The hard-case suite of docs/HARD_CASES.md (scripts/hard_cases_doc.py): scenes
// at the edges of what the model is built for. Each ends stable (finite state,
// overlaps under their guard, sensible physics) or with a clean stop (a
// SimulationError naming body and quantity) or a refusal before the first
// step (a ConfigError naming the key and its bound), never with NaN. Each
// prints its outcome and a measured margin on a HARDCASE line.
// Expectations come from the run's own δt (sim.dt(), sim.stableStep()), not
// from today's numbers, so a new time-step policy keeps them valid.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "hard_case_report.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth.h"
#include "rhizodem/core/lattice.h"
#include "rhizodem/core/sedimentation.h"
#include "rhizodem/io/scene_yaml.h"
#include "stability_scenes.h"

namespace rhizodem {
namespace {

using test::reportHardCase;

const Simulation& sample() {
  static const Simulation s = test::smallSample();
  return s;
}

// How a run ended, with the largest overlaps it met (soil: in R_min; root:
// in min(R_min, R_r)) and the error that stopped it, if any.
struct CaseRun {
  bool stopped = false;
  std::string message;
  bool finite = true;
  std::int64_t steps = 0;
  double soil_overlap = 0, root_overlap = 0;
  double maxOverlap() const { return std::max(soil_overlap, root_overlap); }
};

// Steps until `done` says so or `max_steps` passed; a SimulationError ends
// the run (stopped).
CaseRun runUntil(Simulation& sim, std::int64_t max_steps, const std::function<bool()>& done) {
  CaseRun r;
  const double r_min = sim.particles().minRadius();
  const auto measure = [&] {
    r.soil_overlap = std::max(r.soil_overlap, -sim.lastForceStats().min_gap / r_min);
    if (sim.hasRoot())
      r.root_overlap = std::max(r.root_overlap, -sim.lastRootStats().min_gap /
                                                    std::min(r_min, sim.root().radius()));
  };
  try {
    while (r.steps < max_steps && !done()) {
      ++r.steps;
      stepWithRules(sim);
      measure();
    }
  } catch (const SimulationError& e) {
    r.stopped = true;
    r.message = e.what();
    measure();  // the forces of the step that stopped
  }
  r.finite = test::allFinite(sim);
  return r;
}

CaseRun runSteps(Simulation& sim, std::int64_t steps) {
  return runUntil(sim, steps, [] { return false; });
}

std::int64_t stepsFor(const Simulation& sim, double seconds) {
  return static_cast<std::int64_t>(std::ceil(seconds / sim.dt()));
}

double guard(const Simulation& sim) { return sim.scene().diagnostics.max_overlap; }

void expectInTheBox(const Simulation& sim) {
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GT(p.x(0, i), 0.0) << "particle " << i;
    EXPECT_LT(p.x(0, i), sim.boxWidth()) << "particle " << i;
    EXPECT_GT(p.x(1, i), 0.0) << "particle " << i;
  }
}

// A clean stop: the core's diagnosis, naming a body and the quantity, with
// the state still finite.
void expectCleanStop(const CaseRun& r, const std::string& body, const std::string& quantity) {
  ASSERT_TRUE(r.stopped);
  EXPECT_NE(r.message.find("unstable run"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(body), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(quantity), std::string::npos) << r.message;
  EXPECT_TRUE(r.finite) << "stopped before the state went non-finite";
}

// ---------------------------------------------------------------------------
// A sample with initial overlaps up to 20 % of R_min: the settled bed with
// every radius grown so that its largest overlap is 0.2 R_min. The stored
// elastic energy throws disks out at ~10 √(g⟨d⟩); damping takes it out and
// the bed comes back to rest, every overlap under the guard all along.
TEST(HardCases, InitialOverlapsOf20PercentOfRminRelaxToRest) {
  const Simulation& bed = sample();
  Particles p = bed.particles();
  const double r_min = p.minRadius(), target = 0.2;
  double pair_overlap = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      pair_overlap = std::max(pair_overlap, p.radius[i] + p.radius[j] -
                                                (p.x.col(i) - p.x.col(j)).norm());
  // A contact's overlap grows by 2Δ, R_min by Δ.
  const double grow = (target * r_min - pair_overlap) / (2.0 - target);
  const double density = bed.scene().particles.density;
  for (std::size_t i = 0; i < p.size(); ++i) p.setDisk(i, p.radius[i] + grow, density);
  Simulation sim(bed.scene(), p, bed.boxWidth());
  const double initial = -sim.lastForceStats().min_gap / sim.particles().minRadius();
  EXPECT_NEAR(initial, target, 1e-9);

  // The stored energy throws disks tens of centimetres up (≈ 6 √(g⟨d⟩) at
  // first); they are back at rest after about 30 t_g.
  CaseRun r;
  double highest = 0, rest_tg = 0;
  const std::int64_t chunk = stepsFor(sim, sim.relaxationTime());
  for (int tg = 1; tg <= 60 && !r.stopped; ++tg) {
    const CaseRun part = runSteps(sim, chunk);
    r.steps += part.steps;
    r.soil_overlap = std::max(r.soil_overlap, part.soil_overlap);
    r.stopped = part.stopped;
    r.message = part.message;
    r.finite = part.finite;
    highest = std::max(highest, sim.particles().x.row(1).maxCoeff());
    rest_tg = tg;
    if (sim.diagnostics().mean_speed_ratio < 0.05) break;
  }
  std::printf("initial overlaps: highest disk %g m, mean speed < 0.05 sqrt(g<d>) after %g t_g\n",
              highest, rest_tg);
  EXPECT_FALSE(r.stopped) << r.message;
  EXPECT_TRUE(r.finite);
  EXPECT_LT(r.soil_overlap, guard(sim));
  expectInTheBox(sim);
  const Diagnostics d = sim.diagnostics();
  EXPECT_LT(d.max_overlap_ratio, 0.05) << "the overlaps relaxed";
  EXPECT_LT(d.mean_speed_ratio, 0.05) << "the bed came back to rest";
  reportHardCase("initial_overlap_0.2Rmin", r.stopped ? "clean_stop" : "stable",
                 r.soil_overlap / guard(sim), "max overlap / diagnostics.max_overlap",
                 sim.particles().size(), r.steps);
}

// ---------------------------------------------------------------------------
// A disk fired at the root at 10 √(g⟨d⟩), sideways, at a mature element or
// at the meristem just after it was born (the lightest root body). The root
// is held by its joints: the disk bounces off, the overlap stays bounded.
class FiredParticle : public ::testing::TestWithParam<bool> {};

TEST_P(FiredParticle, BouncesOffTheRoot) {
  const bool at_meristem = GetParam();
  const double r = 1.5e-3;
  Scene scene = test::rootScene(1.0, 0.05);
  Simulation sim(scene, test::disks({{0.9, 0.9, r}}), 1.0);
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  while (sim.root().elements() < 4) stepWithRules(sim);
  const std::size_t target = at_meristem ? sim.root().meristemIndex() : 2;
  const Eigen::Vector2d aim = sim.root().bodies[target].c;
  const double speed = 10 * std::sqrt(scene.gravity * sim.particles().meanDiameter());
  const double gap = 1e-3;
  sim.edit([&](Particles& p, Root*) {
    p.x.col(0) = aim - Eigen::Vector2d(sim.root().radius() + r + gap, 0.0);
    p.v.col(0) = Eigen::Vector2d(speed, 0.0);
  });

  int contacts = 0;
  const std::int64_t steps = stepsFor(sim, 4 * gap / speed);
  CaseRun run;
  const double r_min = sim.particles().minRadius();
  try {
    for (; run.steps < steps; ++run.steps) {
      stepWithRules(sim);
      contacts = std::max<int>(contacts, sim.lastRootStats().particle_contacts);
      run.root_overlap = std::max(run.root_overlap, -sim.lastRootStats().min_gap /
                                                        std::min(r_min, sim.root().radius()));
    }
  } catch (const SimulationError& e) {
    run.stopped = true;
    run.message = e.what();
  }
  run.finite = test::allFinite(sim);
  EXPECT_FALSE(run.stopped) << run.message;
  EXPECT_TRUE(run.finite);
  EXPECT_GT(contacts, 0) << "the disk reached the root";
  EXPECT_LT(sim.particles().v(0, 0), 0.0) << "the disk bounced back";
  EXPECT_LT(sim.particles().v.col(0).norm(), speed) << "no energy from nowhere";
  EXPECT_LT(run.root_overlap, guard(sim));
  for (const RootBody& b : sim.root().bodies) EXPECT_LT(std::fabs(b.c.x() - 0.5), 2e-3);
  reportHardCase(at_meristem ? "fired_particle_meristem" : "fired_particle_mature",
                 run.stopped ? "clean_stop" : "stable", run.root_overlap / guard(sim),
                 "max root overlap / diagnostics.max_overlap", sim.particles().size(), run.steps);
}

INSTANTIATE_TEST_SUITE_P(Target, FiredParticle, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "meristem" : "mature"; });

// ---------------------------------------------------------------------------
// A root growing into a strongly cohesive clump: 18 touching disks in four
// hexagonal rows on the floor, bonded by an adhesion of cohesion_mg ⟨m⟩g
// (0: the cohesionless control), the seed above the gap between the two
// middle disks of the top row. The root wedges the clump open and goes in,
// or stops cleanly on the overlap guard once it pushes harder than K_n holds.
class CohesiveClump : public ::testing::TestWithParam<double> {};

TEST_P(CohesiveClump, IsPenetratedOrStopsTheRootCleanly) {
  const double r = 1.5e-3, width = 0.03, xc = width / 2;
  Scene scene;
  scene.kind = SceneKind::Grow;
  scene.effects = test::effects(
      {Effect::Damping, Effect::Friction, Effect::Cohesion, Effect::Gravity, Effect::Root});
  scene.contact.cohesion_mg = GetParam();
  scene.contact.debond_distance = 0.05 * r;
  scene.root.tau_over_tg = 5;
  scene.root.max_depth = 2 * 2 * r;
  scene.root.floor_margin_d = 0.5;
  Particles p;
  p.resize(18);
  std::size_t k = 0;
  for (int row = 0; row < 4; ++row)
    for (int i = 0; i < (row % 2 ? 4 : 5); ++i, ++k) {
      p.x(0, k) = xc + (i - (row % 2 ? 1.5 : 2.0)) * 2 * r;
      p.x(1, k) = r + row * std::sqrt(3.0) * r;
      p.setDisk(k, r, scene.particles.density);
    }
  Simulation sim(scene, p, width);
  // Let gravity and the bonds find their rest before the root comes.
  const CaseRun rest = runSteps(sim, stepsFor(sim, 0.02));
  ASSERT_FALSE(rest.stopped) << rest.message;
  const double top = sim.particles().x.row(1).maxCoeff() + r;
  addRoot(sim, false);

  CaseRun run;
  double penetration = 0;
  GrowthSummary s;
  RootObserver obs;
  const double r_min = sim.particles().minRadius(), scale = std::min(r_min, sim.root().radius());
  obs.on_cap = [&](const CapForce& c) {
    ++run.steps;
    run.soil_overlap = std::max(run.soil_overlap, -sim.lastForceStats().min_gap / r_min);
    run.root_overlap = std::max(run.root_overlap, -sim.lastRootStats().min_gap / scale);
    penetration = std::max(penetration, top - c.tip.y());
  };
  try {
    s = runGrowth(sim, obs, nullptr);
  } catch (const SimulationError& e) {
    run.stopped = true;
    run.message = e.what();
  }
  run.finite = test::allFinite(sim);
  EXPECT_TRUE(run.finite);
  const double d = 2 * r;
  // Without cohesion the root goes through (the control); bonded, it wedges
  // the top row open and gets in by about one <d> at least.
  if (GetParam() == 0) {
    EXPECT_FALSE(run.stopped) << run.message;
  }
  EXPECT_GT(penetration, 0.5 * d) << "the tip went into the clump";
  if (run.stopped) {
    expectCleanStop(run, "root body", "min(R_min, R_r), above diagnostics.max_overlap");
  } else {
    EXPECT_TRUE(s.stop_reason == "depth" || s.stop_reason == "floor") << s.stop_reason;
    EXPECT_LT(run.maxOverlap(), guard(sim));
  }
  expectInTheBox(sim);
  char name[64];
  std::snprintf(name, sizeof name, "cohesive_clump_%gmg", GetParam());
  reportHardCase(name, run.stopped ? "clean_stop" : "stable", penetration / d,
                 run.stopped ? "tip depth below the clump's top / <d> when the overlap guard stopped it"
                             : "tip depth below the clump's top / <d> at the end",
                 sim.particles().size(), run.steps);
}

INSTANTIATE_TEST_SUITE_P(CohesionMg, CohesiveClump,
                         ::testing::Values(0.0, 25.0, 50.0, 100.0, 200.0, 400.0, 1000.0),
                         [](const auto& info) { return std::to_string(int(info.param)) + "mg"; });

// ---------------------------------------------------------------------------
// Size ratio R_max/R_min = 10 with a root: a small bed from the lattice with
// every third disk at R_min = 0.2 mm and the rest drawn up to R_max = 2 mm.
// The default root (d_gap/2 = 0.32 mm ≥ R_min) is refused up front; a root
// of 0.5 mm grows 4 mm in it.
TEST(HardCases, SizeRatio10WithARoot) {
  Scene scene;
  scene.particles.count = 60;
  scene.particles.columns = 8;
  scene.particles.r_min = 2e-4;
  scene.particles.r_max = 2e-3;
  Lattice lat = triangularLattice(scene.particles);
  for (int k = 0; k < scene.particles.count; ++k)
    if (k % 3 == 1) lat.particles.setDisk(k, scene.particles.r_min, scene.particles.density);
  lat.particles.setDisk(0, scene.particles.r_max, scene.particles.density);
  Simulation bed(scene, lat.particles, lat.box_width);
  const SettleResult settled = settle(bed, "size ratio 10", nullptr);
  ASSERT_DOUBLE_EQ(bed.particles().maxRadius() / bed.particles().minRadius(), 10.0);

  try {
    test::plantedIn(bed, RootOptions{}, SceneKind::Grow);
    ADD_FAILURE() << "the default root was accepted with d_gap/2 >= R_min";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("root.gap_ratio"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("smallest particle radius"), std::string::npos) << e.what();
    reportHardCase("size_ratio_10_default_root", "refused",
                   0.5e-3 / 1.54 / scene.particles.r_min, "d_gap/2 / R_min (refused at >= 1)",
                   bed.particles().size(), 0);
  }

  RootOptions o;
  o.diameter = 5e-4;
  o.tau_over_tg = 5;
  o.max_depth = 4e-3;
  Simulation sim = test::plantedIn(bed, o, SceneKind::Grow);
  const CaseRun run = runUntil(sim, stepsFor(sim, 3 * o.max_depth / sim.root().growthRate()),
                           [&] { return sim.capForce().depth >= o.max_depth; });
  EXPECT_FALSE(run.stopped) << run.message;
  EXPECT_TRUE(run.finite);
  EXPECT_GE(sim.capForce().depth, o.max_depth);
  EXPECT_LT(run.maxOverlap(), guard(sim));
  expectInTheBox(sim);
  reportHardCase("size_ratio_10_root", run.stopped ? "clean_stop" : "stable",
                 run.maxOverlap() / guard(sim), "max overlap / diagnostics.max_overlap",
                 sim.particles().size(), settled.steps + run.steps);
}

// ---------------------------------------------------------------------------
// K_n from 1e4 to 1e8 N/m with the automatic δt: δt follows 1/√K_n (soil
// alone and with the root), and a shallow bed (80 disks, 8 rows),
// re-equilibrated at the new stiffness, takes a root growing 2 mm, stable.
// The 200-disk bed is too heavy for K_n = 1e4 (see the next case).
const Simulation& shallowBed() {
  static const Simulation s = [] {
    Scene scene;
    scene.particles.count = 80;
    scene.particles.columns = 10;
    return sediment(scene, nullptr);
  }();
  return s;
}

Simulation withKn(const Simulation& bed, double kn) {
  Scene s = bed.scene();
  s.contact.kn = kn;
  return Simulation(s, bed.particles(), bed.boxWidth());
}

class Stiffness : public ::testing::TestWithParam<double> {};

TEST_P(Stiffness, AutomaticStepFollowsKnAndTheRootRunIsStable) {
  const double kn = GetParam(), kn_ref = shallowBed().scene().contact.kn;
  RootOptions o;
  o.tau_over_tg = 5;
  o.max_depth = 2e-3;
  Simulation soil = withKn(shallowBed(), kn);
  const Simulation ref = withKn(shallowBed(), kn_ref);
  EXPECT_DOUBLE_EQ(soil.dt(), soil.scene().time.safety * soil.stableStep().bound);
  EXPECT_NEAR(soil.dt() * std::sqrt(kn) / (ref.dt() * std::sqrt(kn_ref)), 1.0, 1e-9)
      << "δt ∝ 1/√K_n, soil alone";
  const double root_dt_ref = test::plantedIn(ref, o, SceneKind::Grow).dt() * std::sqrt(kn_ref);

  const CaseRun relax = runSteps(soil, stepsFor(soil, 2 * soil.relaxationTime()));
  ASSERT_FALSE(relax.stopped) << relax.message;
  Simulation sim = test::plantedIn(soil, o, SceneKind::Grow);
  if (sim.stepPolicy().growth_capped)  // soft K_n at a large time.safety: the tip's limit
    EXPECT_EQ(sim.dt(), sim.stepPolicy().growth_limit);
  else
    EXPECT_NEAR(sim.dt() * std::sqrt(kn) / root_dt_ref, 1.0, 1e-9) << "δt ∝ 1/√K_n with the root";
  const CaseRun run = runUntil(sim, stepsFor(sim, 3 * o.max_depth / sim.root().growthRate()),
                               [&] { return sim.capForce().depth >= o.max_depth; });
  EXPECT_FALSE(run.stopped) << run.message;
  EXPECT_TRUE(run.finite);
  EXPECT_GE(sim.capForce().depth, o.max_depth);
  const double worst = std::max(relax.soil_overlap, run.maxOverlap());
  EXPECT_LT(worst, guard(sim));
  expectInTheBox(sim);
  char name[64], what[128];
  std::snprintf(name, sizeof name, "kn_1e%d", static_cast<int>(std::lround(std::log10(kn))));
  std::snprintf(what, sizeof what, "max overlap / diagnostics.max_overlap (dt = %.3g s)", sim.dt());
  reportHardCase(name, run.stopped ? "clean_stop" : "stable", worst / guard(sim), what,
                 sim.particles().size(), relax.steps + run.steps);
}

INSTANTIATE_TEST_SUITE_P(KnNPerM, Stiffness, ::testing::Values(1e4, 1e5, 1e6, 1e7, 1e8),
                         [](const auto& info) {
                           return "1e" + std::to_string(int(std::lround(std::log10(info.param))));
                         });

// K_n = 1e4 under the 200-disk bed (20 rows): the bottom contacts need more
// than diagnostics.max_overlap to carry the weight; the run stops on the
// guard naming the disk, the floor and "K_n too soft for the load".
TEST(HardCases, Kn1e4UnderADeepBedStopsCleanly) {
  Simulation soil = withKn(sample(), 1e4);
  const CaseRun run = runSteps(soil, stepsFor(soil, 2 * soil.relaxationTime()));
  expectCleanStop(run, "particle", "K_n too soft for the load");
  reportHardCase("kn_1e4_deep_bed", run.stopped ? "clean_stop" : "stable",
                 run.soil_overlap / guard(soil), "max overlap / diagnostics.max_overlap at the stop",
                 soil.particles().size(), run.steps);
}

// A root pushed through the 200-disk bed at 2 and 10 m/s (400 and 2000 × the
// default's u_g): the automatic δt is capped where the tip would advance more
// than 0.01 min(R_min, R_r) per step, and the run reaches 2 mm or stops
// cleanly on the root's overlap guard, never with NaN.
class FastRoot : public ::testing::TestWithParam<double> {};

TEST_P(FastRoot, HasItsStepCappedAndStaysFinite) {
  RootOptions o;
  o.growth_rate = GetParam();
  o.element_length = 0.1;  // no element matures: the cap, not the element check, is tested
  o.max_depth = 2e-3;
  Simulation sim = test::plantedIn(sample(), o, SceneKind::Grow);
  const double scale = std::min(sim.particles().minRadius(), sim.root().radius());
  EXPECT_TRUE(sim.stepPolicy().growth_capped) << sim.stepPolicy().describe();
  EXPECT_LE(o.growth_rate * sim.dt(), 0.01 * scale);
  const CaseRun run = runUntil(sim, 20000, [&] { return sim.capForce().depth >= o.max_depth; });
  EXPECT_TRUE(run.finite);
  if (run.stopped)
    expectCleanStop(run, "root body", "above diagnostics.max_overlap");
  else
    EXPECT_GE(sim.capForce().depth, o.max_depth);
  expectInTheBox(sim);
  char name[64];
  std::snprintf(name, sizeof name, "fast_root_%g_m_per_s", o.growth_rate);
  reportHardCase(name, run.stopped ? "clean_stop" : "stable", run.maxOverlap() / guard(sim),
                 "max overlap / diagnostics.max_overlap (δt capped by the growth)",
                 sim.particles().size(), run.steps);
}

INSTANTIATE_TEST_SUITE_P(GrowthRate, FastRoot, ::testing::Values(2.0, 10.0),
                         [](const auto& info) {
                           return std::to_string(int(info.param)) + "_m_per_s";
                         });

// ---------------------------------------------------------------------------
// A root at the side wall from its seed: the seed touching the left wall,
// the root grows 5 mm down along it, pushing grains between itself and the
// wall; it stays in the box.
TEST(HardCases, RootAtTheSideWallFromItsSeed) {
  RootOptions o;
  o.seed_x = 0.5 * o.diameter / sample().boxWidth();
  o.tau_over_tg = 5;
  o.max_depth = 5e-3;
  Simulation sim = test::plantedIn(sample(), o, SceneKind::Grow);
  EXPECT_NEAR(sim.root().bodies[0].c.x(), sim.root().radius(), 1e-12);
  const CaseRun run = runUntil(sim, stepsFor(sim, 3 * o.max_depth / sim.root().growthRate()),
                           [&] { return sim.capForce().depth >= o.max_depth; });
  EXPECT_FALSE(run.stopped) << run.message;
  EXPECT_TRUE(run.finite);
  EXPECT_GE(sim.capForce().depth, o.max_depth);
  EXPECT_LT(run.maxOverlap(), guard(sim));
  for (const RootBody& b : sim.root().bodies) EXPECT_GT(b.c.x(), 0.0) << "the root stays in the box";
  expectInTheBox(sim);
  reportHardCase("root_at_side_wall", run.stopped ? "clean_stop" : "stable",
                 run.maxOverlap() / guard(sim), "max overlap / diagnostics.max_overlap",
                 sim.particles().size(), run.steps);
}

// The seed's centre on the wall (root.seed_x = 0): refused before the first
// step, naming root.seed_x and the range that keeps the seed in the box.
TEST(HardCases, RootSeededInTheSideWallIsRefused) {
  RootOptions o;
  o.seed_x = 0;
  try {
    test::plantedIn(sample(), o, SceneKind::Grow);
    FAIL() << "a seed in the wall was accepted";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("root.seed_x = 0 puts the seed"), std::string::npos) << msg;
    EXPECT_NE(msg.find("allowed: "), std::string::npos) << msg;
    const double lowest = 0.5 * o.diameter / sample().boxWidth();
    reportHardCase("root_seeded_in_side_wall", "refused", lowest,
                   "smallest allowed root.seed_x (R_r / box width)", sample().particles().size(), 0);
  }
}

// ---------------------------------------------------------------------------
// Zero gravity. A scene file refuses gravity: 0 (its range is (0, 1000]);
// weightless soil is a scene without the gravity effect, where t_g and ⟨m⟩g
// keep the nominal g as units: the root grows with its u_g from τ/t_g. The
// core API also takes scene.gravity = 0 with the gravity effect: then t_g is
// infinite, so a growth rate from root.tau_over_tg is refused naming
// root.growth_rate, and sample preparation is refused (its criterion is in
// √(g⟨d⟩)); with an explicit root.growth_rate the root grows.
Scene weightlessScene(bool zero_g) {
  Scene s;
  s.kind = SceneKind::Grow;
  s.gravity = zero_g ? 0.0 : s.gravity;
  s.effects = zero_g ? test::effects({Effect::Damping, Effect::Friction, Effect::Gravity, Effect::Root})
                     : test::effects({Effect::Damping, Effect::Friction, Effect::Root});
  s.particles.count = 60;
  s.particles.columns = 10;
  s.root.max_depth = 5e-3;
  return s;
}

TEST(HardCases, ZeroGravityInASceneFileIsRefused) {
  try {
    parseScene("scene: sediment\neffects: [elastic, damping, friction, gravity]\ngravity: 0\n",
               "zero gravity");
    ADD_FAILURE() << "gravity: 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gravity = 0 is out of range"), std::string::npos)
        << e.what();
    reportHardCase("zero_gravity_scene_file", "refused", 0.0, "gravity: 0 (allowed range (0, 1000])",
                   0, 0);
  }
}

TEST(HardCases, ZeroGravityRefusesTauOverTgAndSettling) {
  const Scene s = weightlessScene(true);
  Lattice lat = triangularLattice(s.particles);
  {
    Simulation sim(s, lat.particles, lat.box_width);
    try {
      addRoot(sim, false);
      ADD_FAILURE() << "a growth rate from tau_over_tg was accepted with gravity 0";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("root.growth_rate must be given"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("gravity is 0"), std::string::npos) << e.what();
      reportHardCase("zero_gravity_tau_over_tg", "refused", 0.0,
                     "u_g from root.tau_over_tg with t_g = inf (0 m/s: needs root.growth_rate)",
                     sim.particles().size(), 0);
    }
  }
  Simulation bed(s, lat.particles, lat.box_width);
  try {
    settle(bed, "sediment", nullptr);
    ADD_FAILURE() << "settling was accepted with gravity 0";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("settling needs gravity > 0"), std::string::npos)
        << e.what();
    reportHardCase("zero_gravity_settle", "refused", 0.0,
                   "settling with gravity 0 (criterion in sqrt(g<d>))", bed.particles().size(), 0);
  }
}

// The root grows 5 mm into a weightless cloud of disks (the lattice, never
// settled), pushing them aside.
void growInAWeightlessCloud(bool zero_g, double growth_rate, const std::string& name) {
  Scene s = weightlessScene(zero_g);
  s.root.growth_rate = growth_rate;
  s.root.tau_over_tg = 5;
  Lattice lat = triangularLattice(s.particles);
  Simulation sim(s, lat.particles, lat.box_width);
  addRoot(sim, false);
  if (growth_rate > 0) {
    EXPECT_DOUBLE_EQ(sim.root().growthRate(), growth_rate);
  }
  CaseRun run;
  GrowthSummary g;
  const double r_min = sim.particles().minRadius(), scale = std::min(r_min, sim.root().radius());
  RootObserver obs;
  obs.on_cap = [&](const CapForce&) {
    ++run.steps;
    run.soil_overlap = std::max(run.soil_overlap, -sim.lastForceStats().min_gap / r_min);
    run.root_overlap = std::max(run.root_overlap, -sim.lastRootStats().min_gap / scale);
  };
  try {
    g = runGrowth(sim, obs, nullptr);
  } catch (const SimulationError& e) {
    run.stopped = true;
    run.message = e.what();
  }
  run.finite = test::allFinite(sim);
  EXPECT_FALSE(run.stopped) << run.message;
  EXPECT_TRUE(run.finite);
  EXPECT_EQ(g.stop_reason, "depth");
  EXPECT_GT(g.samples, 0) << "the cap met the disks";
  EXPECT_LT(run.maxOverlap(), guard(sim));
  const std::string summary = formatGrowthSummary(g);
  EXPECT_EQ(summary.find("nan"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("inf"), std::string::npos) << summary;
  reportHardCase(name, run.stopped ? "clean_stop" : "stable", run.maxOverlap() / guard(sim),
                 "max overlap / diagnostics.max_overlap", sim.particles().size(), run.steps);
}

TEST(HardCases, WeightlessSoilWithoutTheGravityEffect) {
  growInAWeightlessCloud(false, 0.0, "weightless_no_gravity_effect");
}

TEST(HardCases, ZeroGravityRootWithAGivenGrowthRate) {
  growInAWeightlessCloud(true, 0.05, "zero_gravity_root");
}

}  // namespace
}  // namespace rhizodem
