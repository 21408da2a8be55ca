#include "rhizodem/io/sample_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "rhizodem/core/errors.h"
#include "rhizodem/io/file_format.h"
#include "rhizodem/io/scene_yaml.h"
#include "rhizodem/io/version.h"

namespace rhizodem {
namespace {

constexpr const char* kMagic = "rhizodem-sample 1";
constexpr const char* kDataMark = "--- data";
constexpr int kParticleColumns = 10;

// Reads the data section line by line with the file name and line number
// for every error.
class Reader {
 public:
  Reader(std::istream& in, std::string path, int line) : in_(in), path_(std::move(path)), line_(line) {}

  std::string next(const char* expecting) {
    std::string s;
    if (!std::getline(in_, s)) fail(std::string("file ends early; expected ") + expecting);
    ++line_;
    fnv_.line(s);
    return s;
  }
  std::vector<double> numbers(const std::string& s, std::size_t n, const char* what) {
    std::vector<double> out;
    const char* p = s.c_str();
    for (std::size_t k = 0; k < n; ++k) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p) fail(std::string("expected ") + std::to_string(n) + " numbers (" + what + ")");
      if (!std::isfinite(v)) fail(std::string("non-finite value in ") + what);
      out.push_back(v);
      p = end;
    }
    while (*p == ' ') ++p;
    if (*p) fail(std::string("extra text after ") + std::to_string(n) + " numbers (" + what + ")");
    return out;
  }
  long count(const std::string& s, const std::string& key) {
    std::istringstream is(s);
    std::string k;
    long n = -1;
    if (!(is >> k >> n) || k != key || n < 0) fail("expected '" + key + " <count>'");
    return n;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError("sample file '" + path_ + "' line " + std::to_string(line_) + ": " + what +
                      " (corrupt or truncated sample)");
  }
  std::string checksum() const { return fnv_.hex(); }
  std::istream& stream() { return in_; }
  int lineNumber() const { return line_; }

 private:
  std::istream& in_;
  std::string path_;
  int line_;
  Fnv1a fnv_;
};

}  // namespace

void saveSample(const Simulation& sim, const std::string& path) {
  const Particles& p = sim.particles();
  const NeighborList& nl = sim.neighbors();
  std::vector<std::string> data;
  const int n = static_cast<int>(p.size());
  data.push_back("particles " + std::to_string(n));
  for (int i = 0; i < n; ++i) {
    const double row[kParticleColumns] = {p.x(0, i), p.x(1, i), p.theta[i],  p.v(0, i),
                                          p.v(1, i), p.omega[i], p.f(0, i), p.f(1, i),
                                          p.torque[i], p.radius[i]};
    std::string s;
    for (double v : row) s += (s.empty() ? "" : " ") + hexDouble(v);
    data.push_back(s);
  }
  std::vector<std::string> pairs, walls;
  for (const PairHistory& h : nl.pairHistories())
    pairs.push_back(std::to_string(h.i) + " " + std::to_string(h.j) + " " + hexDouble(h.h));
  for (const PairHistory& h : nl.wallHistories())
    walls.push_back(std::to_string(h.i) + " " + std::to_string(h.j) + " " + hexDouble(h.h));
  data.push_back("pairs " + std::to_string(pairs.size()));
  data.insert(data.end(), pairs.begin(), pairs.end());
  data.push_back("walls " + std::to_string(walls.size()));
  data.insert(data.end(), walls.begin(), walls.end());
  Fnv1a fnv;
  for (const auto& s : data) fnv.line(s);

  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "code_version" << YAML::Value << codeVersion();
  y << YAML::Key << "seed" << YAML::Value << sim.scene().particles.seed;
  y << YAML::Key << "step" << YAML::Value << sim.stepCount();
  y << YAML::Key << "time" << YAML::Value << sim.time();
  y << YAML::Key << "dt" << YAML::Value << hexDouble(sim.dt());
  y << YAML::Key << "box_width" << YAML::Value << hexDouble(sim.boxWidth());
  y << YAML::Key << "particles" << YAML::Value << n;
  y << YAML::Key << "scene" << YAML::Value << YAML::Literal << sceneToYaml(sim.scene());
  y << YAML::EndMap;

  std::string text = std::string(kMagic) + "\n" + y.c_str() + "\n" + kDataMark + "\n";
  for (const auto& s : data) text += s + "\n";
  text += "checksum " + fnv.hex() + "\n";
  replaceFileDurably(path, text, "sample file");
}

