// Samples save and load exactly: a loaded sample continues bit for bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/lattice.h"
#include "rhizodem/io/sample_file.h"
#include "test_util.h"

namespace rhizodem {
namespace {

namespace fs = std::filesystem;

std::string tmpPath(const std::string& name) {
  return (fs::temp_directory_path() / ("rhizodem_test_" + name)).string();
}

// A heap that is still moving (contacts with history, spins), mid-run.
Simulation movingHeap(EffectSet e) {
  Scene s;
  s.effects = e;
  if (e.has(Effect::Cohesion)) s.contact.cohesion_mg = 2.0;
  s.particles.count = 120;
  s.particles.columns = 10;
  Lattice lat = triangularLattice(s.particles);
  Simulation sim(s, lat.particles, lat.box_width);
  sim.run(15000);
  return sim;
}

void expectBitwiseEqual(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(test::stateHash(a), test::stateHash(b));
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x(0, i), b.x(0, i)) << "particle " << i;
    ASSERT_EQ(a.v(1, i), b.v(1, i)) << "particle " << i;
    ASSERT_EQ(a.omega[i], b.omega[i]) << "particle " << i;
  }
}

class SaveLoadContinue : public ::testing::TestWithParam<EffectSet> {};

TEST_P(SaveLoadContinue, EqualsTheUninterruptedRunBitwise) {
  Simulation a = movingHeap(GetParam());
  ASSERT_GT(a.lastForceStats().pair_contacts, 5) << "contacts with history must exist";
  const std::string path = tmpPath("continue.sample");
  saveSample(a, path);
  SampleInfo info;
  Simulation b = loadSample(path, &info);
  EXPECT_EQ(info.step, a.stepCount());
  EXPECT_EQ(b.stepCount(), a.stepCount());
  EXPECT_EQ(b.dt(), a.dt());
  EXPECT_EQ(b.scene().effects, a.scene().effects);
  a.run(8000);
  b.run(8000);
  expectBitwiseEqual(a.particles(), b.particles());
  fs::remove(path);
}

INSTANTIATE_TEST_SUITE_P(
    Effects, SaveLoadContinue,
    ::testing::Values(EffectSet::soilDefault(),
                      EffectSet::soilDefault().with(Effect::Cohesion),
                      EffectSet().with(Effect::Elastic).with(Effect::Gravity)));

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeAll(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string loadError(const std::string& path) {
  try {
    loadSample(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SampleFile, BadFilesAreRefusedWithTheirNameAndWhatIsWrong) {
  const std::string good = tmpPath("good.sample"), bad = tmpPath("bad.sample");
  saveSample(movingHeap(EffectSet::soilDefault()), good);
  const std::string text = readAll(good);

  EXPECT_NE(loadError(tmpPath("missing.sample")).find("cannot read sample file"), std::string::npos);

  writeAll(bad, "hello\n");
  EXPECT_NE(loadError(bad).find("not a rhizodem sample"), std::string::npos);

  writeAll(bad, text.substr(0, text.size() / 2));  // truncated
  std::string msg = loadError(bad);
  EXPECT_NE(msg.find(bad), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  std::string flipped = text;  // one digit changed in the data section
  const std::size_t at = flipped.find("0x1.", flipped.find("--- data") + 20);
  flipped[at + 4] = flipped[at + 4] == '1' ? '2' : '1';
  writeAll(bad, flipped);
  msg = loadError(bad);
  EXPECT_NE(msg.find("checksum mismatch"), std::string::npos) << msg;

  EXPECT_TRUE(loadError(good).empty());
  fs::remove(good);
  fs::remove(bad);
}

TEST(SampleFile, SavingReplacesAFileOnlyWithACompleteOne) {
  const std::string path = tmpPath("atomic.sample");
  saveSample(movingHeap(EffectSet::soilDefault()), path);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_TRUE(loadError(path).empty());

  // A save that cannot be written leaves the sample that is there as it was.
  std::ifstream in(path);
  const std::string before((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Simulation later = movingHeap(EffectSet::soilDefault());
  later.run(10);
  fs::create_directory(path + ".tmp");
  std::string msg;
  try {
    saveSample(later, path);
  } catch (const ConfigError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("cannot write sample file '" + path + ".tmp'"), std::string::npos) << msg;
  std::ifstream again(path);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>()),
            before);
  EXPECT_TRUE(loadError(path).empty());
  fs::remove(path + ".tmp");
  fs::remove(path);
}

TEST(SampleFile, TheBundledReferenceSampleLoads) {
  const std::string path = std::string(RHIZODEM_SOURCE_DIR) + "/config/samples/reference.sample";
  SampleInfo info;
  const Simulation sim = loadSample(path, &info);
  EXPECT_EQ(sim.particles().size(), 1500u);
  EXPECT_LT(sim.diagnostics().mean_speed_ratio, 1e-3);
}

}  // namespace
}  // namespace rhizodem
