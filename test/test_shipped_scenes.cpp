// The shipped scene files: every config/*.yaml loads, each is the scene it says
// it is, and README.md names every scene key.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "rhizodem/core/errors.h"
#include "rhizodem/io/scene_yaml.h"
#include "scene_yaml_testing.h"

namespace fs = std::filesystem;
using rhizodem::Effect;
using rhizodem::EffectSet;
using rhizodem::loadScene;
using rhizodem::parseScene;
using rhizodem::Scene;
using rhizodem::SceneKind;
using rhizodem::sceneToYaml;
using rhizodem_test::expectSameScene;
using rhizodem_test::readText;
using rhizodem_test::sourceDir;

namespace {

std::vector<std::string> shippedConfigs() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(sourceDir() / "config", ec))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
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

