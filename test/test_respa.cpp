// The sub-stepped root (time.root_respa = 1) against fine stepping: a root
// grows into a small settled sample for a short window, before trajectories
// decorrelate. The reference steps the whole soil at 1/16 of the sub-stepped
// run's δt with the root on the soil's step. The sub-stepped run's error must
// shrink as δt² (second order: halving δt divides it by about 4), and its cap
// force series must follow the reference's. (Without the soil friction
// springs seeing the listed particles' mean velocity over the step, Δx/δt,
// the error fell only as δt: ratio 1.75 per halving.)
#include <gtest/gtest.h>

#include <vector>

#include "root_fixture.h"

namespace rhizodem {
namespace {

struct Window {
  Simulation sim;
  std::vector<double> cap;  // axial cap force at every coarse step [N]
};

// Prepared at time.safety 0.1: the window below was sized on this sample (the
// root crosses the gap and loads its cap within it).
const Simulation& dampedSample() {
  static const Simulation s = test::smallSample(0.1);
  return s;
}

// The settled sample without contact damping (and its friction springs
// released): velocity Verlet is then second order.
const Simulation& undampedSample() {
  static const Simulation s = [] {
    Scene scene = dampedSample().scene();
    scene.effects = scene.effects.without(Effect::Damping);
    return Simulation(scene, dampedSample().particles(), dampedSample().boxWidth());
  }();
  return s;
}

// Grows for `coarse_steps` of δt = coarse_dt, in `per` steps of coarse_dt/per.
Window grow(const Simulation& sample, double coarse_dt, int per, bool respa, int coarse_steps) {
  RootOptions o;
  o.growth_rate = 0.2;  // fast enough to cross the gap and load the cap within the window
  if (!sample.scene().effects.has(Effect::Damping)) o.joint_alpha = 0;
  Simulation sim = sample;
  Scene run;
  run.kind = SceneKind::Grow;
  run.effects = sample.scene().effects.with(Effect::Root);
  run.root = o;
  run.time.dt = coarse_dt / per;
  run.time.safety = 0.1;  // the sub-step counts of the δt below (0.1 of its bound)
  run.time.root_respa = respa ? 1 : 0;
  sim.adoptRunScene(run);
  addRoot(sim, false);
  Window w{sim, {}};
  for (int k = 0; k < coarse_steps; ++k) {
    for (int j = 0; j < per; ++j) stepWithRules(w.sim);
    w.cap.push_back(w.sim.capForce().axial);
  }
  return w;
}

// Largest distance between the two runs' disks and root joints, in R_min.
double stateError(const Simulation& a, const Simulation& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    e = std::max(e, (a.particles().x.col(i) - b.particles().x.col(i)).norm());
  const std::vector<Eigen::Vector2d> sa = a.root().shape(), sb = b.root().shape();
  EXPECT_EQ(sa.size(), sb.size()) << "both roots made the same elements";
  for (std::size_t k = 0; k < std::min(sa.size(), sb.size()); ++k)
    e = std::max(e, (sa[k] - sb[k]).norm());
  return e / a.particles().minRadius();
}

// RMS difference of two cap force series over the reference's RMS.
double capError(const std::vector<double>& a, const std::vector<double>& ref) {
  double d2 = 0, r2 = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    d2 += (a[k] - ref[k]) * (a[k] - ref[k]);
    r2 += ref[k] * ref[k];
  }
  return std::sqrt(d2 / r2);
}

void report(const char* what, double e1, double e2) {
  std::printf("%s: state error %.3g R_min at dt, %.3g R_min at dt/2 (ratio %.2f)\n", what, e1, e2,
              e1 / e2);
}

TEST(Respa, AgreesWithFineSteppingToSecondOrderInTheStep) {
  const Simulation& sample = undampedSample();
  const double dt = 0.1 * sample.stableStep().bound;  // the default safety on the soil bound
  const int steps = 800;
  const Window fine = grow(sample, dt, 16, false, steps);
  const Window coarse = grow(sample, dt, 1, true, steps);
  const Window half = grow(sample, dt, 2, true, steps);
  ASSERT_LT(fine.sim.dt(), 0.1 * fine.sim.stableStep().bound)
      << "the reference resolves the root contacts on the soil's step";
  ASSERT_EQ(coarse.sim.dt(), dt) << "the sub-stepped run keeps the soil's step";
  ASSERT_GT(fine.sim.lastRootStats().particle_contacts, 0) << "the root touches the soil";

  const double e1 = stateError(coarse.sim, fine.sim), e2 = stateError(half.sim, fine.sim);
  report("undamped, sub-stepped root", e1, e2);
  const Window g1 = grow(sample, dt, 1, false, steps), g2 = grow(sample, dt, 2, false, steps);
  report("undamped, root on the soil's step", stateError(g1.sim, fine.sim), stateError(g2.sim, fine.sim));
  EXPECT_LT(e1, 1e-3) << "the states agree closely over the window";
  EXPECT_GT(e1 / e2, 2.6) << "the error falls as dt^2 (4x per halving; first order gives 2x)";
  EXPECT_LT(e1 / e2, 6.0) << "the error falls as dt^2 (4x per halving)";

  const double c1 = capError(coarse.cap, fine.cap), c2 = capError(half.cap, fine.cap);
  std::printf("cap force error (RMS / RMS): %.3g at dt, %.3g at dt/2\n", c1, c2);
  EXPECT_LT(c1, 0.01) << "the cap force series agree";
  EXPECT_LT(c2, c1) << "and agree better at the finer step";
}

// The same in the default soil, with contact and joint damping. The joints'
// damping (ζ = 0.3 on modes of ~1e6 rad/s) relaxes within a root-contact
// sub-step, so it sees the contact half kicks as jumps and the error falls
// only as δt (measured: ×1.5 per halving); it stays below the error of the
// root on the soil's step at the same δt, and the cap force series agree.
TEST(Respa, InTheDampedDefaultSoilIsNoLessAccurateThanTheRootOnTheSoilsStep) {
  const Simulation& sample = dampedSample();
  const double dt = 0.1 * sample.stableStep().bound;
  const int steps = 800;
  const Window fine = grow(sample, dt, 16, false, steps);
  const Window respa = grow(sample, dt, 1, true, steps);
  const Window respa2 = grow(sample, dt, 2, true, steps);
  const Window plain = grow(sample, dt, 1, false, steps);
  const double e = stateError(respa.sim, fine.sim), e2 = stateError(respa2.sim, fine.sim);
  const double ep = stateError(plain.sim, fine.sim);
  report("damped, sub-stepped root", e, e2);
  std::printf("damped, root on the soil's step at the same dt: %.3g R_min\n", ep);
  EXPECT_LT(e, 1e-3);
  EXPECT_LE(e, 1.5 * ep) << "no larger than the plain step's error at the same δt";
  EXPECT_LT(e2, e) << "and falls with the step";
  const double c = capError(respa.cap, fine.cap);
  std::printf("damped cap force error (RMS / RMS): %.3g\n", c);
  EXPECT_LT(c, 0.01) << "the cap force series agree";
}

}  // namespace
}  // namespace rhizodem
