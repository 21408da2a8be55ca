// Scene files: every key is known, typed and range-checked; parameters of absent
// effects are refused; errors name origin, key path, value and what is allowed;
// sceneToYaml round-trips exactly; every shipped config/*.yaml loads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "rhizodem/core/errors.h"
#include "rhizodem/io/scene_yaml.h"

#ifndef RHIZODEM_SOURCE_DIR
#error "RHIZODEM_SOURCE_DIR (the repository root) must be defined by the build"
#endif

namespace fs = std::filesystem;
using rhizodem::ConfigError;
using rhizodem::Effect;
using rhizodem::EffectSet;
using rhizodem::loadScene;
using rhizodem::parseScene;
using rhizodem::Scene;
using rhizodem::RootOptions;
using rhizodem::SceneKind;
using rhizodem::sceneToYaml;
using rhizodem::sceneKeyRange;

namespace {

const char* const kOrigin = "config/x.yaml";

// The ConfigError message parseScene throws for `yaml`, or a failure if none.
std::string errorOf(const std::string& yaml) {
  try {
    parseScene(yaml, kOrigin);
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ConfigError: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return "";
}

// Expects a ConfigError starting with the origin and containing every piece.
void expectError(const std::string& yaml, const std::vector<std::string>& pieces) {
  SCOPED_TRACE("scene:\n" + yaml);
  const std::string msg = errorOf(yaml);
  EXPECT_EQ(msg.rfind(std::string(kOrigin) + ": ", 0), 0u) << "no origin prefix: " << msg;
  for (const auto& p : pieces)
    EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "' in: " << msg;
}

void expectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.effects.bits(), b.effects.bits())
      << a.effects.describe() << " vs " << b.effects.describe();
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.contact.kn, b.contact.kn);
  EXPECT_EQ(a.contact.kt_over_kn, b.contact.kt_over_kn);
  EXPECT_EQ(a.contact.alpha_n, b.contact.alpha_n);
  EXPECT_EQ(a.contact.gamma_t_factor, b.contact.gamma_t_factor);
  EXPECT_EQ(a.contact.mu, b.contact.mu);
  EXPECT_EQ(a.contact.mu_wall, b.contact.mu_wall);
  EXPECT_EQ(a.contact.cohesion_mg, b.contact.cohesion_mg);
  EXPECT_EQ(a.contact.debond_distance, b.contact.debond_distance);
  EXPECT_EQ(a.particles.count, b.particles.count);
  EXPECT_EQ(a.particles.r_min, b.particles.r_min);
  EXPECT_EQ(a.particles.r_max, b.particles.r_max);
  EXPECT_EQ(a.particles.density, b.particles.density);
  EXPECT_EQ(a.particles.seed, b.particles.seed);
  EXPECT_EQ(a.particles.columns, b.particles.columns);
  EXPECT_EQ(a.particles.lattice_gap, b.particles.lattice_gap);
  EXPECT_EQ(a.box.width, b.box.width);
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.safety, b.time.safety);
  EXPECT_EQ(a.time.unsafe, b.time.unsafe);
  EXPECT_EQ(a.neighbor.skin, b.neighbor.skin);
  EXPECT_EQ(a.diagnostics.interval, b.diagnostics.interval);
  EXPECT_EQ(a.diagnostics.max_overlap, b.diagnostics.max_overlap);
  EXPECT_EQ(a.diagnostics.window_margin_d, b.diagnostics.window_margin_d);
  EXPECT_EQ(a.diagnostics.layers, b.diagnostics.layers);
  EXPECT_EQ(a.settle.speed_ratio, b.settle.speed_ratio);
  EXPECT_EQ(a.settle.hold_tg, b.settle.hold_tg);
  EXPECT_EQ(a.settle.max_time, b.settle.max_time);
  EXPECT_EQ(a.settle.check_tg, b.settle.check_tg);
  EXPECT_EQ(a.removal.removals, b.removal.removals);
  EXPECT_EQ(a.removal.pour_mu, b.removal.pour_mu);
  const RootOptions &ra = a.root, &rb = b.root;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{
           {ra.diameter, rb.diameter}, {ra.density, rb.density}, {ra.gap_ratio, rb.gap_ratio},
           {ra.seed_x, rb.seed_x}, {ra.element_length, rb.element_length},
           {ra.tau_over_tg, rb.tau_over_tg}, {ra.growth_rate, rb.growth_rate}, {ra.kb, rb.kb},
           {ra.kb_ratio, rb.kb_ratio}, {ra.ke_over_kn, rb.ke_over_kn},
           {ra.joint_alpha, rb.joint_alpha}, {ra.mu_cap, rb.mu_cap}, {ra.mu_mature, rb.mu_mature},
           {ra.mass_scale, rb.mass_scale}, {ra.max_depth, rb.max_depth},
           {ra.floor_margin_d, rb.floor_margin_d}, {ra.max_time, rb.max_time}})
    EXPECT_EQ(x, y);
  EXPECT_EQ(ra.meristem_mass_follows_length, rb.meristem_mass_follows_length);
  EXPECT_EQ(ra.substeps, rb.substeps);
  EXPECT_EQ(ra.record_interval, rb.record_interval);
}

fs::path sourceDir() { return fs::path(RHIZODEM_SOURCE_DIR); }

