#include "rhizodem/io/checkpoint.h"

#include <cstring>
#include <map>
#include <sstream>
#include <type_traits>

#include "rhizodem/core/errors.h"
#include "rhizodem/io/file_format.h"
#include "rhizodem/io/scene_yaml.h"
#include "rhizodem/io/version.h"

namespace rhizodem {
namespace {

constexpr char kMagic[8] = {'R', 'H', 'Z', 'D', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kByteOrder = 0x01020304u;

std::uint64_t fnv(const std::string& s) { return Fnv1a().add(s.data(), s.size()).value(); }

// Section tags: a reader that meets another tag names the section it expected.
enum Tag : std::uint32_t {
  kTagParticles = 0x50415254,  // PART
  kTagNeighbors = 0x4e425253,  // NBRS
  kTagRoot = 0x524f4f54,       // ROOT
  kTagLedger = 0x4c444752,     // LDGR
  kTagRun = 0x52554e53,        // RUNS
  kTagRemoval = 0x52454d56,    // REMV
};

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_arithmetic_v<T>);
    buf_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    buf_ += s;
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    for (const T& x : v) pod(x);
  }
  void vec2(const Eigen::Vector2d& v) {
    pod(v.x());
    pod(v.y());
  }
  void vec2s(const std::vector<Eigen::Vector2d>& v) {
    pod<std::uint64_t>(v.size());
    for (const Eigen::Vector2d& x : v) vec2(x);
  }
  void matrix(const Eigen::Matrix2Xd& m) {
    pod<std::uint64_t>(static_cast<std::uint64_t>(m.cols()));
    buf_.append(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
  }
  void vector(const Eigen::VectorXd& v) {
    pod<std::uint64_t>(static_cast<std::uint64_t>(v.size()));
    buf_.append(reinterpret_cast<const char*>(v.data()), sizeof(double) * v.size());
  }
  std::string& bytes() { return buf_; }

 private:
  std::string buf_;
};

class Reader {
 public:
  Reader(const std::string& buf, std::size_t end, std::string path)
      : buf_(buf), end_(end), path_(std::move(path)) {}

