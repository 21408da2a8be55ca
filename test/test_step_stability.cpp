// Instability begins near the predicted bound: for the soil contact, a joint
// spring and a root contact, a run at 0.8 × its bound is stable and a run at
// 1.5 × stops with the core's diagnosis (step, body, quantity), never with
// NaN; a settled bed shows why a user-given δt is held to kSafeStepFraction.
// Measured onsets (first fraction that stops, in steps of 0.05): soil contact
// 1.00 undamped and 1.10 damped, joint spring 1.35 (a 5-element root), root
// contact 1.10; a settled bed heats up from 0.66.
#include <gtest/gtest.h>

#include "hard_case_report.h"
#include "stability_scenes.h"

namespace rhizodem {
namespace {

using test::StabilityRun;

// The HARDCASE line of a run at a fraction of its bound.
void report(const std::string& name, const StabilityRun& r, const Simulation& sim) {
  if (r.stopped)
    test::reportHardCase(name, "clean_stop", static_cast<double>(r.steps),
                         "steps from the kick to the stop", sim.particles().size(), r.steps);
  else
    test::reportHardCase(name, "stable", r.max_overlap / sim.scene().diagnostics.max_overlap,
                         "max overlap / diagnostics.max_overlap", sim.particles().size(), r.steps);
}

void expectStable(const StabilityRun& r, double max_overlap) {
  EXPECT_FALSE(r.stopped) << r.message;
  EXPECT_TRUE(r.finite);
  EXPECT_LT(r.max_overlap, max_overlap) << "the oscillation stays at its start amplitude";
}

void expectDiagnosis(const StabilityRun& r, const std::string& body, const std::string& quantity) {
  ASSERT_TRUE(r.stopped) << "the unstable run did not stop";
  EXPECT_NE(r.message.find("unstable run: at step "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(body), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(quantity), std::string::npos) << r.message;
  EXPECT_TRUE(r.finite) << "stopped before the state went non-finite";
  EXPECT_LT(r.steps, 1000) << "an unstable mode grows within a few steps";
}

class SoilContactStep : public ::testing::TestWithParam<bool> {};

TEST_P(SoilContactStep, StableAt08AndStopsAt15OfTheBound) {
  const std::string name = GetParam() ? "soil_contact_damped" : "soil_contact_undamped";
  Simulation stable = test::soilContactAt(0.8, GetParam());
  const StabilityRun a = test::runSteps(stable, 2000);
  expectStable(a, test::kSoilSqueeze / test::kSoilR + 0.01);
  report(name + "_0.8x_bound", a, stable);
  Simulation unstable = test::soilContactAt(1.5, GetParam());
  const StabilityRun b = test::runSteps(unstable, 2000);
  expectDiagnosis(b, "particle 1", "R_min, above diagnostics.max_overlap");
  report(name + "_1.5x_bound", b, unstable);
}

INSTANTIATE_TEST_SUITE_P(Damping, SoilContactStep, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "damped" : "undamped"; });

TEST(JointSpringStep, StableAt08AndStopsAt15OfTheBound) {
  Simulation stable = test::jointAt(0.8);
  const StabilityRun a = test::runSteps(stable, 2000);
  expectStable(a, 1e-9);
  report("joint_spring_0.8x_bound", a, stable);
  Simulation unstable = test::jointAt(1.5);
  const StabilityRun b = test::runSteps(unstable, 2000);
  expectDiagnosis(b, "root body", "is stretched by");
  report("joint_spring_1.5x_bound", b, unstable);
}

class RootContactStep : public ::testing::TestWithParam<bool> {};

TEST_P(RootContactStep, StableAt08AndStopsAt15OfTheBound) {
  const bool respa = GetParam();
  const std::string scheme = respa ? "substepped" : "soil_step";
  const Simulation probe = test::rootContactAt(0.8, respa);
  const StableStep& limit = respa ? probe.stepPolicy().root_contact : probe.stableStep();
  EXPECT_NE(limit.limited_by.find("root–particle contact"), std::string::npos) << limit.limited_by;
  Simulation stable = test::rootContactAt(0.8, respa);
  const StabilityRun a = test::runSteps(stable, 2000);
  expectStable(a, test::kRootSqueeze / 0.5e-3 + 0.01);
  report("root_contact_" + scheme + "_0.8x_bound", a, stable);
  Simulation unstable = test::rootContactAt(1.5, respa);
  const StabilityRun b = test::runSteps(unstable, 2000);
  expectDiagnosis(b, "root body 1 overlaps particle", "min(R_min, R_r), above diagnostics.max_overlap");
  report("root_contact_" + scheme + "_1.5x_bound", b, unstable);
}

INSTANTIATE_TEST_SUITE_P(RootRespa, RootContactStep, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? "SubStepped" : "OnTheSoilStep";
                         });

// A settled bed does not stop when its step is too large: its disks, squeezed
// by several contacts, heat up while every overlap stays small. This is the
// silent failure the refusal of a δt above kSafeStepFraction · bound prevents.
TEST(SettledBedStep, RestsAtTheSafeFractionAndHeatsUpSilentlyAbove) {
  const Simulation sample = test::smallSample();
  const auto kineticEnergyAfter = [&](double fraction) {
    Scene s = sample.scene();
    s.time.dt = fraction * sample.stableStep().bound;
    s.time.unsafe = 1;
    Simulation sim(s, sample.particles(), sample.boxWidth());
    const StabilityRun r = test::runSteps(sim, 5000);
    EXPECT_FALSE(r.stopped) << r.message;
    return sim.diagnostics().kinetic_energy;
  };
  const double at_rest = kineticEnergyAfter(0.1);
  const double at_safe = kineticEnergyAfter(kSafeStepFraction), above = kineticEnergyAfter(0.8);
  EXPECT_LT(at_safe, 2 * at_rest);
  EXPECT_GT(above, 100 * at_rest);
  test::reportHardCase("settled_bed_safe_fraction", "stable", at_safe / at_rest,
                       "kinetic energy after 5000 steps / at 0.1x bound (< 2 expected)",
                       sample.particles().size(), 5000);
  test::reportHardCase("settled_bed_0.8x_bound", "stable", above / at_rest,
                       "kinetic energy after 5000 steps / at 0.1x bound (silent heating, > 100)",
                       sample.particles().size(), 5000);
}

}  // namespace
}  // namespace rhizodem