// A scratch file removed at the end of the test.
class TempFile {
 public:
  explicit TempFile(const std::string& text) {
    path_ = fs::temp_directory_path() /
            ("rhizodem_scene_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
    std::ofstream(path_) << text;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

}  // namespace

// ---------------------------------------------------------------------------
// Defaults

TEST(SceneYamlDefaults, SceneSedimentAloneGivesTheDefaultScene) {
  expectSameScene(parseScene("scene: sediment\n", kOrigin), Scene());
}

TEST(SceneYamlDefaults, EmptyMapGivesTheDefaultScene) {
  expectSameScene(parseScene("{}", kOrigin), Scene());
}

TEST(SceneYamlDefaults, DefaultEffectsAreTheSoilDefault) {
  EXPECT_EQ(parseScene("scene: sediment", kOrigin).effects, EffectSet::soilDefault());
}

TEST(SceneYamlDefaults, GivenKeysOverrideOnlyThemselves) {
  const Scene s = parseScene("particles: {count: 200, columns: 10}\ncontact: {mu: 0.2}", kOrigin);
  Scene expected;
  expected.particles.count = 200;
  expected.particles.columns = 10;
  expected.contact.mu = 0.2;
  expectSameScene(s, expected);
}

TEST(SceneYamlDefaults, RemovalSceneReadsItsSection) {
  const Scene s = parseScene(
      "scene: removal\nparticles: {count: 2000}\nremoval: {removals: 10, pour_mu: 0.1}", kOrigin);
  EXPECT_EQ(s.kind, SceneKind::Removal);
  EXPECT_EQ(s.removal.removals, 10);
  EXPECT_EQ(s.removal.pour_mu, 0.1);
}

// ---------------------------------------------------------------------------
// Structure and types

TEST(SceneYamlKeys, UnknownTopLevelKeyListsTheAllowedKeys) {
  expectError("scene: sediment\ncontacts: {kn: 1e6}",
              {"contacts: unknown key", "allowed: scene, effects, gravity, particles, contact",
               "did you mean 'contact'?"});
}

TEST(SceneYamlKeys, UnknownKeyInASectionNamesTheFullPath) {
  expectError("contact:\n  kn_typo: 1e6\n",
              {"contact.kn_typo: unknown key (allowed: kn, kt_over_kn, alpha_n, gamma_t_factor, "
               "mu, mu_wall, cohesion_mg, debond_distance)"});
}

TEST(SceneYamlKeys, UnknownKeyInEverySectionIsRefused) {
  for (const std::string section :
       {"particles", "contact", "box", "time", "neighbor", "diagnostics", "settle"})
    expectError(section + ":\n  bogus: 1\n", {section + ".bogus: unknown key (allowed: "});
  expectError("scene: removal\nremoval:\n  bogus: 1\n",
              {"removal.bogus: unknown key (allowed: removals, pour_mu)"});
}

TEST(SceneYamlKeys, KeyGivenTwiceIsRefused) {
  expectError("contact:\n  kn: 1e6\n  kn: 2e6\n", {"contact.kn", "given twice"});
}

TEST(SceneYamlKeys, SectionThatIsAScalarIsRefused) {
  expectError("contact: 5\n", {"contact", "'5'", "expected a map", "kn, kt_over_kn"});
}

TEST(SceneYamlKeys, SectionThatIsAListIsRefused) {
  expectError("particles: [1, 2]\n", {"particles is a list", "expected a map", "count"});
}

TEST(SceneYamlKeys, EmptySectionIsRefused) {
  expectError("time:\n", {"time is an empty value", "expected a map"});
}

TEST(SceneYamlKeys, TopLevelThatIsNotAMapIsRefused) {
  expectError("- scene\n- sediment\n", {"the scene is a list", "expected a map of keys"});
}

TEST(SceneYamlTypes, StringWhereANumberIsExpected) {
  expectError("contact: {kn: stiff}",
              {"contact.kn = 'stiff'", "is not a number", "a finite real number"});
}

TEST(SceneYamlTypes, QuotedNumberIsAString) {
  expectError("contact: {kn: \"1e6\"}",
              {"contact.kn = \"1e6\"", "quoted string", "a finite real number"});
}

TEST(SceneYamlTypes, BooleanWhereANumberIsExpected) {
  expectError("contact: {mu: true}", {"contact.mu = 'true'", "is not a number"});
}

TEST(SceneYamlTypes, MissingValueIsRefused) {
  expectError("contact:\n  kn:\n", {"contact.kn has no value", "a finite real number"});
}

TEST(SceneYamlTypes, ListWhereANumberIsExpected) {
  expectError("contact: {kn: [1, 2]}", {"contact.kn is a list", "a finite real number"});
}

TEST(SceneYamlTypes, FloatForAnIntegerKey) {
  expectError("particles: {count: 1500.5}",
              {"particles.count = 1500.5", "is not an integer", "[1, 10000000]"});
}

TEST(SceneYamlTypes, FloatWithZeroFractionForAnIntegerKey) {
  expectError("diagnostics: {layers: 8.0}", {"diagnostics.layers = 8.0", "is not an integer"});
}

TEST(SceneYamlTypes, ExponentForAnIntegerKey) {
  expectError("particles: {count: 1e3}", {"particles.count = 1e3", "is not an integer"});
}

TEST(SceneYamlTypes, HexForAnIntegerKey) {
  expectError("particles: {columns: 0x10}", {"particles.columns = 0x10", "is not an integer"});
}

TEST(SceneYamlTypes, LeadingZerosAreDecimalNotOctal) {
  EXPECT_EQ(parseScene("particles: {columns: 010}", kOrigin).particles.columns, 10);
}

TEST(SceneYamlTypes, IntegerTooLargeForAnInt) {
  expectError("particles: {count: 99999999999999999999}",
              {"particles.count = 99999999999999999999", "out of range [1, 10000000]"});
}

TEST(SceneYamlTypes, NegativeSeedIsRefused) {
  expectError("particles: {seed: -1}",
              {"particles.seed = -1", "negative", "unsigned 64-bit integer"});
}

TEST(SceneYamlTypes, SeedAboveUint64IsRefused) {
  expectError("particles: {seed: 18446744073709551616}",
              {"particles.seed = 18446744073709551616", "out of range", "18446744073709551615"});
}

TEST(SceneYamlTypes, FloatSeedIsRefused) {
  expectError("particles: {seed: 1.5}", {"particles.seed = 1.5", "is not an integer"});
}

TEST(SceneYamlTypes, SeedTakesTheFullUint64Range) {
  EXPECT_EQ(parseScene("particles: {seed: 18446744073709551615}", kOrigin).particles.seed,
            std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(parseScene("particles: {seed: 0}", kOrigin).particles.seed, 0u);
}

TEST(SceneYamlTypes, NumberFormsAccepted) {
  const Scene s = parseScene(
      "contact: {kn: +2.5E6, mu: .25, mu_wall: 1.}\nparticles: {count: +100}\n", kOrigin);
  EXPECT_EQ(s.contact.kn, 2.5e6);
  EXPECT_EQ(s.contact.mu, 0.25);
  EXPECT_EQ(s.contact.mu_wall, 1.0);
  EXPECT_EQ(s.particles.count, 100);
}

TEST(SceneYamlTypes, NotANumberIsRefused) {
  expectError("contact: {kn: .nan}", {"contact.kn = .nan", "not a finite number"});
  expectError("contact: {alpha_n: nan}", {"contact.alpha_n = nan", "not a finite number"});
}

TEST(SceneYamlTypes, InfinityIsRefused) {
  expectError("settle: {max_time: .inf}", {"settle.max_time = .inf", "not a finite number"});
  expectError("box: {width: -.inf}", {"box.width = -.inf", "not a finite number"});
  expectError("contact: {mu: inf}", {"contact.mu = inf", "not a finite number"});
}

TEST(SceneYamlTypes, OverflowingNumberIsRefused) {
  expectError("contact: {kn: 1e400}", {"contact.kn = 1e400", "finite"});
}

TEST(SceneYamlTypes, SceneKindMustBeKnown) {
  expectError("scene: sedimentation",
              {"scene = 'sedimentation'", "not a scene kind", "allowed: sediment, removal"});
}

TEST(SceneYamlTypes, SceneKindMustBeAScalar) {
  expectError("scene: [sediment]", {"scene is a list", "sediment, removal"});
}

TEST(SceneYamlTypes, EffectsMustBeAList) {
  expectError("effects: elastic", {"effects is the scalar 'elastic'", "expected a list"});
}

TEST(SceneYamlTypes, EffectNameMustBeKnown) {
  expectError("effects: [elastic, magnetism]",
              {"effects", "unknown effect 'magnetism'", "allowed: elastic, damping"});
}

TEST(SceneYamlTypes, EffectListedTwiceIsRefused) {
  expectError("effects: [elastic, friction, friction]", {"effects", "'friction'", "twice"});
}

TEST(SceneYamlTypes, EffectsWithoutElasticAreRefused) {
  expectError("effects: [damping, gravity]", {"effects", "'elastic' is mandatory"});
}

TEST(SceneYamlTypes, EffectEntryThatIsAListIsRefused) {
  expectError("effects: [elastic, [gravity]]", {"effects[1] is a list"});
}

// ---------------------------------------------------------------------------
// Files and YAML syntax

TEST(SceneYamlFiles, SyntaxErrorGivesOriginLineColumnAndMessage) {
  expectError("scene: sediment\ncontact:\n  kn: 1\n   mu: 2\n",
              {"YAML syntax error", "line 4", "column 6", "illegal map value"});
}

TEST(SceneYamlFiles, UnclosedFlowMapIsASyntaxError) {
  expectError("contact: {kn: 1\n", {"YAML syntax error", "line", "column"});
}

TEST(SceneYamlFiles, EmptyTextIsAnError) {
  expectError("", {"empty"});
  expectError("# only a comment\n\n", {"empty"});
}

TEST(SceneYamlFiles, SeveralDocumentsAreAnError) {
  expectError("scene: sediment\n---\nscene: removal\n", {"2 YAML documents"});
}

TEST(SceneYamlFiles, MissingFileIsNamed) {
  const std::string path = (fs::temp_directory_path() / "rhizodem_no_such_scene.yaml").string();
  try {
    loadScene(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read scene file '" + path + "'"),
              std::string::npos)
        << e.what();
  }
}

TEST(SceneYamlFiles, DirectoryIsNotAFile) {
  const std::string path = fs::temp_directory_path().string();
  try {
    loadScene(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read scene file '" + path + "'"),
              std::string::npos)
        << e.what();
  }
}

TEST(SceneYamlFiles, EmptyFileIsAnErrorNamingTheFile) {
  TempFile f("");
  try {
    loadScene(f.path());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(f.path() + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find("empty"), std::string::npos) << msg;
  }
}

TEST(SceneYamlFiles, ErrorsInAFileStartWithItsPath) {
  TempFile f("contact:\n  alpha_n: 1.5\n");
  try {
    loadScene(f.path());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), f.path() + ": contact.alpha_n = 1.5 is out of range [0, 1]");
  }
}

TEST(SceneYamlFiles, LoadSceneReadsAFile) {
  TempFile f("particles: {count: 42, columns: 7}\n");
  const Scene s = loadScene(f.path());
  EXPECT_EQ(s.particles.count, 42);
  EXPECT_EQ(s.particles.columns, 7);
}

// ---------------------------------------------------------------------------
// Ranges: each key just outside its range (message with path, value and range
// with the right open/closed ends), and each closed end accepted.

struct RangeCase {
  std::string yaml;     // a scene with one bad value
  std::string message;  // the expected "path = value is out of range <range>"
};

void PrintTo(const RangeCase& c, std::ostream* os) { *os << "'" << c.yaml << "'"; }

class SceneYamlRange : public ::testing::TestWithParam<RangeCase> {};

TEST_P(SceneYamlRange, OutOfRangeValueNamesPathValueAndRange) {
  expectError(GetParam().yaml, {GetParam().message});
}

INSTANTIATE_TEST_SUITE_P(
    EveryKey, SceneYamlRange,
    ::testing::Values(
        RangeCase{"particles: {count: 0}", "particles.count = 0 is out of range [1, 10000000]"},
        RangeCase{"particles: {count: 10000001}",
                  "particles.count = 10000001 is out of range [1, 10000000]"},
        RangeCase{"particles: {r_min: 0}", "particles.r_min = 0 is out of range (0, 1]"},
        RangeCase{"particles: {r_min: 1.5, r_max: 2}",
                  "particles.r_min = 1.5 is out of range (0, 1]"},
        RangeCase{"particles: {r_max: 1.01}", "particles.r_max = 1.01 is out of range (0, 1]"},
        RangeCase{"particles: {density: 0}", "particles.density = 0 is out of range (0, 100000]"},
        RangeCase{"particles: {density: 2e5}",
                  "particles.density = 2e5 is out of range (0, 100000]"},
        RangeCase{"particles: {columns: 0}", "particles.columns = 0 is out of range [1, 100000]"},
        RangeCase{"particles: {columns: 100001}",
                  "particles.columns = 100001 is out of range [1, 100000]"},
        RangeCase{"particles: {lattice_gap: -0.01}",
                  "particles.lattice_gap = -0.01 is out of range [0, 10]"},
        RangeCase{"particles: {lattice_gap: 11}",
                  "particles.lattice_gap = 11 is out of range [0, 10]"},
        RangeCase{"contact: {kn: 0}", "contact.kn = 0 is out of range (0, 1e12]"},
        RangeCase{"contact: {kn: 2e12}", "contact.kn = 2e12 is out of range (0, 1e12]"},
        RangeCase{"contact: {kt_over_kn: 0}", "contact.kt_over_kn = 0 is out of range (0, 10]"},
        RangeCase{"contact: {kt_over_kn: 10.5}",
                  "contact.kt_over_kn = 10.5 is out of range (0, 10]"},
        RangeCase{"contact: {alpha_n: 1.5}", "contact.alpha_n = 1.5 is out of range [0, 1]"},
        RangeCase{"contact: {alpha_n: -0.1}", "contact.alpha_n = -0.1 is out of range [0, 1]"},
        RangeCase{"contact: {gamma_t_factor: -1}",
                  "contact.gamma_t_factor = -1 is out of range [0, 10]"},
        RangeCase{"contact: {gamma_t_factor: 11}",
                  "contact.gamma_t_factor = 11 is out of range [0, 10]"},
        RangeCase{"contact: {mu: -0.4}", "contact.mu = -0.4 is out of range [0, 10]"},
        RangeCase{"contact: {mu: 10.1}", "contact.mu = 10.1 is out of range [0, 10]"},
        RangeCase{"contact: {mu_wall: -1}", "contact.mu_wall = -1 is out of range [0, 10]"},
        RangeCase{"contact: {mu_wall: 20}", "contact.mu_wall = 20 is out of range [0, 10]"},
        RangeCase{"effects: [elastic, cohesion]\ncontact: {cohesion_mg: -2}",
                  "contact.cohesion_mg = -2 is out of range [0, 10000]"},
        RangeCase{"effects: [elastic, cohesion]\ncontact: {cohesion_mg: 10001}",
                  "contact.cohesion_mg = 10001 is out of range [0, 10000]"},
        RangeCase{"effects: [elastic, cohesion]\ncontact: {cohesion_mg: 2, debond_distance: -1e-4}",
                  "contact.debond_distance = -1e-4 is out of range [0, "},
        RangeCase{"effects: [elastic, cohesion]\ncontact: {cohesion_mg: 2, debond_distance: 2e-3}",
                  "contact.debond_distance = 2e-3 is out of range [0, particles.r_min = 0.001 "
                  "(default)]"},
        RangeCase{"particles: {r_min: 1.5e-3, r_max: 1.2e-3}",
                  "particles.r_max = 1.2e-3 is out of range [particles.r_min = 1.5e-3, 1]"},
        RangeCase{"particles: {r_min: 3e-3}",
                  "particles.r_max = 0.002 (default) is out of range [particles.r_min = 3e-3, 1]"},
        RangeCase{"gravity: 0", "gravity = 0 is out of range (0, 1000]"},
        RangeCase{"gravity: -9.81", "gravity = -9.81 is out of range (0, 1000]"},
        RangeCase{"gravity: 1001", "gravity = 1001 is out of range (0, 1000]"},
        RangeCase{"time: {dt: -1e-6}", "time.dt = -1e-6 is out of range [0, 1]"},
        RangeCase{"time: {dt: 2}", "time.dt = 2 is out of range [0, 1]"},
        RangeCase{"time: {safety: 0}", "time.safety = 0 is out of range (0, 1]"},
        RangeCase{"time: {safety: 1.1}", "time.safety = 1.1 is out of range (0, 1]"},
        RangeCase{"neighbor: {skin: 0}", "neighbor.skin = 0 is out of range (0, 1]"},
        RangeCase{"neighbor: {skin: 2}", "neighbor.skin = 2 is out of range (0, 1]"},
        RangeCase{"diagnostics: {interval: 0}",
                  "diagnostics.interval = 0 is out of range [1, 1000000000]"},
        RangeCase{"diagnostics: {interval: 1000000001}",
                  "diagnostics.interval = 1000000001 is out of range [1, 1000000000]"},
        RangeCase{"diagnostics: {max_overlap: 0}",
                  "diagnostics.max_overlap = 0 is out of range (0, 1]"},
        RangeCase{"diagnostics: {max_overlap: 1.5}",
                  "diagnostics.max_overlap = 1.5 is out of range (0, 1]"},
        RangeCase{"diagnostics: {window_margin_d: -1}",
                  "diagnostics.window_margin_d = -1 is out of range [0, 50]"},
        RangeCase{"diagnostics: {window_margin_d: 51}",
                  "diagnostics.window_margin_d = 51 is out of range [0, 50]"},
        RangeCase{"diagnostics: {layers: 0}", "diagnostics.layers = 0 is out of range [1, 1000]"},
        RangeCase{"diagnostics: {layers: 1001}",
                  "diagnostics.layers = 1001 is out of range [1, 1000]"},
        RangeCase{"settle: {speed_ratio: 0}", "settle.speed_ratio = 0 is out of range (0, 1]"},
        RangeCase{"settle: {speed_ratio: 1.5}", "settle.speed_ratio = 1.5 is out of range (0, 1]"},
        RangeCase{"settle: {hold_tg: -1}", "settle.hold_tg = -1 is out of range [0, 1000]"},
        RangeCase{"settle: {hold_tg: 1001}", "settle.hold_tg = 1001 is out of range [0, 1000]"},
        RangeCase{"settle: {max_time: 0}", "settle.max_time = 0 is out of range (0, 1e6]"},
        RangeCase{"settle: {max_time: 1.5e6}", "settle.max_time = 1.5e6 is out of range (0, 1e6]"},
        RangeCase{"settle: {check_tg: 0}", "settle.check_tg = 0 is out of range (0, 100]"},
        RangeCase{"settle: {check_tg: 101}", "settle.check_tg = 101 is out of range (0, 100]"},
        RangeCase{"scene: removal\nremoval: {removals: -1}",
                  "removal.removals = -1 is out of range [0, 1000000]"},
        RangeCase{"scene: removal\nparticles: {count: 2000000}\nremoval: {removals: 1000001}",
                  "removal.removals = 1000001 is out of range [0, 1000000]"},
        RangeCase{"scene: removal\nremoval: {pour_mu: -0.1}",
                  "removal.pour_mu = -0.1 is out of range [0, 10]"},
        RangeCase{"scene: removal\nremoval: {pour_mu: 10.5}",
                  "removal.pour_mu = 10.5 is out of range [0, 10]"}));

TEST(SceneYamlRangeEnds, ClosedEndsAreAccepted) {
  const Scene lo = parseScene(
      "effects: [elastic, damping, friction, cohesion, gravity]\n"
      "particles: {count: 1, r_min: 1e-3, r_max: 1e-3, lattice_gap: 0, columns: 1}\n"
      "contact: {alpha_n: 0, gamma_t_factor: 0, mu: 0, mu_wall: 0, cohesion_mg: 1e-9,"
      " debond_distance: 0}\n"
      "time: {dt: 0}\n"
      "diagnostics: {interval: 1, window_margin_d: 0, layers: 1}\n"
      "settle: {hold_tg: 0}\n",
      kOrigin);
  EXPECT_EQ(lo.particles.count, 1);
  EXPECT_EQ(lo.particles.r_max, lo.particles.r_min);
  const Scene hi = parseScene(
      "scene: removal\n"
      "effects: [elastic, damping, friction, cohesion, gravity]\n"
      "gravity: 1000\n"
      "particles: {count: 10000000, r_min: 1, r_max: 1, density: 1e5, columns: 100000,"
      " lattice_gap: 10}\n"
      "contact: {kn: 1e12, kt_over_kn: 10, alpha_n: 1, gamma_t_factor: 10, mu: 10, mu_wall: 10,"
      " cohesion_mg: 10000, debond_distance: 1}\n"
      "time: {dt: 1, safety: 1}\n"
      "neighbor: {skin: 1}\n"
      "diagnostics: {interval: 1000000000, max_overlap: 1, window_margin_d: 50, layers: 1000}\n"
      "settle: {speed_ratio: 1, hold_tg: 1000, max_time: 1e6, check_tg: 100}\n"
      "removal: {removals: 1000000, pour_mu: 10}\n",
      kOrigin);
  EXPECT_EQ(hi.particles.count, 10000000);
  EXPECT_EQ(hi.contact.debond_distance, 1.0);
  EXPECT_EQ(hi.removal.removals, 1000000);
}

TEST(SceneYamlRangeEnds, BoxWidthBelowTheLatticeWidthGivesBothWidths) {
  // a = 2 · 2e-3 · 1.05 = 0.0042 m; lattice width = 29 a + a/2 = 0.1239 m.
  expectError("box: {width: 0.1}",
              {"box.width = 0.1", "less than the lattice width 0.1239", "0.0042"});
}

TEST(SceneYamlRangeEnds, NegativeBoxWidthIsRefused) {
  expectError("box: {width: -0.2}",
              {"box.width = -0.2", "lattice width 0.1239", "use 0 (= the lattice width)"});
}

TEST(SceneYamlRangeEnds, BoxWidthZeroOrAtLeastTheLatticeWidthIsAccepted) {
  EXPECT_EQ(parseScene("box: {width: 0}", kOrigin).box.width, 0.0);
  EXPECT_EQ(parseScene("box: {width: 0.2}", kOrigin).box.width, 0.2);
  const double a = 2.0 * 2e-3 * (1.0 + 0.05);
  const double lattice = 29 * a + a / 2.0;
  char text[64];
  std::snprintf(text, sizeof text, "box: {width: %.17g}", lattice);
  EXPECT_EQ(parseScene(text, kOrigin).box.width, lattice);
}

TEST(SceneYamlRangeEnds, BoxWidthFollowsColumnsRadiusAndGap) {
  // 10 columns, r_max 1 mm, gap 0: a = 2e-3, lattice width = 0.021 m.
  const std::string p = "particles: {columns: 10, r_min: 5e-4, r_max: 1e-3, lattice_gap: 0}\n";
  EXPECT_EQ(parseScene(p + "box: {width: 0.025}", kOrigin).box.width, 0.025);
  expectError(p + "box: {width: 0.02}", {"box.width = 0.02", "lattice width 0.021"});
}

TEST(SceneYamlRangeEnds, RemovalsMustBeFewerThanTheParticles) {
  expectError("scene: removal\nparticles: {count: 300}\nremoval: {removals: 300}",
              {"removal.removals = 300", "less than particles.count = 300"});
  expectError("scene: removal\nparticles: {count: 200}",
              {"removal.removals = 300 (default)", "less than particles.count = 200"});
  EXPECT_EQ(parseScene("scene: removal\nparticles: {count: 301}", kOrigin).removal.removals, 300);
}

TEST(SceneYamlRangeEnds, SedimentSceneIgnoresTheRemovalCount) {
  // The default removals (300) do not constrain a sediment scene of 200 disks.
  EXPECT_EQ(parseScene("particles: {count: 200}", kOrigin).particles.count, 200);
}

// ---------------------------------------------------------------------------
// Effects ↔ parameters

struct EffectKeyCase {
  std::string yaml;
  std::string key;     // the key path that is refused
  std::string effect;  // the effect that is missing
};

void PrintTo(const EffectKeyCase& c, std::ostream* os) { *os << c.key << " without " << c.effect; }

class SceneYamlEffectKeys : public ::testing::TestWithParam<EffectKeyCase> {};

TEST_P(SceneYamlEffectKeys, KeyOfAnAbsentEffectIsRefused) {
  const auto& c = GetParam();
  expectError(c.yaml, {c.key + " is given but effect '" + c.effect + "' is not in effects ["});
}

INSTANTIATE_TEST_SUITE_P(
    EveryEffectKey, SceneYamlEffectKeys,
    ::testing::Values(
        EffectKeyCase{"effects: [elastic, friction]\ncontact: {alpha_n: 0.3}", "contact.alpha_n",
                      "damping"},
        EffectKeyCase{"effects: [elastic, friction]\ncontact: {gamma_t_factor: 1}",
                      "contact.gamma_t_factor", "damping"},
        EffectKeyCase{"effects: [elastic, damping]\ncontact: {gamma_t_factor: 1}",
                      "contact.gamma_t_factor", "friction"},
        EffectKeyCase{"effects: [elastic, damping]\ncontact: {mu: 0.4}", "contact.mu", "friction"},
        EffectKeyCase{"effects: [elastic, damping]\ncontact: {mu_wall: 0.4}", "contact.mu_wall",
                      "friction"},
        EffectKeyCase{"effects: [elastic, damping]\ncontact: {kt_over_kn: 1}", "contact.kt_over_kn",
                      "friction"},
        EffectKeyCase{"contact: {cohesion_mg: 25}", "contact.cohesion_mg", "cohesion"},
        EffectKeyCase{"contact: {debond_distance: 1e-4}", "contact.debond_distance", "cohesion"},
        EffectKeyCase{"effects: [elastic, damping, friction]\ngravity: 9.81", "gravity",
                      "gravity"}));

TEST(SceneYamlEffects, MessageShowsTheSceneEffects) {
  expectError("contact:\n  cohesion_mg: 25\n",
              {"contact.cohesion_mg is given but effect 'cohesion' is not in effects "
               "[elastic+damping+friction+gravity]"});
}

TEST(SceneYamlEffects, EffectsAfterTheSectionStillDecide) {
  // Key order in the file does not matter: effects are read first.
  const Scene s =
      parseScene("contact: {cohesion_mg: 2}\neffects: [elastic, friction, cohesion]", kOrigin);
  EXPECT_EQ(s.contact.cohesion_mg, 2.0);
  EXPECT_TRUE(s.effects.has(Effect::Cohesion));
}

TEST(SceneYamlEffects, CohesionWithZeroAdhesionIsRefused) {
  expectError("effects: [elastic, damping, friction, cohesion, gravity]\ncontact: {cohesion_mg: 0}",
              {"effect 'cohesion'", "contact.cohesion_mg = 0", "would do nothing"});
  expectError("effects: [elastic, cohesion]",
              {"effect 'cohesion'", "contact.cohesion_mg = 0 (default)"});
}

TEST(SceneYamlEffects, GrowSceneListsCohesionWithoutAContactSection) {
  // A root run in a cohesive sample must list the sample's soil effects; f_c comes
  // from the sample, so the grow scene has no contact.cohesion_mg to give.
  const Scene s =
      parseScene("scene: grow\neffects: [elastic, damping, friction, cohesion, gravity, root]", kOrigin);
  EXPECT_TRUE(s.effects.has(Effect::Cohesion));
  expectError("scene: grow\neffects: [elastic, cohesion, root]\ncontact: {cohesion_mg: 2}",
              {"contact: section is given but scene is 'grow'"});
}

TEST(SceneYamlEffects, RemovalSectionInASedimentSceneIsRefused) {
  expectError("scene: sediment\nremoval: {removals: 10}",
              {"removal: section is given but scene is 'sediment'"});
  expectError("removal: {}", {"removal:", "'sediment'"});
}

TEST(SceneYamlEffects, RemovalSceneRequiresFriction) {
  expectError("scene: removal\neffects: [elastic, damping, gravity]",
              {"scene: removal requires effect 'friction'", "[elastic+damping+gravity]"});
}

TEST(SceneYamlEffects, KeysOfPresentEffectsAreAccepted) {
  const Scene s = parseScene(
      "effects: [elastic, damping, friction, cohesion, gravity]\n"
      "gravity: 5\n"
      "contact: {alpha_n: 0.1, gamma_t_factor: 0.5, mu: 0.3, mu_wall: 0.2, kt_over_kn: 0.5,"
      " cohesion_mg: 2, debond_distance: 1e-4}\n",
      kOrigin);
  EXPECT_EQ(s.gravity, 5.0);
  EXPECT_EQ(s.contact.alpha_n, 0.1);
  EXPECT_EQ(s.contact.gamma_t_factor, 0.5);
  EXPECT_EQ(s.contact.mu, 0.3);
  EXPECT_EQ(s.contact.mu_wall, 0.2);
  EXPECT_EQ(s.contact.kt_over_kn, 0.5);
  EXPECT_EQ(s.contact.cohesion_mg, 2.0);
  EXPECT_EQ(s.contact.debond_distance, 1e-4);
}

// ---------------------------------------------------------------------------
// sceneToYaml

namespace {

std::vector<Scene> roundTripScenes() {
  std::vector<Scene> v;
  v.push_back(Scene());  // defaults

  Scene odd;  // values with no short decimal form, every field changed
  odd.gravity = 9.80665 + 1e-13;
  odd.particles.count = 777;
  odd.particles.r_min = 1.0 / 3.0 * 1e-3;
  odd.particles.r_max = 0.1 + 0.2 - 0.3 + 2e-3;
  odd.particles.density = 2650.0000000000005;
  odd.particles.seed = 18446744073709551615ull;
  odd.particles.columns = 13;
  odd.particles.lattice_gap = 0.1 + 0.2;
  odd.contact.kn = 3.3333333333333335e7;
  odd.contact.kt_over_kn = 2.0 / 7.0;
  odd.contact.alpha_n = 1.0 / 9.0;
  odd.contact.gamma_t_factor = std::sqrt(2.0);
  odd.contact.mu = 0.5 + 1e-16;
  odd.contact.mu_wall = std::acos(-1.0) / 10;
  odd.box.width = 0.5 + 1.0 / 3.0;
  odd.time.dt = 1.234567890123e-7;
  odd.time.safety = 0.07;
  odd.neighbor.skin = 3.0000000000000001e-4;
  odd.diagnostics.interval = 12345;
  odd.diagnostics.max_overlap = 0.01;
  odd.diagnostics.window_margin_d = 2.5;
  odd.diagnostics.layers = 5;
  odd.settle.speed_ratio = 3e-5;
  odd.settle.hold_tg = 0;
  odd.settle.max_time = 123.456;
  odd.settle.check_tg = 0.02;
  v.push_back(odd);

  Scene cohesive;
  cohesive.effects = cohesive.effects.with(Effect::Cohesion);
  cohesive.contact.cohesion_mg = 25;
  cohesive.contact.debond_distance = 1e-4 / 3;
  v.push_back(cohesive);

  Scene removal;
  removal.kind = SceneKind::Removal;
  removal.particles.count = 2000;
  removal.removal.removals = 1999;
  removal.removal.pour_mu = 0.01 / 3;
  v.push_back(removal);

  Scene minimal;  // elastic only: no gravity, damping, friction keys
  minimal.effects = EffectSet().with(Effect::Elastic);
  minimal.contact.kn = 5e5;
  v.push_back(minimal);

  Scene cohesive_removal;  // every section and every effect
  cohesive_removal.kind = SceneKind::Removal;
  cohesive_removal.effects = EffectSet::soilDefault().with(Effect::Cohesion);
  cohesive_removal.contact.cohesion_mg = 2;
  cohesive_removal.removal.removals = 0;
  v.push_back(cohesive_removal);
  return v;
}

}  // namespace

namespace rhizodem {
// gtest prints a parameter with this instead of its bytes.
static void PrintTo(const Scene& s, std::ostream* os) {
  *os << (s.kind == SceneKind::Removal ? "removal" : "sediment") << " [" << s.effects.describe()
      << "] N = " << s.particles.count;
}

}  // namespace rhizodem

class SceneYamlRoundTrip : public ::testing::TestWithParam<Scene> {};

TEST_P(SceneYamlRoundTrip, ParseOfWrittenSceneEqualsItFieldByField) {
  const Scene& s = GetParam();
  const std::string text = sceneToYaml(s);
  SCOPED_TRACE(text);
  Scene back;
  ASSERT_NO_THROW(back = parseScene(text, "<sceneToYaml>"));
  expectSameScene(back, s);
  EXPECT_EQ(sceneToYaml(back), text);
}

INSTANTIATE_TEST_SUITE_P(SeveralScenes, SceneYamlRoundTrip, ::testing::ValuesIn(roundTripScenes()));

TEST(SceneYamlWriter, SkipsKeysOfAbsentEffectsAndTheRemovalSection) {
  const std::string text = sceneToYaml(Scene());
  EXPECT_EQ(text.find("cohesion_mg"), std::string::npos) << text;
  EXPECT_EQ(text.find("debond_distance"), std::string::npos) << text;
  EXPECT_EQ(text.find("removal:"), std::string::npos) << text;
  EXPECT_NE(text.find("scene: sediment"), std::string::npos) << text;
  EXPECT_NE(text.find("effects: [elastic, damping, friction, gravity]"), std::string::npos);

  Scene minimal;
  minimal.effects = EffectSet().with(Effect::Elastic);
  const std::string m = sceneToYaml(minimal);
  for (const char* key : {"gravity:", "alpha_n", "gamma_t_factor", "mu:", "mu_wall", "kt_over_kn"})
    EXPECT_EQ(m.find(key), std::string::npos) << key << " in:\n" << m;
  EXPECT_NE(m.find("kn:"), std::string::npos) << m;
}

TEST(SceneYamlWriter, WritesTheRemovalSectionForRemovalScenes) {
  Scene s;
  s.kind = SceneKind::Removal;
  const std::string text = sceneToYaml(s);
  EXPECT_NE(text.find("scene: removal"), std::string::npos) << text;
  EXPECT_NE(text.find("removal:\n  removals: 300"), std::string::npos) << text;
  EXPECT_NE(text.find("pour_mu: 0"), std::string::npos) << text;
}

TEST(SceneYamlWriter, WritesDoublesWith17SignificantDigitsAndTheSeedAsAnInteger) {
  Scene s;
  s.contact.alpha_n = 0.3;
  s.particles.seed = 12345678901234567890ull;
  const std::string text = sceneToYaml(s);
  EXPECT_NE(text.find("alpha_n: 0.29999999999999999"), std::string::npos) << text;
  EXPECT_NE(text.find("seed: 12345678901234567890"), std::string::npos) << text;
}

// ---------------------------------------------------------------------------
// Shipped config files and docs

namespace {

std::vector<std::string> shippedConfigs() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(sourceDir() / "config", ec))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(ShippedSceneFiles, AtLeastFourConfigFilesAreShipped) {
  EXPECT_GE(shippedConfigs().size(), 4u) << "in " << (sourceDir() / "config");
}

class ShippedSceneFile : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedSceneFile, Parses) {
  Scene s;
  ASSERT_NO_THROW(s = loadScene(GetParam())) << [&] {
    try {
      loadScene(GetParam());
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  // And what it describes can be written and read back unchanged.
  expectSameScene(parseScene(sceneToYaml(s), "<sceneToYaml>"), s);
}

INSTANTIATE_TEST_SUITE_P(ConfigDir, ShippedSceneFile, ::testing::ValuesIn(shippedConfigs()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = fs::path(info.param).stem().string();
                           for (auto& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(ShippedSceneFiles, ReferenceSampleIsTheDefaultScene) {
  // reference_sample.yaml writes out every default; a changed default in
  // scene.h must be carried into the file (and README.md).
  expectSameScene(loadScene((sourceDir() / "config/reference_sample.yaml").string()), Scene());
}

TEST(ShippedSceneFiles, CohesiveSampleIsTheReferenceWithCohesion25) {
  Scene expected;
  expected.effects = expected.effects.with(Effect::Cohesion);
  expected.contact.cohesion_mg = 25;
  expectSameScene(loadScene((sourceDir() / "config/cohesive_sample.yaml").string()), expected);
}

TEST(ShippedSceneFiles, RemovalSceneHas2000DisksAnd300RemovalsAndALongerPour) {
  Scene expected;
  expected.kind = SceneKind::Removal;
  expected.particles.count = 2000;
  expected.particles.columns = 29;
  expected.removal.removals = 300;
  expected.removal.pour_mu = 0;
  expected.settle.max_time = 30.0;  // the frictionless pour takes longer than the default 10 s
  expectSameScene(loadScene((sourceDir() / "config/removal.yaml").string()), expected);
}

TEST(ShippedSceneFiles, SmallSampleHas200DisksOn10Columns) {
  Scene expected;
  expected.particles.count = 200;
  expected.particles.columns = 10;
  expectSameScene(loadScene((sourceDir() / "config/small_sample.yaml").string()), expected);
}

TEST(ShippedSceneFiles, SceneKeysDocNamesEveryKey) {
  const std::string doc = readText(sourceDir() / "README.md");
  ASSERT_FALSE(doc.empty());
  // Every key the writer knows, with all effects and the removal section on.
  Scene s;
  s.kind = SceneKind::Removal;
  s.effects = EffectSet::soilDefault().with(Effect::Cohesion);
  std::istringstream in(sceneToYaml(s));
  std::string line, section;
  int keys = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const bool nested = line[0] == ' ';
    const std::string key =
        line.substr(line.find_first_not_of(' '), colon - line.find_first_not_of(' '));
    if (!nested && colon + 1 == line.size()) {
      section = key;
      continue;
    }
    const std::string path = nested ? section + "." + key : key;
    EXPECT_NE(doc.find("`" + path + "`"), std::string::npos) << path << " not in README.md";
    ++keys;
  }
  EXPECT_GE(keys, 30);
}

// ---------------------------------------------------------------------------
// Root scenes (grow, penetrometer).

constexpr const char* kGrowHead = "scene: grow\neffects: [elastic, damping, friction, gravity, root]\n";

TEST(SceneYamlRoot, GrowSceneReadsTheRootSection) {
  const Scene s = parseScene(std::string(kGrowHead) + "root:\n  kb: 0.25\n  gap_ratio: 0.86\n", kOrigin);
  EXPECT_EQ(s.kind, SceneKind::Grow);
  EXPECT_TRUE(s.effects.has(Effect::Root));
  EXPECT_EQ(s.root.kb, 0.25);
  EXPECT_EQ(s.root.gap_ratio, 0.86);
  EXPECT_EQ(s.root.kb_ratio, RootOptions().kb_ratio);
}

TEST(SceneYamlRoot, RootSectionOutsideARootSceneIsRefused) {
  expectError("scene: sediment\nroot:\n  kb: 1\n", {"root", "grow", "penetrometer"});
}

TEST(SceneYamlRoot, SoilSectionsInAGrowSceneAreRefused) {
  for (const char* section : {"contact:\n  kn: 1e6\n", "particles:\n  count: 10\n",
                              "box:\n  width: 0.1\n", "settle:\n  hold_tg: 1\n"})
    expectError(std::string(kGrowHead) + section, {"sample"});
}

TEST(SceneYamlRoot, GrowWithoutTheRootEffectAndRootEffectElsewhereAreRefused) {
  expectError("scene: grow\neffects: [elastic, damping, friction, gravity]\n", {"requires effect 'root'"});
  expectError("scene: sediment\neffects: [elastic, root]\n", {"effect 'root'", "sediment"});
  expectError("scene: grow\neffects: [elastic, root_self_contact]\n",
              {"root_self_contact", "needs effect 'root'"});
}

TEST(SceneYamlRoot, RootKeysAreRangeChecked) {
  expectError(std::string(kGrowHead) + "root:\n  kb: -1\n", {"root.kb = -1", "(0, 1e6]"});
  expectError(std::string(kGrowHead) + "root:\n  seed_x: 1\n", {"root.seed_x = 1", "(0, 1)"});
  expectError(std::string(kGrowHead) + "root:\n  kb_ratio: 0.5\n", {"root.kb_ratio = 0.5", "[1,"});
  expectError(std::string(kGrowHead) + "root:\n  substeps: 2.5\n", {"root.substeps"});
  expectError(std::string(kGrowHead) + "root:\n  kbb: 1\n", {"root.kbb: unknown key", "kb_ratio"});
}

TEST(SceneYamlRoot, GrowAndPenetrometerScenesRoundTrip) {
  for (SceneKind kind : {SceneKind::Grow, SceneKind::Penetrometer}) {
    Scene s;
    s.kind = kind;
    s.effects = EffectSet::soilDefault().with(Effect::Root).with(Effect::RootSelfContact);
    s.root.kb = 0.123456789012345;
    s.root.max_depth = 0.02;
    s.root.substeps = 7;
    s.time.dt = 1e-6;
    expectSameScene(parseScene(sceneToYaml(s), "round trip"), s);
  }
}

TEST(ShippedSceneFiles, GrowDefaultIsTheDefaultRootExperiment) {
  Scene expected;
  expected.kind = SceneKind::Grow;
  expected.effects = EffectSet::soilDefault().with(Effect::Root);
  expected.root.record_interval = 10;
  expectSameScene(loadScene((sourceDir() / "config/grow_default.yaml").string()), expected);
}

TEST(ShippedSceneFiles, SceneKeysDocNamesEveryRootKey) {
  const std::string doc = readText(sourceDir() / "README.md");
  Scene s;
  s.kind = SceneKind::Grow;
  s.effects = EffectSet::soilDefault().with(Effect::Root);
  std::istringstream in(sceneToYaml(s));
  std::string line;
  int keys = 0;
  bool in_root = false;
  while (std::getline(in, line)) {
    if (line.rfind("root:", 0) == 0) in_root = true;
    else if (!line.empty() && line[0] != ' ') in_root = false;
    else if (in_root && line.find(':') != std::string::npos) {
      const std::string key = line.substr(2, line.find(':') - 2);
      EXPECT_NE(doc.find("`root." + key + "`"), std::string::npos) << "root." << key;
      ++keys;
    }
  }
  EXPECT_GE(keys, 20);
}

TEST(SceneOverrides, ReplaceKeysBeforeValidationAndAreCheckedLikeTheFile) {
  const std::string text = readText(sourceDir() / "config" / "grow_default.yaml");
  const Scene s = parseScene(text, "grow_default.yaml", {{"root.kb", 0.25}, {"root.seed_x", 0.3}});
  EXPECT_EQ(s.root.kb, 0.25);
  EXPECT_EQ(s.root.seed_x, 0.3);
  EXPECT_EQ(s.root.gap_ratio, 1.54);
  try {
    parseScene(text, "grow_default.yaml", {{"root.kb", -1.0}});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("root.kb"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseScene(text, "grow_default.yaml", {{"root.stiffness", 1.0}}), ConfigError);
}

TEST(SceneOverrides, KeepEveryBitAndShowTheirShortestForm) {
  const std::string text = readText(sourceDir() / "config" / "grow_default.yaml");
  const double odd = 0.1 + 0.2;  // 0.30000000000000004
  EXPECT_EQ(parseScene(text, "grow_default.yaml", {{"root.seed_x", odd}}).root.seed_x, odd);
  try {
    parseScene(text, "grow_default.yaml", {{"root.max_depth", -1e-9}});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("root.max_depth = -1e-9 is out of range (0, 100]"),
              std::string::npos)
        << e.what();
  }
  const std::string sediment = readText(sourceDir() / "config" / "reference_sample.yaml");
  EXPECT_EQ(parseScene(sediment, "reference_sample.yaml", {{"particles.seed", 1e12}}).particles.seed,
            1000000000000u);
}

TEST(SceneKeyRange, SaysWhatAKeyAllows) {
  EXPECT_EQ(sceneKeyRange("root.kb"), "(0, 1e6]");
  EXPECT_EQ(sceneKeyRange("root.seed_x"), "(0, 1)");
  EXPECT_EQ(sceneKeyRange("gravity"), "(0, 1000]");
  EXPECT_THROW(sceneKeyRange("root.stiffness"), ConfigError);
}