  template <class T>
  T pod(const char* what) {
    static_assert(std::is_arithmetic_v<T>);
    T v;
    take(&v, sizeof v, what);
    return v;
  }
  std::string str(const char* what) {
    const std::uint64_t n = count(1, what);
    std::string s = buf_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  std::vector<T> vec(const char* what) {
    const std::uint64_t n = count(sizeof(T), what);
    std::vector<T> v(n);
    if (n) take(v.data(), n * sizeof(T), what);
    return v;
  }
  Eigen::Vector2d vec2(const char* what) {
    const double x = pod<double>(what);
    return Eigen::Vector2d(x, pod<double>(what));
  }
  std::vector<Eigen::Vector2d> vec2s(const char* what) {
    const std::uint64_t n = count(2 * sizeof(double), what);
    std::vector<Eigen::Vector2d> v;
    v.reserve(n);
    for (std::uint64_t k = 0; k < n; ++k) v.push_back(vec2(what));
    return v;
  }
  Eigen::Matrix2Xd matrix(const char* what) {
    const std::uint64_t n = count(2 * sizeof(double), what);
    Eigen::Matrix2Xd m(2, static_cast<Eigen::Index>(n));
    if (n) take(m.data(), sizeof(double) * m.size(), what);
    return m;
  }
  Eigen::VectorXd vector(const char* what) {
    const std::uint64_t n = count(sizeof(double), what);
    Eigen::VectorXd v(static_cast<Eigen::Index>(n));
    if (n) take(v.data(), sizeof(double) * n, what);
    return v;
  }
  void tag(std::uint32_t expected, const char* section) {
    if (pod<std::uint32_t>(section) != expected)
      fail(std::string("expected the section '") + section + "' at byte " +
           std::to_string(pos_ - 4));
  }
  bool done() const { return pos_ == end_; }
  void skip(std::size_t n) {
    if (n > end_ - pos_) fail("the file ends in its header");
    pos_ += n;
  }
  std::size_t pos() const { return pos_; }
  [[noreturn]] void fail(const std::string& why) const {
    throw ConfigError("checkpoint '" + path_ + "': " + why + " (corrupt checkpoint)");
  }

 private:
  std::uint64_t count(std::size_t element, const char* what) {
    const std::uint64_t n = pod<std::uint64_t>(what);
    if (n > (end_ - pos_) / std::max<std::size_t>(element, 1))
      fail(std::string("a count of ") + std::to_string(n) + " in '" + what +
           "' runs past the end of the file");
    return n;
  }
  void take(void* out, std::size_t n, const char* what) {
    if (n > end_ - pos_)
      fail(std::string("the file ends inside '") + what + "' at byte " + std::to_string(pos_));
    std::memcpy(out, buf_.data() + pos_, n);
    pos_ += n;
  }
  const std::string& buf_;
  std::size_t end_;
  std::size_t pos_ = 0;
  std::string path_;
};

// -- the state, section by section --------------------------------------------
void put(Writer& w, const RootBody& b) {
  w.vec2(b.c);
  w.pod(b.alpha);
  w.vec2(b.v);
  w.pod(b.w);
  w.vec2(b.f_slow);
  w.pod(b.t_slow);
  w.vec2(b.f_joint);
  w.pod(b.t_joint);
  w.pod(b.length);
  w.pod(b.mass);
  w.pod(b.inertia);
  w.pod(b.inv_mass);
  w.pod(b.inv_inertia);
}

RootBody getBody(Reader& r) {
  RootBody b;
  const char* what = "root body";
  b.c = r.vec2(what);
  b.alpha = r.pod<double>(what);
  b.v = r.vec2(what);
  b.w = r.pod<double>(what);
  b.f_slow = r.vec2(what);
  b.t_slow = r.pod<double>(what);
  b.f_joint = r.vec2(what);
  b.t_joint = r.pod<double>(what);
  b.length = r.pod<double>(what);
  b.mass = r.pod<double>(what);
  b.inertia = r.pod<double>(what);
  b.inv_mass = r.pod<double>(what);
  b.inv_inertia = r.pod<double>(what);
  return b;
}

void put(Writer& w, const EnergySnapshot& e) {
  for (double v : {e.kinetic, e.gravity, e.normal_spring, e.tangential_spring, e.cohesive,
                   e.damping_power, e.tangential_power, e.root_power})
    w.pod(v);
}

EnergySnapshot getSnapshot(Reader& r) {
  EnergySnapshot e;
  for (double* v : {&e.kinetic, &e.gravity, &e.normal_spring, &e.tangential_spring, &e.cohesive,
                    &e.damping_power, &e.tangential_power, &e.root_power})
    *v = r.pod<double>("energy snapshot");
  return e;
}

void putState(Writer& w, const Simulation::State& s) {
  w.pod<std::uint32_t>(kTagParticles);
  w.pod(s.step);
  w.matrix(s.x);
  w.matrix(s.v);
  w.matrix(s.f);
  w.vector(s.theta);
  w.vector(s.omega);
  w.vector(s.torque);
  for (std::int64_t v : {s.last.pair_contacts, s.last.wall_contacts, s.last.sliding,
                         s.last.friction_evals, s.last.cohesion_evals})
    w.pod(v);
  w.pod(s.last.min_gap);
  w.pod<std::int32_t>(s.last.worst_i);
  w.pod<std::int32_t>(s.last.worst_j.code());
  w.pod(s.counters.friction_evals);
  w.pod(s.counters.cohesion_evals);
  w.pod(s.counters.contact_evals);
  for (double v : {s.times.integrate, s.times.neighbors, s.times.forces, s.times.root, s.times.energy})
    w.pod(v);

  w.pod<std::uint32_t>(kTagNeighbors);
  const NeighborList::State& n = s.neighbors;
  w.vec(n.row_start);
  w.vec(n.nb);
  w.vec(n.pair_i);
  w.vec(n.sqrt_meff);
  w.vec(n.hist);
  w.pod<std::uint64_t>(n.walls.size());
  for (const WallCandidate& c : n.walls) {
    w.pod<std::int32_t>(c.i);
    w.pod<std::int32_t>(c.wall);
  }
  w.vec(n.wall_hist);
  w.pod(n.builds);
  w.pod(n.dangerous_builds);
  w.matrix(n.x_ref);

  w.pod<std::uint32_t>(kTagRoot);
  w.pod<std::uint8_t>(s.has_root);
  if (s.has_root) {
    w.pod<std::uint64_t>(s.root.bodies.size());
    for (const RootBody& b : s.root.bodies) put(w, b);
    w.vec(s.root.rest);
    w.vec(s.root.stiffness);
    w.pod(s.root.growth_rate);
    w.vec(s.coupling.body);
    w.vec(s.coupling.part);
    w.vec(s.coupling.listed);
    w.vec(s.coupling.hist);
    w.vec2s(s.coupling.ref_a);
    w.vec2s(s.coupling.ref_b);
    const RootForceStats& t = s.root_stats;
    w.vec2(t.cap_force);
    w.pod<std::int32_t>(t.cap_contacts);
    w.pod(t.particle_contacts);
    w.pod(t.self_contacts);
    w.pod(t.wall_contacts);
    w.pod(t.min_gap);
    w.pod<std::int32_t>(t.worst_body);
    w.pod<std::int32_t>(t.worst_other.code());
    const CapForce& c = s.cap;
    w.pod(c.step);
    w.pod(c.time);
    w.pod(c.axial);
    w.vec2(c.force);
    w.pod<std::int32_t>(c.contacts);
    w.vec2(c.tip);
    w.pod(c.depth);
    w.pod<std::int32_t>(c.elements);
    w.matrix(s.fast_f);
    w.vector(s.fast_t);
  }

  w.pod<std::uint32_t>(kTagLedger);
  put(w, s.ledger.last);
  for (double v : {s.ledger.initial, s.ledger.damping, s.ledger.tangential, s.ledger.root_work})
    w.pod(v);
  w.pod(s.ledger.steps);
}

Simulation::State getState(Reader& r) {
  Simulation::State s;
  r.tag(kTagParticles, "particles");
  s.step = r.pod<std::int64_t>("step");
  s.x = r.matrix("positions");
  s.v = r.matrix("velocities");
  s.f = r.matrix("forces");
  s.theta = r.vector("rotations");
  s.omega = r.vector("spins");
  s.torque = r.vector("torques");
  for (std::int64_t* v : {&s.last.pair_contacts, &s.last.wall_contacts, &s.last.sliding,
                          &s.last.friction_evals, &s.last.cohesion_evals})
    *v = r.pod<std::int64_t>("force statistics");
  s.last.min_gap = r.pod<double>("force statistics");
  s.last.worst_i = r.pod<std::int32_t>("force statistics");
  s.last.worst_j = BodyId::fromCode(r.pod<std::int32_t>("force statistics"));
  s.counters.friction_evals = r.pod<std::int64_t>("effect counters");
  s.counters.cohesion_evals = r.pod<std::int64_t>("effect counters");
  s.counters.contact_evals = r.pod<std::int64_t>("effect counters");
  for (double* v : {&s.times.integrate, &s.times.neighbors, &s.times.forces, &s.times.root,
                    &s.times.energy})
    *v = r.pod<double>("stage times");

  r.tag(kTagNeighbors, "neighbor list");
  NeighborList::State& n = s.neighbors;
  n.row_start = r.vec<int>("neighbor rows");
  n.nb = r.vec<int>("neighbor entries");
  n.pair_i = r.vec<int>("neighbor entries");
  n.sqrt_meff = r.vec<double>("neighbor masses");
  n.hist = r.vec<double>("pair histories");
  const std::uint64_t walls = r.pod<std::uint64_t>("wall candidates");
  if (walls > (1ull << 40)) r.fail("an impossible number of wall candidates");
  for (std::uint64_t k = 0; k < walls; ++k) {
    const int i = r.pod<std::int32_t>("wall candidates");
    n.walls.push_back({i, r.pod<std::int32_t>("wall candidates")});
  }
  n.wall_hist = r.vec<double>("wall histories");
  n.builds = r.pod<std::int64_t>("neighbor builds");
  n.dangerous_builds = r.pod<std::int64_t>("neighbor builds");
  n.x_ref = r.matrix("reference positions");

  r.tag(kTagRoot, "root");
  s.has_root = r.pod<std::uint8_t>("root") != 0;
  if (s.has_root) {
    const std::uint64_t bodies = r.pod<std::uint64_t>("root bodies");
    if (bodies > (1ull << 32)) r.fail("an impossible number of root bodies");
    for (std::uint64_t k = 0; k < bodies; ++k) s.root.bodies.push_back(getBody(r));
    s.root.rest = r.vec<double>("rest angles");
    s.root.stiffness = r.vec<double>("joint stiffnesses");
    s.root.growth_rate = r.pod<double>("growth rate");
    s.coupling.body = r.vec<int>("root pairs");
    s.coupling.part = r.vec<int>("root pairs");
    s.coupling.listed = r.vec<int>("root-listed particles");
    s.coupling.hist = r.vec<double>("root pair histories");
    s.coupling.ref_a = r.vec2s("root reference points");
    s.coupling.ref_b = r.vec2s("root reference points");
    RootForceStats& t = s.root_stats;
    t.cap_force = r.vec2("root force statistics");
    t.cap_contacts = r.pod<std::int32_t>("root force statistics");
    t.particle_contacts = r.pod<std::int64_t>("root force statistics");
    t.self_contacts = r.pod<std::int64_t>("root force statistics");
    t.wall_contacts = r.pod<std::int64_t>("root force statistics");
    t.min_gap = r.pod<double>("root force statistics");
    t.worst_body = r.pod<std::int32_t>("root force statistics");
    t.worst_other = BodyId::fromCode(r.pod<std::int32_t>("root force statistics"));
    CapForce& c = s.cap;
    c.step = r.pod<std::int64_t>("cap force");
    c.time = r.pod<double>("cap force");
    c.axial = r.pod<double>("cap force");
    c.force = r.vec2("cap force");
    c.contacts = r.pod<std::int32_t>("cap force");
    c.tip = r.vec2("cap force");
    c.depth = r.pod<double>("cap force");
    c.elements = r.pod<std::int32_t>("cap force");
    s.fast_f = r.matrix("root forces on the disks");
    s.fast_t = r.vector("root torques on the disks");
  }

  r.tag(kTagLedger, "energy budget");
  s.ledger.last = getSnapshot(r);
  for (double* v : {&s.ledger.initial, &s.ledger.damping, &s.ledger.tangential, &s.ledger.root_work})
    *v = r.pod<double>("energy budget");
  s.ledger.steps = r.pod<std::int64_t>("energy budget");
  return s;
}

// -- identity -----------------------------------------------------------------
// sceneToYaml's text as `section.key: value` lines, comments dropped.
std::vector<std::string> flatScene(const std::string& yaml) {
  std::vector<std::string> out;
  std::istringstream in(yaml);
  std::string section;
  for (std::string line; std::getline(in, line);) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (line.empty()) continue;
    const bool indented = line[0] == ' ';
    const auto first = line.find_first_not_of(' ');
    line = line.substr(first);
    if (!indented && line.back() == ':') {
      section = line.substr(0, line.size() - 1);
      continue;
    }
    if (!indented) section.clear();
    out.push_back(indented && !section.empty() ? section + "." + line : line);
  }
  return out;
}

std::map<std::string, std::string> keyValues(const std::string& identity,
                                             std::vector<std::string>* order) {
  std::map<std::string, std::string> kv;
  std::istringstream in(identity);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(": ");
    const std::string key = line.substr(0, colon);
    kv[key] = colon == std::string::npos ? "" : line.substr(colon + 2);
    if (order) order->push_back(key);
  }
  return kv;
}

