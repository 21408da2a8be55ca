// Scene files (YAML) ↔ Scene options. One table lists every key with its type,
// range, unit and the effect it belongs to; the parser, the validation and the
// writer all read that table, so they cannot drift apart.
//
// Numbers are converted here, not by yaml-cpp's as<T>() (which reads "010" as
// octal and accepts quoted strings): a value is a plain (unquoted) YAML scalar
// in decimal notation; ints must be whole decimal numbers; NaN/inf are refused.
#include "rhizodem/io/scene_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>

#include "rhizodem/core/errors.h"

namespace rhizodem {
namespace {

// ---------------------------------------------------------------------------
// The key table.

enum class Type { Real, Int, UInt64 };

constexpr std::uint32_t bit(Effect e) { return static_cast<std::uint32_t>(e); }
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Field {
  const char* section;  // "" = top level
  const char* key;
  Type type;
  double lo, hi;  // static range; ±inf = unbounded on that side
  bool lo_open, hi_open;
  std::uint32_t needs;  // effects this key belongs to (all of them required)
  const char* unit;     // written as a comment by sceneToYaml
  void* (*ref)(Scene&);
};

#define RHZ_REF(member) [](Scene& s) -> void* { return &s.member; }

const std::vector<Field>& fields() {
  constexpr std::uint32_t R = bit(Effect::Root);
  static const std::vector<Field> table = {
      {"", "gravity", Type::Real, 0, 1000, true, false, bit(Effect::Gravity), "m/s^2",
       RHZ_REF(gravity)},

      {"particles", "count", Type::Int, 1, 1e7, false, false, 0, "-", RHZ_REF(particles.count)},
      {"particles", "r_min", Type::Real, 0, 1, true, false, 0, "m", RHZ_REF(particles.r_min)},
      // r_max: also >= particles.r_min (checked after parsing)
      {"particles", "r_max", Type::Real, 0, 1, true, false, 0, "m", RHZ_REF(particles.r_max)},
      {"particles", "density", Type::Real, 0, 1e5, true, false, 0, "kg/m^3",
       RHZ_REF(particles.density)},
      {"particles", "seed", Type::UInt64, 0, 18446744073709551615.0, false, false, 0, "-",
       RHZ_REF(particles.seed)},
      {"particles", "columns", Type::Int, 1, 1e5, false, false, 0, "-", RHZ_REF(particles.columns)},
      {"particles", "lattice_gap", Type::Real, 0, 10, false, false, 0, "-",
       RHZ_REF(particles.lattice_gap)},

      {"contact", "kn", Type::Real, 0, 1e12, true, false, 0, "N/m", RHZ_REF(contact.kn)},
      {"contact", "kt_over_kn", Type::Real, 0, 10, true, false, bit(Effect::Friction), "-",
       RHZ_REF(contact.kt_over_kn)},
      {"contact", "alpha_n", Type::Real, 0, 1, false, false, bit(Effect::Damping), "-",
       RHZ_REF(contact.alpha_n)},
      {"contact", "gamma_t_factor", Type::Real, 0, 10, false, false,
       bit(Effect::Damping) | bit(Effect::Friction), "-", RHZ_REF(contact.gamma_t_factor)},
      {"contact", "mu", Type::Real, 0, 10, false, false, bit(Effect::Friction), "-",
       RHZ_REF(contact.mu)},
      {"contact", "mu_wall", Type::Real, 0, 10, false, false, bit(Effect::Friction), "-",
       RHZ_REF(contact.mu_wall)},
      {"contact", "cohesion_mg", Type::Real, 0, 1e4, false, false, bit(Effect::Cohesion), "<m>g",
       RHZ_REF(contact.cohesion_mg)},
      // debond_distance: also <= particles.r_min (checked after parsing)
      {"contact", "debond_distance", Type::Real, 0, kInf, false, true, bit(Effect::Cohesion), "m",
       RHZ_REF(contact.debond_distance)},

      // width: 0 or >= the lattice width, negative included (checked after parsing)
      {"box", "width", Type::Real, -kInf, kInf, true, true, 0, "m (0 = from the lattice)",
       RHZ_REF(box.width)},

      {"time", "dt", Type::Real, 0, 1, false, false, 0, "s (0 = automatic)", RHZ_REF(time.dt)},
      {"time", "safety", Type::Real, 0, 1, true, false, 0, "- (fraction of the stable bound)",
       RHZ_REF(time.safety)},
      {"time", "unsafe", Type::Int, 0, 1, false, false, 0,
       "- (1: run a given dt or root.substeps beyond the safe fraction)", RHZ_REF(time.unsafe)},
      {"time", "root_respa", Type::Int, 0, 1, false, false, 0,
       "- (1: root contacts on their own sub-step level; 0: the soil steps at their dt)",
       RHZ_REF(time.root_respa)},

      {"neighbor", "skin", Type::Real, 0, 1, true, false, 0, "m", RHZ_REF(neighbor.skin)},
      {"neighbor", "skip_checks", Type::Int, 0, 1, false, false, 0,
       "- (1: skip the neighbor checks that could find nothing; 0: check every step)",
       RHZ_REF(neighbor.skip_checks)},

      {"diagnostics", "interval", Type::Int, 1, 1e9, false, false, 0, "steps",
       RHZ_REF(diagnostics.interval)},
      {"diagnostics", "max_overlap", Type::Real, 0, 1, true, false, 0, "R_min",
       RHZ_REF(diagnostics.max_overlap)},
      {"diagnostics", "window_margin_d", Type::Real, 0, 50, false, false, 0, "<d>",
       RHZ_REF(diagnostics.window_margin_d)},
      {"diagnostics", "layers", Type::Int, 1, 1000, false, false, 0, "-",
       RHZ_REF(diagnostics.layers)},
      {"diagnostics", "energy", Type::Int, 0, 1, false, false, 0,
       "- (1: keep the soil's energy budget, reported in summary.yaml)",
       RHZ_REF(diagnostics.energy)},

      {"settle", "speed_ratio", Type::Real, 0, 1, true, false, 0, "sqrt(g<d>)",
       RHZ_REF(settle.speed_ratio)},
      {"settle", "hold_tg", Type::Real, 0, 1000, false, false, 0, "t_g", RHZ_REF(settle.hold_tg)},
      {"settle", "max_time", Type::Real, 0, 1e6, true, false, 0, "s", RHZ_REF(settle.max_time)},
      {"settle", "check_tg", Type::Real, 0, 100, true, false, 0, "t_g", RHZ_REF(settle.check_tg)},

      // removals: also < particles.count (checked after parsing)
      {"removal", "removals", Type::Int, 0, 1e6, false, false, 0, "disks",
       RHZ_REF(removal.removals)},
      {"removal", "pour_mu", Type::Real, 0, 10, false, false, 0, "-", RHZ_REF(removal.pour_mu)},

      {"root", "diameter", Type::Real, 0, 0.1, true, false, R, "m", RHZ_REF(root.diameter)},
      {"root", "density", Type::Real, 0, 1e5, true, false, R, "kg/m^3", RHZ_REF(root.density)},
      {"root", "gap_ratio", Type::Real, 0, 100, true, false, R, "- (s = d_root/d_gap)",
       RHZ_REF(root.gap_ratio)},
      {"root", "seed_x", Type::Real, 0, 1, true, true, R, "- (fraction of the box width)",
       RHZ_REF(root.seed_x)},
      {"root", "element_length", Type::Real, 0, 0.1, true, false, R, "m",
       RHZ_REF(root.element_length)},
      {"root", "tau_over_tg", Type::Real, 0, 1e6, true, false, R, "- (u_g = <d>/(tau_over_tg t_g))",
       RHZ_REF(root.tau_over_tg)},
      {"root", "growth_rate", Type::Real, 0, 10, false, false, R, "m/s (0 = from tau_over_tg)",
       RHZ_REF(root.growth_rate)},
      {"root", "kb", Type::Real, 0, 1e6, true, false, R, "N m/rad", RHZ_REF(root.kb)},
      {"root", "kb_ratio", Type::Real, 1, 1e8, false, false, R, "- (K'_b/K_b)",
       RHZ_REF(root.kb_ratio)},
      {"root", "ke_over_kn", Type::Real, 0, 1e4, true, false, R, "- (K_e/K_n)",
       RHZ_REF(root.ke_over_kn)},
      {"root", "joint_alpha", Type::Real, 0, 1, false, false, R, "-", RHZ_REF(root.joint_alpha)},
      {"root", "mu_cap", Type::Real, 0, 10, false, false, R, "-", RHZ_REF(root.mu_cap)},
      {"root", "mu_mature", Type::Real, 0, 10, false, false, R, "-", RHZ_REF(root.mu_mature)},
      {"root", "mass_scale", Type::Real, 1e-3, 1e9, false, false, R, "- (1 = off)",
       RHZ_REF(root.mass_scale)},
      {"root", "meristem_mass_follows_length", Type::Int, 0, 1, false, false, R,
       "- (1: m, I follow the length; 0: fixed at l_g)", RHZ_REF(root.meristem_mass_follows_length)},
      {"root", "max_depth", Type::Real, 0, 100, true, false, R, "m below the surface",
       RHZ_REF(root.max_depth)},
      {"root", "floor_margin_d", Type::Real, 0, 1000, false, false, R, "<d>",
       RHZ_REF(root.floor_margin_d)},
      {"root", "max_time", Type::Real, 0, 1e6, false, false, R, "s (0 = 3 max_depth/u_g)",
       RHZ_REF(root.max_time)},
      {"root", "substeps", Type::Int, 0, 100000, false, false, R, "- (0 = automatic)",
       RHZ_REF(root.substeps)},
      {"root", "contact_substeps", Type::Int, 0, 100000, false, false, R,
       "- (root-contact sub-steps per step with time.root_respa; 0 = automatic)",
       RHZ_REF(root.contact_substeps)},
      {"root", "record_interval", Type::Int, 1, 1e9, false, false, R, "steps",
       RHZ_REF(root.record_interval)},
  };
  return table;
}

#undef RHZ_REF

const std::vector<std::string>& sectionNames() {
  static const std::vector<std::string> s = {"particles", "contact",     "box",    "time",
                                             "neighbor",  "diagnostics", "settle", "removal",
                                             "root"};
  return s;
}

std::vector<std::string> topLevelKeys() {
  std::vector<std::string> k = {"scene", "effects", "gravity"};
  for (const auto& s : sectionNames()) k.push_back(s);
  return k;
}

std::vector<std::string> keysOf(const std::string& section) {
  std::vector<std::string> k;
  for (const auto& f : fields())
    if (section == f.section) k.push_back(f.key);
  return k;
}

const Field* findField(const std::string& section, const std::string& key) {
  for (const auto& f : fields())
    if (section == f.section && key == f.key) return &f;
  return nullptr;
}

std::string pathOf(const Field& f) {
  return *f.section ? std::string(f.section) + "." + f.key : std::string(f.key);
}

const std::vector<std::pair<std::string, SceneKind>>& kindTable() {
  static const std::vector<std::pair<std::string, SceneKind>> t = {
      {"sediment", SceneKind::Sediment},
      {"removal", SceneKind::Removal},
      {"grow", SceneKind::Grow},
      {"penetrometer", SceneKind::Penetrometer}};
  return t;
}

std::string kindName(SceneKind k) { return sceneKindName(k); }

bool isRootKind(SceneKind k) { return k == SceneKind::Grow || k == SceneKind::Penetrometer; }

// Sections that belong to some scene kinds only.
// A grow/penetrometer scene runs in a prepared sample: the soil sections come
// from the sample file, so giving them here would be silently ignored.
bool sectionApplies(const std::string& section, SceneKind k) {
  if (section == "removal") return k == SceneKind::Removal;
  if (section == "root") return isRootKind(k);
  if (section == "particles" || section == "contact" || section == "box" || section == "settle")
    return !isRootKind(k);
  return true;
}

std::string whereSectionApplies(const std::string& section) {
  if (section == "root") return "'scene: grow' and 'scene: penetrometer' only";
  if (section == "removal") return "'scene: removal' only";
  return "scenes that make a sample (sediment, removal); a grow or penetrometer scene takes the "
         "soil from its sample file";
}

// ---------------------------------------------------------------------------
// Formatting.

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Shortest decimal form that reads back as the same double (messages, docs).
std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  int p = 1;
  for (; p < 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  // Plain notation up to 1e6 ("300", not "3e+02").
  const int exponent = v == 0 ? 0 : static_cast<int>(std::floor(std::log10(std::fabs(v))));
  if (exponent >= p && exponent < 6) p = exponent + 1;
  std::snprintf(buf, sizeof buf, "%.*g", p, v);
  std::string s = buf;
  // "1e+12" -> "1e12", "1e-05" -> "1e-5"
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    std::string sign = ex[0] == '-' ? "-" : "";
    ex = ex.substr(ex[0] == '-' || ex[0] == '+' ? 1 : 0);
    ex.erase(0, std::min(ex.find_first_not_of('0'), ex.size() - 1));
    s = mant + "e" + sign + ex;
  }
  return s;
}

// Exactly what the writer emits for a double: 17 significant digits.
std::string num17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// An override as the scene's text: a whole number in full (an integer key
// reads it), any other value in its shortest form, as messages show it.
std::string overrideText(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e17) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  return num(v);
}