Simulation loadSample(const std::string& path, SampleInfo* info) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read sample file '" + path + "'");
  std::string line;
  if (!std::getline(in, line) || line != kMagic)
    throw ConfigError("sample file '" + path + "' line 1: expected '" + kMagic +
                      "' (not a rhizodem sample, or another format version)");
  std::string header;
  int lineno = 1;
  bool found = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (line == kDataMark) {
      found = true;
      break;
    }
    header += line + "\n";
  }
  if (!found) throw ConfigError("sample file '" + path + "': no '" + kDataMark + "' line (truncated sample)");

  SampleInfo si;
  Scene scene;
  try {
    const YAML::Node h = YAML::Load(header);
    si.code_version = h["code_version"].as<std::string>();
    si.seed = h["seed"].as<std::uint64_t>();
    si.step = h["step"].as<std::int64_t>();
    si.dt = std::strtod(h["dt"].as<std::string>().c_str(), nullptr);
    si.box_width = std::strtod(h["box_width"].as<std::string>().c_str(), nullptr);
    si.particles = h["particles"].as<int>();
    scene = parseScene(h["scene"].as<std::string>(), path + " (scene)");
  } catch (const YAML::Exception& e) {
    throw ConfigError("sample file '" + path + "' header: " + e.what());
  }
  if (!(si.dt > 0) || !(si.box_width > 0) || si.particles < 1)
    throw ConfigError("sample file '" + path + "' header: dt, box_width and particles must be > 0");

  Reader r(in, path, lineno);
  const long n = r.count(r.next("particles <count>"), "particles");
  if (n != si.particles) r.fail("particles " + std::to_string(n) + " but the header says " + std::to_string(si.particles));
  Particles p;
  p.resize(n);
  Eigen::Matrix2Xd saved_f(2, n);
  Eigen::VectorXd saved_torque(n);
  for (long i = 0; i < n; ++i) {
    const auto v = r.numbers(r.next("a particle line"), kParticleColumns, "particle");
    if (!(v[9] > 0)) r.fail("particle radius must be > 0");
    p.setDisk(i, v[9], scene.particles.density);
    p.x(0, i) = v[0]; p.x(1, i) = v[1]; p.theta[i] = v[2];
    p.v(0, i) = v[3]; p.v(1, i) = v[4]; p.omega[i] = v[5];
    saved_f(0, i) = v[6]; saved_f(1, i) = v[7]; saved_torque[i] = v[8];
  }
  std::vector<PairHistory> pairs, walls;
  for (const char* key : {"pairs", "walls"}) {
    const long m = r.count(r.next(key), key);
    for (long k = 0; k < m; ++k) {
      const std::string s = r.next(key);
      std::istringstream is(s);
      long i = -1, j = -1;
      std::string h;
      if (!(is >> i >> j >> h)) r.fail(std::string("expected 'i j history' in ") + key);
      const auto hv = r.numbers(h, 1, key);
      const bool pair = std::string(key) == "pairs";
      if (i < 0 || i >= n || (pair ? (j <= i || j >= n) : (j < 0 || j > 2)))
        r.fail(std::string("index out of range in ") + key);
      (pair ? pairs : walls).push_back({static_cast<int>(i), static_cast<int>(j), hv[0]});
    }
  }
  const std::string sum = r.checksum();
  if (!std::getline(r.stream(), line) || line != "checksum " + sum)
    throw ConfigError("sample file '" + path + "': checksum mismatch (expected 'checksum " + sum +
                      "', found '" + line + "'): the file is corrupt");

  scene.time.dt = si.dt;
  Simulation::SavedSoil saved;
  saved.f = std::move(saved_f);
  saved.torque = std::move(saved_torque);
  saved.pairs = std::move(pairs);
  saved.walls = std::move(walls);
  saved.step = si.step;
  Simulation sim(scene, p, si.box_width, std::move(saved), "sample file '" + path + "'");
  if (info) *info = si;
  return sim;
}

}  // namespace rhizodem
