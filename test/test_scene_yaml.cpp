// Scene files: every key is known, typed and range-checked; parameters of absent
// effects are refused; errors name origin, key path, value and what is allowed;
// sceneToYaml round-trips exactly (the shipped files: test_shipped_scenes.cpp).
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
#include "scene_yaml_testing.h"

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
using rhizodem_test::expectSameScene;
using rhizodem_test::readText;
using rhizodem_test::sourceDir;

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