std::string rangeText(const Field& f) {
  if (f.type == Type::UInt64) return "[0, 18446744073709551615]";
  auto bound = [&](double v) {
    return f.type == Type::Int ? std::to_string(static_cast<long long>(v)) : num(v);
  };
  std::string s = f.lo_open ? "(" : "[";
  s += bound(f.lo) + ", " + bound(f.hi);
  s += f.hi_open ? ")" : "]";
  return s;
}

std::string typeName(Type t) {
  switch (t) {
    case Type::Real:
      return "a finite real number";
    case Type::Int:
      return "a whole decimal number";
    case Type::UInt64:
      return "an unsigned 64-bit integer";
  }
  return "?";
}

// How a node that is not what we want looks, for messages.
std::string describeNode(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "an empty value";
    case YAML::NodeType::Scalar:
      return "the scalar '" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      return "nothing";
  }
  return "?";
}

bool isQuoted(const YAML::Node& n) { return n.Tag() == "!"; }

[[noreturn]] void fail(const std::string& msg) { throw ConfigError(msg); }

// Edit distance for "did you mean" on unknown keys.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

[[noreturn]] void unknownKey(const std::string& path, const std::string& key,
                             const std::vector<std::string>& allowed) {
  std::string msg = path + ": unknown key (allowed: " + join(allowed) + ")";
  std::string best;
  std::size_t best_d = 3;  // suggest only close matches
  for (const auto& a : allowed) {
    const std::size_t d = editDistance(key, a);
    if (d < best_d) best_d = d, best = a;
  }
  if (!best.empty()) msg += "; did you mean '" + best + "'?";
  fail(msg);
}