std::string describeDifference(const std::string& saved, const std::string& now) {
  std::vector<std::string> order_now, order_saved;
  const auto a = keyValues(saved, &order_saved), b = keyValues(now, &order_now);
  std::vector<std::string> diffs;
  for (const std::string& k : order_now) {
    const auto it = a.find(k);
    if (it == a.end())
      diffs.push_back(k + " is not in the checkpoint, here it is " + b.at(k));
    else if (it->second != b.at(k))
      diffs.push_back(k + " is " + it->second + " in the checkpoint and " + b.at(k) + " here");
  }
  for (const std::string& k : order_saved)
    if (!b.count(k)) diffs.push_back(k + " is " + a.at(k) + " in the checkpoint and not set here");
  if (diffs.empty()) return "their identities differ";
  std::string s = diffs.front();
  if (diffs.size() > 1) s += " (and " + std::to_string(diffs.size() - 1) + " more differences)";
  return s;
}

// The header every checkpoint starts with: magic, format, byte order, the
// writer's code version and the identity it must be resumed against.
Writer header(const std::string& identity) {
  Writer w;
  w.bytes().append(kMagic, sizeof kMagic);
  w.pod(kCheckpointFormat);
  w.pod(kByteOrder);
  w.str(codeVersion());
  w.pod(fnv(identity));
  w.str(identity);
  return w;
}

