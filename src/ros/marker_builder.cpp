#include "rhizodem/ros/marker_builder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>

#include "rhizodem/core/errors.h"

namespace rhizodem {
namespace {

using visualization_msgs::Marker;

// Layer heights [m] (top-down view: a larger z is drawn over a smaller one).
// Far apart: the depth buffer of rviz's orthographic camera is coarse (1 mm
// steps put the force chains under the disks).
constexpr double kZParticles = 0.0;
constexpr double kZChains = 0.02;
constexpr double kZRoot = 0.04;
constexpr double kZArrow = 0.06;

constexpr double kBoxLineWidth = 5e-4;     // [m]
constexpr double kArrowShaft = 6e-4;       // [m] diameter
constexpr double kArrowHead = 1.6e-3;      // [m] diameter
constexpr double kArrowHeadLength = 2.5e-3;  // [m]

std_msgs::ColorRGBA rgba(double r, double g, double b, double a = 1) {
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(r);
  c.g = static_cast<float>(g);
  c.b = static_cast<float>(b);
  c.a = static_cast<float>(a);
  return c;
}

const std_msgs::ColorRGBA kChainColor = rgba(0.08, 0.08, 0.12);
const std_msgs::ColorRGBA kRootColor = rgba(0.20, 0.68, 0.36);
const std_msgs::ColorRGBA kSeedColor = rgba(0.55, 0.38, 0.18);
const std_msgs::ColorRGBA kArrowColor = rgba(0.15, 0.55, 0.95);
const std_msgs::ColorRGBA kBoxColor = rgba(0.75, 0.75, 0.78);

Marker makeMarker(const std_msgs::Header& source, const MarkerOptions& o, const char* ns, int id,
                  int type) {
  Marker m;
  m.header.stamp = source.stamp;
  m.header.frame_id = o.frame_id;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1;
  m.scale.x = m.scale.y = m.scale.z = 1;
  m.color = rgba(1, 1, 1);
  return m;
}

Marker deleted(const std_msgs::Header& source, const MarkerOptions& o, const char* ns, int id) {
  Marker m = makeMarker(source, o, ns, id, Marker::TRIANGLE_LIST);
  m.action = Marker::DELETE;
  return m;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

std_msgs::ColorRGBA shaded(std_msgs::ColorRGBA c, double f) {
  c.r = static_cast<float>(c.r * f);
  c.g = static_cast<float>(c.g * f);
  c.b = static_cast<float>(c.b * f);
  return c;
}

// A filled disk as a fan of `segments` counter-clockwise triangles
// (centre, rim k, rim k+1): centre vertex `color`, rim vertices `rim`.
void addDisk(Marker& m, double x, double y, double r, int segments,
             const std_msgs::ColorRGBA& color, const std_msgs::ColorRGBA& rim) {
  const double step = 2 * M_PI / segments;
  for (int k = 0; k < segments; ++k) {
    m.points.push_back(point(x, y, 0));
    m.points.push_back(point(x + r * std::cos(k * step), y + r * std::sin(k * step), 0));
    m.points.push_back(point(x + r * std::cos((k + 1) * step), y + r * std::sin((k + 1) * step), 0));
    m.colors.push_back(color);
    m.colors.push_back(rim);
    m.colors.push_back(rim);
  }
}

void checkParticles(const ParticleStates& p) {
  if (p.y.size() != p.x.size() || p.radius.size() != p.x.size())
    throw ConfigError("ParticleStates: x, y and radius of different lengths (" +
                      std::to_string(p.x.size()) + ", " + std::to_string(p.y.size()) + ", " +
                      std::to_string(p.radius.size()) + ")");
}

void checkContacts(const ContactForces& c) {
  if (c.j.size() != c.i.size() || c.normal_force.size() != c.i.size())
    throw ConfigError("ContactForces: i, j and normal_force of different lengths (" +
                      std::to_string(c.i.size()) + ", " + std::to_string(c.j.size()) + ", " +
                      std::to_string(c.normal_force.size()) + ")");
  if (!c.kind.empty() && c.kind.size() != c.i.size())
    throw ConfigError("ContactForces: kind and i of different lengths (" +
                      std::to_string(c.kind.size()) + ", " + std::to_string(c.i.size()) + ")");
}

// A touching particle pair: the chains and the disks' colours are made of
// those (no kind: a message with pairs only; a cohesive pair not touching
// has no elastic force).
bool touchingPair(const ContactForces& c, std::size_t k) {
  return c.kind.empty() || (c.kind[k] == ContactForces::PAIR && c.normal_force[k] != 0.0);
}

bool inRange(int k, std::size_t n) { return k >= 0 && static_cast<std::size_t>(k) < n; }

// Mean |elastic normal force| over the touching pairs.
double meanPairForce(const ContactForces& c) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < c.i.size(); ++k)
    if (touchingPair(c, k)) {
      s += std::abs(c.normal_force[k]);
      ++n;
    }
  return n ? s / static_cast<double>(n) : 0;
}

}  // namespace