// ---------------------------------------------------------------------------
// Scalars.

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool looksNonFinite(const std::string& s) {
  std::string t = lower(s);
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
  return t == ".inf" || t == ".nan" || t == "inf" || t == "nan" || t == "infinity";
}

// The text of a scalar that must hold a number, or an error naming why not.
const std::string& numberText(const YAML::Node& n, const std::string& path, Type t) {
  if (n.IsNull()) fail(path + " has no value (expected " + typeName(t) + ")");
  if (!n.IsScalar()) fail(path + " is " + describeNode(n) + ", expected " + typeName(t));
  if (isQuoted(n))
    fail(path + " = \"" + n.Scalar() + "\" is a quoted string, expected " + typeName(t) +
         " (write it without quotes)");
  return n.Scalar();
}

double parseReal(const YAML::Node& n, const std::string& path) {
  const std::string& s = numberText(n, path, Type::Real);
  if (looksNonFinite(s)) fail(path + " = " + s + " is not a finite number");
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+' && b + 1 != e && b[1] != '-' && b[1] != '+') ++b;
  double v = 0;
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range)
    fail(path + " = " + s + " is not representable as a finite double");
  if (r.ec != std::errc() || r.ptr != e || s.empty())
    fail(path + " = '" + s + "' is not a number (expected " + typeName(Type::Real) + ")");
  if (!std::isfinite(v)) fail(path + " = " + s + " is not a finite number");
  return v;
}