// The builds that ran a run so far, the writer's own last.
void putVersions(Writer& w, std::vector<std::string> versions) {
  if (versions.empty() || versions.back() != codeVersion()) versions.push_back(codeVersion());
  w.pod<std::uint64_t>(versions.size());
  for (const std::string& v : versions) w.str(v);
}

std::vector<std::string> getVersions(Reader& r) {
  const std::uint64_t versions = r.pod<std::uint64_t>("code versions");
  if (versions > 100000) r.fail("an impossible number of code versions");
  std::vector<std::string> out;
  for (std::uint64_t k = 0; k < versions; ++k) out.push_back(r.str("code versions"));
  return out;
}

// Appends the checksum and replaces the file at path with it.
void writeAtomically(const std::string& path, Writer& w) {
  w.pod(fnv(w.bytes()));
  replaceFileDurably(path, w.bytes(), "checkpoint");
}

// Checks the file's magic, format, byte order, checksum and identity; returns
// a Reader after the header and sets `version` to the writer's.
Reader openChecked(const std::string& b, const std::string& path, const std::string& identity,
                   std::string& version) {
  const std::size_t head = sizeof kMagic + 8;
  if (b.size() < head || std::memcmp(b.data(), kMagic, sizeof kMagic) != 0)
    throw ConfigError("checkpoint '" + path + "': not a rhizodem checkpoint (no 'RHZDCKPT' at its start)");
  std::uint32_t format, order;
  std::memcpy(&format, b.data() + sizeof kMagic, 4);
  std::memcpy(&order, b.data() + sizeof kMagic + 4, 4);
  if (order != kByteOrder)
    throw ConfigError("checkpoint '" + path + "': written on a machine of another byte order");
  if (format != kCheckpointFormat)
    throw ConfigError("checkpoint '" + path + "': format version " + std::to_string(format) +
                      ", this build reads version " + std::to_string(kCheckpointFormat) +
                      "; remove it to start the run over");
  if (b.size() < head + 8)
    throw ConfigError("checkpoint '" + path + "': truncated (" + std::to_string(b.size()) + " bytes)");
  std::uint64_t sum;
  std::memcpy(&sum, b.data() + b.size() - 8, 8);
  if (Fnv1a().add(b.data(), b.size() - 8).value() != sum)
    throw ConfigError("checkpoint '" + path + "': checksum mismatch over its " +
                      std::to_string(b.size()) + " bytes (truncated or corrupt); remove it to "
                      "start the run over");
  Reader r(b, b.size() - 8, path);
  r.skip(head);
  version = r.str("code version");
  const std::uint64_t id_hash = r.pod<std::uint64_t>("identity hash");
  const std::string saved = r.str("identity");
  if (fnv(saved) != id_hash) r.fail("its identity does not match its hash");
  if (id_hash != fnv(identity) || saved != identity)
    throw ConfigError("checkpoint '" + path + "' was written by another run (scene, overrides or "
                      "sample): " + describeDifference(saved, identity) +
                      "; resume with the scene and sample it was made for, or remove it to start "
                      "the run over");
  return r;
}

}  // namespace