int chainClass(double normal_force, double mean_normal_force) {
  const double f = std::abs(normal_force);
  if (!(mean_normal_force > 0) || f < mean_normal_force) return -1;
  int k = 0;
  while (k + 1 < kChainClasses && f >= std::ldexp(mean_normal_force, k + 1)) ++k;
  return k;
}

std::vector<double> meanNormalForces(std::size_t n, const ContactForces& c) {
  checkContacts(c);
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (std::size_t k = 0; k < c.i.size(); ++k) {
    if (!touchingPair(c, k) || !inRange(c.i[k], n) || !inRange(c.j[k], n)) continue;
    for (int p : {c.i[k], c.j[k]}) {
      sum[p] += std::abs(c.normal_force[k]);
      ++count[p];
    }
  }
  for (std::size_t p = 0; p < n; ++p)
    if (count[p] > 0) sum[p] /= count[p];
  return sum;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p / 100 * static_cast<double>(values.size()));
  const std::size_t k = static_cast<std::size_t>(std::clamp(rank, 1.0, double(values.size())));
  return values[k - 1];
}

std_msgs::ColorRGBA forceColor(double t) {
  static const double stops[3][3] = {{0.86, 0.86, 0.84}, {0.97, 0.60, 0.25}, {0.72, 0.05, 0.05}};
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  const int k = t < 0.5 ? 0 : 1;
  const double u = (t - 0.5 * k) / 0.5;
  const double* a = stops[k];
  const double* b = stops[k + 1];
  return rgba(a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]));
}

Marker particleMarker(const ParticleStates& p, const ContactForces* c, const MarkerOptions& o) {
  checkParticles(p);
  const std::size_t n = p.x.size();
  if (n == 0) return deleted(p.header, o, marker_ns::kParticles, 0);
  std::vector<double> mean = c ? meanNormalForces(n, *c) : std::vector<double>(n, 0.0);
  double reference = o.color_force;
  if (!(reference > 0)) {
    std::vector<double> loaded;
    std::copy_if(mean.begin(), mean.end(), std::back_inserter(loaded), [](double f) { return f > 0; });
    reference = percentile(std::move(loaded), o.color_percentile);
  }
  Marker m = makeMarker(p.header, o, marker_ns::kParticles, 0, Marker::TRIANGLE_LIST);
  m.pose.position.z = kZParticles;
  m.points.reserve(3 * o.disk_segments * n);
  m.colors.reserve(3 * o.disk_segments * n);
  for (std::size_t i = 0; i < n; ++i) {
    const std_msgs::ColorRGBA col = forceColor(reference > 0 ? mean[i] / reference : 0);
    addDisk(m, p.x[i], p.y[i], p.radius[i], o.disk_segments, col, shaded(col, kDiskRimShade));
  }
  return m;
}

std::vector<Marker> chainMarkers(const ParticleStates& p, const ContactForces& c,
                                 const MarkerOptions& o) {
  checkParticles(p);
  checkContacts(c);
  const double mean = meanPairForce(c);
  std::vector<Marker> out;
  for (int k = 0; k < kChainClasses; ++k) {
    Marker m = makeMarker(c.header, o, marker_ns::kChains, k, Marker::LINE_LIST);
    m.pose.position.z = kZChains;
    m.scale.x = (k + 1) * o.chain_width;
    m.color = kChainColor;
    out.push_back(m);
  }
  const std::size_t n = p.x.size();
  for (std::size_t e = 0; e < c.i.size(); ++e) {
    if (!touchingPair(c, e)) continue;
    const int k = chainClass(c.normal_force[e], mean);
    if (k < 0 || !inRange(c.i[e], n) || !inRange(c.j[e], n)) continue;
    out[k].points.push_back(point(p.x[c.i[e]], p.y[c.i[e]], 0));
    out[k].points.push_back(point(p.x[c.j[e]], p.y[c.j[e]], 0));
  }
  for (Marker& m : out)
    if (m.points.empty()) m = deleted(c.header, o, marker_ns::kChains, m.id);
  return out;
}