// Whole decimal numbers only: no '.', no exponent, no 0x/0o prefix.
template <class T>
T parseInteger(const YAML::Node& n, const Field& f, const std::string& path) {
  const std::string& s = numberText(n, path, f.type);
  const char* b = s.data();
  const char* e = s.data() + s.size();
  const bool negative = b != e && *b == '-';
  if (b != e && *b == '+') ++b;
  const bool digits =
      (negative ? b + 1 : b) != e &&
      std::all_of(negative ? b + 1 : b, e, [](char c) { return c >= '0' && c <= '9'; });
  if (!digits) {
    std::string why = looksNonFinite(s) ? "is not a finite number" : "is not an integer";
    fail(path + " = " + s + " " + why + " (expected " + typeName(f.type) + " in " + rangeText(f) +
         ")");
  }
  if (negative && std::is_unsigned<T>::value)
    fail(path + " = " + s + " is negative (expected " + typeName(f.type) + " in " + rangeText(f) +
         ")");
  T v{};
  const auto r = std::from_chars(b, e, v, 10);
  if (r.ec == std::errc::result_out_of_range)
    fail(path + " = " + s + " is out of range " + rangeText(f));
  if (r.ec != std::errc() || r.ptr != e)
    fail(path + " = " + s + " is not an integer (expected " + typeName(f.type) + ")");
  return v;
}