std::string runIdentity(const Simulation& sim) {
  std::ostringstream os;
  for (const std::string& line : flatScene(sceneToYaml(sim.scene()))) os << line << "\n";
  const Particles& p = sim.particles();
  Fnv1a h;
  const auto mix = [&h](const double* d, Eigen::Index n) {
    h.add(d, sizeof(double) * static_cast<std::size_t>(n));
  };
  mix(p.radius.data(), p.radius.size());
  mix(p.mass.data(), p.mass.size());
  mix(p.x.data(), p.x.size());
  mix(p.theta.data(), p.theta.size());
  mix(p.v.data(), p.v.size());
  mix(p.omega.data(), p.omega.size());
  const ContactCoefficients& c = sim.coefficients();
  os << "sample.particles: " << p.size() << "\n"
     << "sample.box_width: " << hexDouble(sim.boxWidth()) << "\n"
     << "sample.state: " << h.hex() << "\n"
     << "contact.coefficients: kn " << hexDouble(c.kn) << " kt " << hexDouble(c.kt) << " damp_n "
     << hexDouble(c.damp_n) << " damp_t " << hexDouble(c.damp_t) << " mu " << hexDouble(c.mu)
     << " mu_wall " << hexDouble(c.mu_wall) << " fc " << hexDouble(c.fc) << " debond "
     << hexDouble(c.debond) << "\n"
     << "dt: " << hexDouble(sim.dt()) << "\n";
  if (sim.hasRoot()) {
    const StepPolicy& sp = sim.stepPolicy();
    os << "substeps: contact " << sp.contact_substeps << " joint " << sp.joint_substeps
       << " total " << sim.rootSubsteps() << "\n"
       << "root.rigid: " << (sim.root().rigid() ? 1 : 0) << "\n"
       << "root.surface: " << hexDouble(sim.surfaceAtPlanting()) << "\n";
  }
  return os.str();
}

