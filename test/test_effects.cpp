// Effects are composed from the scene; a disabled one is not evaluated at all.
#include <gtest/gtest.h>

#include <set>

#include "rhizodem/core/errors.h"
#include "test_util.h"

namespace rhizodem {
namespace {

using test::effects;

// A small dense heap, so that there are many touching contacts.
Simulation heap(EffectSet e) {
  Simulation sim = test::latticeHeap(e);
  sim.run(20000);
  return sim;
}

TEST(Effects, DisabledFrictionAndCohesionAreNeverEvaluated) {
  const Simulation plain = heap(effects({Effect::Damping}));
  EXPECT_GT(plain.effectCounters().contact_evals, 10000);
  EXPECT_EQ(plain.effectCounters().friction_evals, 0);
  EXPECT_EQ(plain.effectCounters().cohesion_evals, 0);

  const Simulation fric = heap(effects({Effect::Damping, Effect::Friction}));
  EXPECT_EQ(fric.effectCounters().friction_evals, fric.effectCounters().contact_evals);
  EXPECT_EQ(fric.effectCounters().cohesion_evals, 0);

  const Simulation coh = heap(effects({Effect::Damping, Effect::Cohesion}));
  EXPECT_EQ(coh.effectCounters().friction_evals, 0);
  EXPECT_GT(coh.effectCounters().cohesion_evals, 0);
  // Cohesion acts between particles only, never at walls.
  EXPECT_LE(coh.effectCounters().cohesion_evals, coh.effectCounters().contact_evals);
}

TEST(Effects, EachCombinationHasItsOwnSpecializedKernel) {
  std::set<ForceKernel> kernels;
  for (std::uint32_t bits = 0; bits < 8; ++bits) {
    EffectSet e = EffectSet().with(Effect::Elastic);
    if (bits & 1) e = e.with(Effect::Damping);
    if (bits & 2) e = e.with(Effect::Friction);
    if (bits & 4) e = e.with(Effect::Cohesion);
    kernels.insert(forceKernelFor(e));
    EXPECT_EQ(forceKernelFor(e), forceKernelFor(e.with(Effect::Gravity)))
        << "gravity is applied by the integrator, not the contact kernel";
  }
  EXPECT_EQ(kernels.size(), 8u);
}

TEST(Effects, WithoutFrictionTheSpinsStayZero) {
  const Simulation plain = heap(effects({Effect::Damping}));
  EXPECT_EQ(plain.particles().omega.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(plain.particles().torque.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Effects, UnknownDuplicateAndMissingMandatoryEffectsAreErrors) {
  try {
    parseEffects({"elastic", "frictoin"}, "effects");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown effect 'frictoin'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("friction"), std::string::npos) << "lists the allowed names";
  }
  EXPECT_THROW(parseEffects({"elastic", "damping", "damping"}, "effects"), ConfigError);
  try {
    parseEffects({"damping", "friction"}, "effects");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'elastic' is mandatory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parseEffects({"elastic", "gravity"}, "effects").describe(), "elastic+gravity");
}

}  // namespace
}  // namespace rhizodem