bool inRange(const Field& f, double v) {
  const bool lo_ok = f.lo_open ? v > f.lo : v >= f.lo;
  const bool hi_ok = f.hi_open ? v < f.hi : v <= f.hi;
  return lo_ok && hi_ok;
}

// ---------------------------------------------------------------------------
// The parser.

struct Parser {
  Scene scene;
  std::map<std::string, std::string> given;  // key path -> text as written

  // The value of a key for messages: as written, or the default.
  std::string shown(const std::string& path, double v) const {
    const auto it = given.find(path);
    return it != given.end() ? it->second : num(v) + " (default)";
  }

  std::string effectsText() const { return "effects [" + scene.effects.describe() + "]"; }

  void readField(const Field& f, const YAML::Node& n) {
    const std::string path = pathOf(f);
    for (const auto& [name, e] : effectTable())
      if ((f.needs & bit(e)) && !scene.effects.has(e))
        fail(path + " is given but effect '" + name + "' is not in " + effectsText() +
             " (the key would have no effect; remove it or add the effect)");
    void* p = f.ref(scene);
    double v = 0;
    switch (f.type) {
      case Type::Real:
        v = parseReal(n, path);
        break;
      case Type::Int:
        v = static_cast<double>(parseInteger<long long>(n, f, path));
        break;
      case Type::UInt64:  // every uint64 is allowed
        *static_cast<std::uint64_t*>(p) = parseInteger<std::uint64_t>(n, f, path);
        given[path] = n.Scalar();
        return;
    }
    if (!inRange(f, v)) fail(path + " = " + n.Scalar() + " is out of range " + rangeText(f));
    if (f.type == Type::Real)
      *static_cast<double*>(p) = v;
    else
      *static_cast<int*>(p) = static_cast<int>(v);  // exact: |v| <= 1e9 by the range
    given[path] = n.Scalar();
  }