std::vector<Marker> rootMarkers(const RootState& r, const MarkerOptions& o) {
  if (r.joint_y.size() != r.joint_x.size())
    throw ConfigError("RootState: joint_x and joint_y of different lengths (" +
                      std::to_string(r.joint_x.size()) + ", " + std::to_string(r.joint_y.size()) +
                      ")");
  const std::size_t n = r.joint_x.size();
  if (n < 2 || !(r.radius > 0))
    return {deleted(r.header, o, marker_ns::kRoot, 0), deleted(r.header, o, marker_ns::kRoot, 1),
            deleted(r.header, o, marker_ns::kRoot, 2)};
  Marker strip = makeMarker(r.header, o, marker_ns::kRoot, 0, Marker::LINE_STRIP);
  strip.pose.position.z = kZRoot;
  strip.scale.x = 2 * r.radius;
  strip.color = kRootColor;
  for (std::size_t k = 0; k < n; ++k) strip.points.push_back(point(r.joint_x[k], r.joint_y[k], 0));
  // Round joints and tip: a disk of the root radius at every joint but the seed.
  Marker joints = makeMarker(r.header, o, marker_ns::kRoot, 1, Marker::TRIANGLE_LIST);
  joints.pose.position.z = kZRoot;
  for (std::size_t k = 1; k < n; ++k)
    addDisk(joints, r.joint_x[k], r.joint_y[k], r.radius, o.disk_segments, kRootColor, kRootColor);
  Marker seed = makeMarker(r.header, o, marker_ns::kRoot, 2, Marker::TRIANGLE_LIST);
  seed.pose.position.z = kZRoot + 0.01;
  addDisk(seed, r.joint_x[0], r.joint_y[0], r.radius, o.disk_segments, kSeedColor, kSeedColor);
  return {strip, joints, seed};
}

Marker capForceMarker(const RootCapForce& c, const MarkerOptions& o) {
  const double f = std::hypot(c.force_x, c.force_y);
  if (!(f > 0) || !std::isfinite(f)) return deleted(c.header, o, marker_ns::kCapForce, 0);
  const double length = std::min(o.arrow_scale * f, o.arrow_max_length);
  Marker m = makeMarker(c.header, o, marker_ns::kCapForce, 0, Marker::ARROW);
  m.pose.position.z = kZArrow;
  m.scale.x = kArrowShaft;
  m.scale.y = kArrowHead;
  m.scale.z = kArrowHeadLength;
  m.color = kArrowColor;
  m.points.push_back(point(c.tip_x, c.tip_y, 0));
  m.points.push_back(point(c.tip_x + length * c.force_x / f, c.tip_y + length * c.force_y / f, 0));
  return m;
}

Marker boxMarker(const ParticleStates& p, const MarkerOptions& o) {
  checkParticles(p);
  if (p.x.empty()) return deleted(p.header, o, marker_ns::kBox, 0);
  double right = 0, top = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    right = std::max(right, p.x[i] + p.radius[i]);
    top = std::max(top, p.y[i] + p.radius[i]);
  }
  const double w = o.box_width > 0 ? o.box_width : right;
  Marker m = makeMarker(p.header, o, marker_ns::kBox, 0, Marker::LINE_LIST);
  m.pose.position.z = kZParticles;
  m.scale.x = kBoxLineWidth;
  m.color = kBoxColor;
  for (const auto& [x0, y0, x1, y1] :
       {std::array<double, 4>{0, 0, w, 0}, {0, 0, 0, top}, {w, 0, w, top}}) {
    m.points.push_back(point(x0, y0, 0));
    m.points.push_back(point(x1, y1, 0));
  }
  return m;
}

visualization_msgs::MarkerArray buildMarkers(const LatestMessages& m, const MarkerOptions& o) {
  visualization_msgs::MarkerArray out;
  if (m.particles) {
    out.markers.push_back(boxMarker(*m.particles, o));
    out.markers.push_back(particleMarker(*m.particles, m.contacts.get(), o));
    if (m.contacts)
      for (Marker& c : chainMarkers(*m.particles, *m.contacts, o)) out.markers.push_back(c);
  }
  if (m.root)
    for (Marker& r : rootMarkers(*m.root, o)) out.markers.push_back(r);
  if (m.cap_force) out.markers.push_back(capForceMarker(*m.cap_force, o));
  return out;
}

}  // namespace rhizodem