void writeCheckpoint(const std::string& path, const std::string& identity, const RunCheckpoint& c) {
  Writer w = header(identity);
  putState(w, c.state);
  w.pod<std::uint32_t>(kTagRun);
  w.pod(c.growth.start_step);
  w.pod(c.growth.samples);
  w.pod(c.growth.mean);
  w.pod(c.growth.m2);
  w.pod(c.growth.max);
  w.pod<std::uint64_t>(c.outputs.size());
  for (const OutputMark& m : c.outputs) {
    w.str(m.name);
    w.pod(m.bytes);
  }
  w.pod(c.wall_seconds);
  w.pod(c.cpu_seconds);
  w.pod(c.restarts);
  putVersions(w, c.code_versions);
  writeAtomically(path, w);
}

RunCheckpoint readCheckpoint(const std::string& path, const std::string& identity) {
  const std::string b = readWholeFile(path, "checkpoint");
  std::string version;
  Reader r = openChecked(b, path, identity, version);
  RunCheckpoint c;
  c.state = getState(r);
  r.tag(kTagRun, "run");
  c.growth.start_step = r.pod<std::int64_t>("growth statistics");
  c.growth.samples = r.pod<std::int64_t>("growth statistics");
  c.growth.mean = r.pod<double>("growth statistics");
  c.growth.m2 = r.pod<double>("growth statistics");
  c.growth.max = r.pod<double>("growth statistics");
  const std::uint64_t outputs = r.pod<std::uint64_t>("output files");
  if (outputs > 1000) r.fail("an impossible number of output files");
  for (std::uint64_t k = 0; k < outputs; ++k) {
    OutputMark m;
    m.name = r.str("output file");
    m.bytes = r.pod<std::uint64_t>("output file");
    c.outputs.push_back(m);
  }
  c.wall_seconds = r.pod<double>("run times");
  c.cpu_seconds = r.pod<double>("run times");
  c.restarts = r.pod<std::int32_t>("restarts");
  c.code_versions = getVersions(r);
  c.written_by = version;
  if (!r.done()) r.fail(std::to_string(b.size() - 8 - r.pos()) + " bytes left over after the state");
  return c;
}

void writeRemovalCheckpoint(const std::string& path, const std::string& identity,
                            const RemovalCheckpoint& c) {
  Writer w = header(identity);
  putState(w, c.point.state);
  w.pod<std::uint32_t>(kTagRemoval);
  w.vec(c.point.removed);
  w.pod(c.point.rng);
  w.pod<std::uint64_t>(c.point.rows.size());
  for (const RemovalRecord& row : c.point.rows) {
    w.pod<std::int32_t>(row.removed);
    w.pod<std::int32_t>(row.particles);
    w.pod(row.phi);
    w.pod(row.settle_time);
    w.vec(row.layers);
  }
  w.pod(c.wall_seconds);
  w.pod(c.restarts);
  putVersions(w, c.code_versions);
  writeAtomically(path, w);
}

RemovalCheckpoint readRemovalCheckpoint(const std::string& path, const std::string& identity) {
  const std::string b = readWholeFile(path, "checkpoint");
  RemovalCheckpoint c;
  Reader r = openChecked(b, path, identity, c.written_by);
  c.point.state = getState(r);
  r.tag(kTagRemoval, "removal");
  c.point.removed = r.vec<std::uint64_t>("removed disks");
  c.point.rng = r.pod<std::uint64_t>("removal generator");
  const std::uint64_t rows = r.pod<std::uint64_t>("rows");
  if (rows > 1000001) r.fail("an impossible number of rows");
  for (std::uint64_t k = 0; k < rows; ++k) {
    RemovalRecord row;
    row.removed = r.pod<std::int32_t>("rows");
    row.particles = r.pod<std::int32_t>("rows");
    row.phi = r.pod<double>("rows");
    row.settle_time = r.pod<double>("rows");
    row.layers = r.vec<double>("rows");
    c.point.rows.push_back(std::move(row));
  }
  c.wall_seconds = r.pod<double>("run times");
  c.restarts = r.pod<std::int32_t>("restarts");
  c.code_versions = getVersions(r);
  if (!r.done()) r.fail(std::to_string(b.size() - 8 - r.pos()) + " bytes left over after the state");
  return c;
}

}  // namespace rhizodem