  // Iterates a map, refusing non-scalar and repeated keys.
  template <class Fn>
  void forEachKey(const YAML::Node& map, const std::string& prefix, Fn fn) {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar())
        fail((prefix.empty() ? "top level" : prefix) + ": a key is " + describeNode(kv.first) +
             ", expected a plain name");
      const std::string key = kv.first.Scalar();
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (!seen.insert(key).second) fail(path + ": key is given twice");
      fn(key, path, kv.second);
    }
  }

  void readSection(const std::string& section, const YAML::Node& n) {
    if (!n.IsMap())
      fail(section + " is " + describeNode(n) + ", expected a map with keys " +
           join(keysOf(section)));
    if (!sectionApplies(section, scene.kind))
      fail(section + ": section is given but scene is '" + kindName(scene.kind) + "' (it applies to " +
           whereSectionApplies(section) + ")");
    forEachKey(n, section,
               [&](const std::string& key, const std::string& path, const YAML::Node& v) {
                 const Field* f = findField(section, key);
                 if (!f) unknownKey(path, key, keysOf(section));
                 readField(*f, v);
               });
  }

  void readKind(const YAML::Node& n) {
    std::vector<std::string> allowed;
    for (const auto& [name, kind] : kindTable()) allowed.push_back(name);
    if (!n.IsScalar()) fail("scene is " + describeNode(n) + ", expected one of: " + join(allowed));
    for (const auto& [name, kind] : kindTable())
      if (n.Scalar() == name) {
        scene.kind = kind;
        return;
      }
    fail("scene = '" + n.Scalar() + "' is not a scene kind (allowed: " + join(allowed) + ")");
  }

  void readEffects(const YAML::Node& n) {
    if (!n.IsSequence())
      fail("effects is " + describeNode(n) + ", expected a list of effect names such as [" +
           join(EffectSet::soilDefault().names()) + "]");
    std::vector<std::string> names;
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar())
        fail("effects[" + std::to_string(i) + "] is " + describeNode(n[i]) +
             ", expected an effect name");
      names.push_back(n[i].Scalar());
    }
    scene.effects = parseEffects(names, "effects");
  }

  void read(const YAML::Node& root) {
    if (!root.IsMap())
      fail("the scene is " + describeNode(root) + ", expected a map of keys (" +
           join(topLevelKeys()) + ")");
    // Top-level names first: scene kind and effects decide which keys are allowed.
    std::map<std::string, YAML::Node> top;
    forEachKey(root, "", [&](const std::string& key, const std::string& path, const YAML::Node& v) {
      const auto keys = topLevelKeys();
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) unknownKey(path, key, keys);
      top.emplace(key, v);
    });
    if (top.count("scene")) readKind(top["scene"]);
    if (top.count("effects")) readEffects(top["effects"]);
    if (top.count("gravity")) readField(*findField("", "gravity"), top["gravity"]);
    for (const auto& section : sectionNames())
      if (top.count(section)) readSection(section, top[section]);
    crossChecks();
  }

  // Constraints between keys, checked once everything (given or default) is known.
  void crossChecks() {
    const Scene& s = scene;
    const auto& P = s.particles;
    if (P.r_max < P.r_min)
      fail("particles.r_max = " + shown("particles.r_max", P.r_max) +
           " is out of range [particles.r_min = " + shown("particles.r_min", P.r_min) + ", 1]");
    if (s.contact.debond_distance > P.r_min)
      fail("contact.debond_distance = " +
           shown("contact.debond_distance", s.contact.debond_distance) +
           " is out of range [0, particles.r_min = " + shown("particles.r_min", P.r_min) + "]");
    if (s.box.width != 0.0) {
      const double a = 2.0 * P.r_max * (1.0 + P.lattice_gap);
      const double lattice = P.columns * a + a / 2.0;
      if (s.box.width < lattice)
        fail("box.width = " + shown("box.width", s.box.width) + " is less than the lattice width " +
             num(lattice) +
             " m (particles.columns * a + a/2 with a = 2 r_max (1 + lattice_gap) = " + num(a) +
             " m); use 0 (= the lattice width) or a width >= " + num(lattice));
    }
    // A grow or penetrometer scene takes f_c from its sample (it has no contact section).
    if (s.effects.has(Effect::Cohesion) && s.contact.cohesion_mg == 0.0 && !isRootKind(s.kind))
      fail("effect 'cohesion' is in " + effectsText() +
           " but contact.cohesion_mg = " + shown("contact.cohesion_mg", 0.0) +
           " (the effect would do nothing); give contact.cohesion_mg > 0 or remove the effect");
    if (isRootKind(s.kind) != s.effects.has(Effect::Root))
      fail(isRootKind(s.kind)
               ? "scene: " + kindName(s.kind) + " requires effect 'root', but it is not in " +
                     effectsText()
               : "effect 'root' is in " + effectsText() + " but scene is '" + kindName(s.kind) +
                     "' (a root grows in 'scene: grow' or 'scene: penetrometer')");
    if (s.kind == SceneKind::Removal) {
      if (!s.effects.has(Effect::Friction))
        fail(
            "scene: removal requires effect 'friction' (friction is switched from "
            "removal.pour_mu to contact.mu), but it is not in " +
            effectsText());
      if (s.removal.removals >= P.count)
        fail("removal.removals = " + shown("removal.removals", s.removal.removals) +
             " must be less than particles.count = " + shown("particles.count", P.count));
    }
  }
};

}  // namespace

