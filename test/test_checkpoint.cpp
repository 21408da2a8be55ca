// Checkpoint and restart of a root run (rhizodem/io/checkpoint.h): a root grows
// into the small settled sample; at step N its state goes to a checkpoint file
// and the run goes on; a fresh Simulation, built as the run was, restored from
// the file and stepped as many steps, must give the same bits: particles, root,
// neighbor list, cap-force series and energy budget. The window after the
// checkpoint crosses an element maturation and a rebuild of the soil's
// neighbor list, for the sub-stepped root (time.root_respa 1, the default) and
// the root on the soil's step (0). Bad checkpoints are refused with messages
// that name the file and what is wrong.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <tuple>
#include <vector>

#include "rhizodem/core/growth.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/io/checkpoint.h"
#include "rhizodem/io/version.h"
#include "root_fixture.h"

namespace rhizodem {
namespace {

const Simulation& sample() {
  static const Simulation s = test::smallSample();
  return s;
}

struct Options {
  int respa = 1;
  int energy = 0;
  double kb = 1.0;
  double max_depth = 0.03;
};

// The run as a driver builds it: the sample, the run's scene, the root.
Simulation planted(const Options& opt) {
  Simulation sim = sample();
  Scene run;
  run.kind = SceneKind::Grow;
  run.effects = sim.scene().effects.with(Effect::Root);
  run.root.growth_rate = 0.2;          // an element every ~1000 steps
  run.root.element_length = 0.5e-3;
  run.root.kb = opt.kb;
  run.root.max_depth = opt.max_depth;
  run.time.root_respa = opt.respa;
  run.diagnostics.energy = opt.energy;
  sim.adoptRunScene(run);
  addRoot(sim, false);
  return sim;
}

std::uint64_t mix(std::uint64_t h, const void* data, std::size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 0x100000001b3ull;
  return h;
}

// Every bit of the particles, the root, the neighbor list and the root's pair list.
std::uint64_t fullHash(const Simulation& sim) {
  std::uint64_t h = test::stateHash(sim.particles());
  const Particles& p = sim.particles();
  h = mix(h, p.f.data(), sizeof(double) * p.f.size());
  h = mix(h, p.torque.data(), sizeof(double) * p.torque.size());
  for (const RootBody& b : sim.root().bodies) {
    for (double v : {b.c.x(), b.c.y(), b.alpha, b.v.x(), b.v.y(), b.w, b.f_slow.x(), b.f_slow.y(),
                     b.t_slow, b.length, b.mass})
      h = mix(h, &v, sizeof v);
  }
  const NeighborList::State nl = sim.neighbors().state();  // the whole list
  h = mix(h, nl.nb.data(), sizeof(int) * nl.nb.size());
  h = mix(h, nl.hist.data(), sizeof(double) * nl.hist.size());
  h = mix(h, nl.wall_hist.data(), sizeof(double) * nl.wall_hist.size());
  const RootCoupling::State c = sim.rootCoupling().state();
  h = mix(h, c.part.data(), sizeof(int) * c.part.size());
  h = mix(h, c.hist.data(), sizeof(double) * c.hist.size());
  return h;
}

struct Record {
  std::int64_t step;
  double axial, fx, fy, depth;
  int contacts, elements;
  bool operator==(const Record& o) const {
    return step == o.step && axial == o.axial && fx == o.fx && fy == o.fy && depth == o.depth &&
           contacts == o.contacts && elements == o.elements;
  }
};

Record record(const Simulation& sim) {
  const CapForce& c = sim.capForce();
  return {c.step, c.axial, c.force.x(), c.force.y(), c.depth, c.contacts, c.elements};
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("test_checkpoint-" + std::to_string(::getpid()) + "-" + name))
      .string();
}

void save(const Simulation& sim, const std::string& identity, const std::string& path,
          const GrowthStats& g = {}) {
  RunCheckpoint c;
  c.state = sim.state();
  c.growth = g;
  c.outputs = {{"cap_force.csv", 123}};
  c.wall_seconds = 1.5;
  c.restarts = 2;
  writeCheckpoint(path, identity, c);
}

void restoreExactly(const Options& opt) {
  SCOPED_TRACE(::testing::Message() << "root_respa " << opt.respa << ", energy " << opt.energy);
  Simulation a = planted(opt);
  const std::string identity = runIdentity(a);
  // The checkpoint once the root has been in the soil for a while, at a step
  // with disks on the cap (so that the root's forces on them carry over).
  std::int64_t touching = 0;
  while (a.stepCount() < 1500 || touching < 500 || a.capForce().contacts == 0) {
    ASSERT_LT(a.stepCount(), 100000) << "the root does not reach the soil";
    stepWithRules(a);
    if (a.lastRootStats().particle_contacts > 0) ++touching;
  }
  const std::string path = tempPath("a.bin");
  save(a, identity, path);
  const std::int64_t at = a.stepCount();
  const int elements0 = a.root().elements();
  const std::int64_t builds0 = a.neighbors().builds;

  // Go on until the window holds a maturation and a soil list rebuild; a second
  // checkpoint right after the first maturation (the step that split it off).
  std::vector<Record> ref;
  std::string path_mature;
  std::int64_t at_mature = -1;
  std::size_t ref_mature = 0;
  std::int64_t cap_loaded = 0;
  while (a.stepCount() - at < 3000 || a.root().elements() == elements0 ||
         a.neighbors().builds == builds0) {
    ASSERT_LT(a.stepCount() - at, 200000) << "no maturation and rebuild within 200000 steps";
    const int before = a.root().elements();
    stepWithRules(a);
    ref.push_back(record(a));
    if (a.capForce().contacts > 0) ++cap_loaded;
    if (path_mature.empty() && a.root().elements() > before) {
      path_mature = tempPath("mature.bin");
      save(a, identity, path_mature);
      at_mature = a.stepCount();
      ref_mature = ref.size();
    }
  }
  const std::int64_t window = a.stepCount() - at;
  EXPECT_GT(a.root().elements(), elements0) << "an element matured after the checkpoint";
  EXPECT_GT(a.neighbors().builds, builds0) << "the soil's list was rebuilt after the checkpoint";
  EXPECT_GT(cap_loaded, 50) << "the soil loads the cap in the window (the series is not all zero)";
  std::printf("checkpoint at step %lld, window %lld steps: elements %d -> %d, soil list builds "
              "%lld -> %lld, %lld steps with a loaded cap\n",
              static_cast<long long>(at), static_cast<long long>(window), elements0,
              a.root().elements(), static_cast<long long>(builds0),
              static_cast<long long>(a.neighbors().builds), static_cast<long long>(cap_loaded));

  ASSERT_FALSE(path_mature.empty());
  const std::vector<std::tuple<std::string, std::int64_t, std::size_t>> restarts = {
      {path, at, 0}, {path_mature, at_mature, ref_mature}};
  for (const auto& [file, from, skip] : restarts) {
    SCOPED_TRACE("restored from the checkpoint of step " + std::to_string(from));
    Simulation b = planted(opt);
    ASSERT_EQ(runIdentity(b), identity) << "a fresh run has the same identity";
    const RunCheckpoint c = readCheckpoint(file, identity);
    EXPECT_EQ(c.wall_seconds, 1.5);
    EXPECT_EQ(c.restarts, 2);
    EXPECT_EQ(c.written_by, codeVersion());
    EXPECT_EQ(c.code_versions, std::vector<std::string>{codeVersion()});
    ASSERT_EQ(c.outputs.size(), 1u);
    EXPECT_EQ(c.outputs[0].name, "cap_force.csv");
    EXPECT_EQ(c.outputs[0].bytes, 123u);
    b.restoreState(c.state, file);
    ASSERT_EQ(b.stepCount(), from);
    std::vector<Record> got;
    while (b.stepCount() < a.stepCount()) {
      stepWithRules(b);
      got.push_back(record(b));
    }
    ASSERT_EQ(got.size(), ref.size() - skip);
    std::size_t first_diff = got.size();
    for (std::size_t k = 0; k < got.size() && first_diff == got.size(); ++k)
      if (!(got[k] == ref[skip + k])) first_diff = k;
    EXPECT_EQ(first_diff, got.size()) << "the cap-force series differ from record " << first_diff;
    EXPECT_EQ(fullHash(b), fullHash(a)) << "the same bits after the window";
    EXPECT_EQ(b.neighbors().builds, a.neighbors().builds);
    EXPECT_EQ(b.neighbors().dangerous_builds, a.neighbors().dangerous_builds);
    EXPECT_EQ(b.effectCounters().contact_evals, a.effectCounters().contact_evals);
    if (opt.energy) {
      ASSERT_NE(b.energyLedger(), nullptr);
      EXPECT_EQ(b.energyLedger()->residual(), a.energyLedger()->residual());
      EXPECT_EQ(b.energyLedger()->rootWork(), a.energyLedger()->rootWork());
      EXPECT_EQ(b.energyLedger()->steps(), a.energyLedger()->steps());
    }
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path_mature);
}

TEST(Checkpoint, RestartGivesTheSameBitsWithTheSubSteppedRoot) { restoreExactly({1, 0}); }
TEST(Checkpoint, RestartGivesTheSameBitsWithTheRootOnTheSoilsStep) { restoreExactly({0, 0}); }
TEST(Checkpoint, RestartKeepsTheEnergyBudget) {
  restoreExactly({1, 1});
  restoreExactly({0, 1});
}

// A force pass outside a step (computeForces) writes only the trial springs:
// the committed ones, which a checkpoint holds, are those of the last step.
void passOutsideAStepKeepsTheSprings(int respa) {
  SCOPED_TRACE(::testing::Message() << "root_respa " << respa);
  Options opt;
  opt.respa = respa;
  Simulation a = planted(opt);
  const auto nonZero = [](const std::vector<double>& h) {
    return std::count_if(h.begin(), h.end(), [](double v) { return v != 0.0; });
  };
  // Until a disk holds a spring on a mature element (the cap is frictionless).
  while (a.stepCount() < 1500 || nonZero(a.rootCoupling().state().hist) == 0) {
    ASSERT_LT(a.stepCount(), 100000) << "no disk loads a mature element's spring";
    stepWithRules(a);
  }
  const NeighborList::State soil = a.neighbors().state();
  const RootCoupling::State root = a.rootCoupling().state();
  ASSERT_GT(nonZero(soil.hist), 0);
  a.computeForces();
  a.computeForces();
  EXPECT_EQ(a.neighbors().state().hist, soil.hist);
  EXPECT_EQ(a.neighbors().wall_hist, soil.wall_hist);
  EXPECT_EQ(a.rootCoupling().state().hist, root.hist);
}

TEST(Checkpoint, AForcePassOutsideAStepKeepsTheSprings) {
  passOutsideAStepKeepsTheSprings(1);
  passOutsideAStepKeepsTheSprings(0);
}

// A growth run stopped by its driver between two steps, checkpointed, and
// resumed in a fresh simulation with the saved statistics: the summary and
// the cap-force series of the uninterrupted run.
TEST(Checkpoint, AnInterruptedGrowthRunResumesToTheSameSummary) {
  Options opt;
  opt.max_depth = 1.5e-3;
  std::vector<Record> full_series;
  Simulation full = planted(opt);
  RootObserver obs_full;
  obs_full.on_cap = [&](const CapForce&) { full_series.push_back(record(full)); };
  const GrowthSummary whole = runGrowth(full, obs_full, nullptr);
  ASSERT_EQ(whole.stop_reason, "depth");
  ASSERT_GT(whole.samples, 100) << "records below the surface before the stop";
  ASSERT_GT(whole.elements, 2);

  const std::string path = tempPath("growth.bin");
  const std::int64_t stop_at = whole.steps / 2;
  std::vector<Record> series;
  GrowthStats saved;
  {
    // The driver's own loop (growth.h), stopped between two steps.
    Simulation first = planted(opt);
    const std::string identity = runIdentity(first);
    GrowthRun run(first);
    while (first.stepCount() < stop_at) {
      const StepEvents e = stepWithRules(first);
      if (e.record_due) series.push_back(record(first));
      run.afterStep(e);
      ASSERT_EQ(run.stopReason(), "") << "the run stops later";
    }
    saved = run.stats();
    save(first, identity, path, saved);
    const GrowthSummary part = run.summary();
    EXPECT_EQ(part.stop_reason, "interrupted");
    EXPECT_EQ(part.steps, stop_at);
    EXPECT_GT(saved.samples, 0) << "the checkpoint is below the surface";
  }
  Simulation second = planted(opt);
  const RunCheckpoint c = readCheckpoint(path, runIdentity(second));
  EXPECT_EQ(c.growth.samples, saved.samples);
  EXPECT_EQ(c.growth.mean, saved.mean);
  second.restoreState(c.state, path);
  RootObserver obs;
  obs.on_cap = [&](const CapForce&) { series.push_back(record(second)); };
  const GrowthSummary rest = runGrowth(second, obs, nullptr, &c.growth);
  EXPECT_EQ(rest.stop_reason, whole.stop_reason);
  EXPECT_EQ(rest.steps, whole.steps);
  EXPECT_EQ(rest.samples, whole.samples);
  EXPECT_EQ(rest.mean_f, whole.mean_f);
  EXPECT_EQ(rest.std_f, whole.std_f);
  EXPECT_EQ(rest.max_f, whole.max_f);
  EXPECT_EQ(rest.depth, whole.depth);
  EXPECT_EQ(rest.elements, whole.elements);
  EXPECT_EQ(rest.time, whole.time);
  EXPECT_TRUE(series == full_series) << "the cap-force records of the two parts are the whole's";
  EXPECT_EQ(fullHash(second), fullHash(full));
  std::filesystem::remove(path);
}

std::string refused(const std::string& path, const std::string& identity) {
  try {
    readCheckpoint(path, identity);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(Checkpoint, RefusesAnotherRunsOrABrokenFileNamingWhatDiffers) {
  Options opt;
  Simulation a = planted(opt);
  const std::string identity = runIdentity(a);
  for (int k = 0; k < 50; ++k) stepWithRules(a);
  const std::string path = tempPath("refuse.bin");
  save(a, identity, path);
  ASSERT_NO_THROW(readCheckpoint(path, identity));

  Options other = opt;
  other.kb = 0.5;
  std::string e = refused(path, runIdentity(planted(other)));
  EXPECT_NE(e.find("checkpoint '" + path + "'"), std::string::npos) << e;
  EXPECT_NE(e.find("root.kb is 1 in the checkpoint and 0.5 here"), std::string::npos) << e;

  Options plain = opt;
  plain.respa = 0;
  e = refused(path, runIdentity(planted(plain)));
  EXPECT_NE(e.find("time.root_respa is 1 in the checkpoint and 0 here"), std::string::npos) << e;

  // Another sample with the same scene: one disk moved by a nanometre.
  {
    Simulation s = sample();
    s.edit([](Particles& p, Root*) { p.x(0, 7) += 1e-9; });
    Scene run = a.scene();
    s.adoptRunScene(run);
    addRoot(s, false);
    e = refused(path, runIdentity(s));
    EXPECT_NE(e.find("sample.state is "), std::string::npos) << e;
    EXPECT_NE(e.find("another run"), std::string::npos) << e;
  }

  const std::string bytes = readAll(path);
  const std::string bad = tempPath("bad.bin");
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  writeAll(bad, flipped);
  e = refused(bad, identity);
  EXPECT_NE(e.find("checksum mismatch"), std::string::npos) << e;
  EXPECT_NE(e.find(bad), std::string::npos) << e;

  writeAll(bad, bytes.substr(0, bytes.size() - 100));
  e = refused(bad, identity);
  EXPECT_NE(e.find("checksum mismatch"), std::string::npos) << e;

  writeAll(bad, "rhizodem-sample 1\n");
  e = refused(bad, identity);
  EXPECT_NE(e.find("not a rhizodem checkpoint"), std::string::npos) << e;

  std::string future = bytes;
  future[8] = 9;  // the format version's low byte
  writeAll(bad, future);
  e = refused(bad, identity);
  EXPECT_NE(e.find("format version 9"), std::string::npos) << e;

  e = refused(tempPath("missing.bin"), identity);
  EXPECT_NE(e.find("cannot read checkpoint"), std::string::npos) << e;

  // A state of another size is refused by the simulation too.
  Simulation::State s = a.state();
  s.x.conservativeResize(2, s.x.cols() - 1);
  try {
    planted(opt).restoreState(s, "that state");
    ADD_FAILURE() << "a state of 199 particles restored into 200";
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("that state: the state holds 199 particles"),
              std::string::npos)
        << err.what();
  }
  std::filesystem::remove(path);
  std::filesystem::remove(bad);
}

// The worst overlaps (the soil kernel's and the root's) are kept as typed ids; the file keeps
// format 1's int32.
TEST(Checkpoint, BodyIdsKeepTheirKindThroughTheFilesCode) {
  for (const BodyId id : {BodyId::particle(0), BodyId::particle(1499), BodyId::wall(kFloor),
                          BodyId::wall(kLeftWall), BodyId::wall(kRightWall), BodyId::rootBody(0),
                          BodyId::rootBody(41), BodyId()})
    EXPECT_EQ(BodyId::fromCode(id.code()), id) << id.describe();
  EXPECT_EQ(BodyId::wall(kRightWall).code(), -1 - kRightWall);
  EXPECT_EQ(BodyId::rootBody(3).code(), -103);
  EXPECT_EQ(BodyId::wall(kLeftWall).describe(), "the left wall");
  EXPECT_EQ(BodyId::particle(7).describe(), "particle 7");
  EXPECT_EQ(BodyId::rootBody(3).describe(), "root body 3");
}

}  // namespace
}  // namespace rhizodem