// ---------------------------------------------------------------------------

Scene parseScene(const std::string& yaml_text, const std::string& origin,
                 const SceneOverrides& overrides) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": YAML error: " + e.what());
  }
  if (docs.empty() || (docs.size() == 1 && docs[0].IsNull()))
    throw ConfigError(origin +
                      ": the scene is empty (expected a map of keys, e.g. "
                      "'scene: sediment')");
  if (docs.size() > 1)
    throw ConfigError(origin + ": holds " + std::to_string(docs.size()) +
                      " YAML documents; a scene file holds one");
  for (const auto& [path, value] : overrides) {
    const auto dot = path.find('.');
    if (dot == std::string::npos || !findField(path.substr(0, dot), path.substr(dot + 1)))
      throw ConfigError(origin + ": override of unknown key '" + path + "'");
    if (!docs[0].IsMap())
      throw ConfigError(origin + ": the scene is not a map of keys, cannot override " + path);
    docs[0][path.substr(0, dot)][path.substr(dot + 1)] = overrideText(value);
  }
  Parser p;
  try {
    p.read(docs[0]);
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": YAML error: " + e.what());
  }
  return p.scene;
}

Scene loadScene(const std::string& path, const SceneOverrides& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError("cannot read scene file '" + path + "': it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read scene file '" + path + "': " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError("cannot read scene file '" + path + "': read error");
  return parseScene(text.str(), path, overrides);
}

std::string sceneKeyRange(const std::string& path) {
  const auto dot = path.find('.');
  const Field* f = dot == std::string::npos ? findField("", path)
                                            : findField(path.substr(0, dot), path.substr(dot + 1));
  if (!f) throw ConfigError("unknown scene key '" + path + "'");
  return rangeText(*f);
}

std::string sceneToYaml(const Scene& scene) {
  Scene s = scene;  // the table's accessors take a mutable Scene
  const std::uint32_t have = s.effects.bits();
  auto applies = [&](const Field& f) { return (f.needs & have) == f.needs; };
  auto value = [&](const Field& f) -> std::string {
    void* p = f.ref(s);
    switch (f.type) {
      case Type::Real:
        return num17(*static_cast<double*>(p));
      case Type::Int:
        return std::to_string(*static_cast<int*>(p));
      case Type::UInt64:
        return std::to_string(*static_cast<std::uint64_t*>(p));
    }
    return "";
  };
  auto line = [](const std::string& indent, const Field& f, const std::string& v) {
    std::string l = indent + f.key + ": " + v;
    l.resize(std::max<std::size_t>(l.size() + 1, 36), ' ');
    return l + "# " + f.unit + "\n";
  };

  std::ostringstream out;
  out << "# rhizodem scene (keys: README.md, section Scene files)\n";
  out << "scene: " << kindName(s.kind) << "\n";
  out << "effects: [" << join(s.effects.names()) << "]\n";
  for (const auto& f : fields())
    if (!*f.section && applies(f)) out << line("", f, value(f));
  for (const auto& section : sectionNames()) {
    if (!sectionApplies(section, s.kind)) continue;
    std::string body;
    for (const auto& f : fields())
      if (section == f.section && applies(f)) body += line("  ", f, value(f));
    if (!body.empty()) out << section << ":\n" << body;
  }
  return out.str();
}

}  // namespace rhizodem
