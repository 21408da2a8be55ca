// rviz markers from messages: exact geometry, chain classes, colour order.
#include <gtest/gtest.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <set>
#include <tuple>
#include <utility>

#include "rhizodem/core/errors.h"
#include "rhizodem/ros/marker_builder.h"

namespace rhizodem {
namespace {

using visualization_msgs::Marker;

// Disks of radius r at (x_k, 0.02), and contacts (i, j, normal force).
ParticleStates disks(const std::vector<double>& x, double r) {
  ParticleStates p;
  p.header.stamp.fromSec(1.5);
  for (double xi : x) {
    p.x.push_back(xi);
    p.y.push_back(0.02);
    p.radius.push_back(r);
  }
  return p;
}

ContactForces contacts(const std::vector<std::tuple<int, int, double>>& c) {
  ContactForces m;
  for (const auto& [i, j, fn] : c) {
    m.i.push_back(i);
    m.j.push_back(j);
    m.normal_force.push_back(fn);
  }
  return m;
}

// Two touching disks of radius 1 mm with a normal force of 0.5 N between them.
const ParticleStates kPair = disks({0.010, 0.012}, 1e-3);
const ContactForces kPairContact = contacts({{0, 1, 0.5}});

TEST(Markers, DisksAreTriangleFansOfTheTrueRadius) {
  MarkerOptions o;
  const Marker m = particleMarker(kPair, &kPairContact, o);
  EXPECT_EQ(m.ns, "particles");
  EXPECT_EQ(m.id, 0);
  EXPECT_EQ(m.type, Marker::TRIANGLE_LIST);
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.header.stamp.toSec(), 1.5);
  ASSERT_EQ(m.points.size(), 2u * 16 * 3);
  ASSERT_EQ(m.colors.size(), m.points.size());
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    const std::size_t disk = v / (16 * 3);
    const double dx = m.points[v].x - kPair.x[disk], dy = m.points[v].y - kPair.y[disk];
    const double expected = v % 3 == 0 ? 0.0 : 1e-3;
    EXPECT_NEAR(std::hypot(dx, dy), expected, 1e-15) << "vertex " << v;
  }
  // Counter-clockwise triangles (normal +z, towards the top-down camera).
  const auto& a = m.points[0];
  const auto& b = m.points[1];
  const auto& c = m.points[2];
  EXPECT_GT((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x), 0);
}

TEST(Markers, ChainBetweenTheTwoCentresInTheFirstClass) {
  MarkerOptions o;
  o.chain_width = 3e-4;
  const std::vector<Marker> c = chainMarkers(kPair, kPairContact, o);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].ns, "force_chains");
  EXPECT_EQ(c[0].type, Marker::LINE_LIST);
  EXPECT_EQ(c[0].action, Marker::ADD);
  EXPECT_EQ(c[0].scale.x, 3e-4);
  ASSERT_EQ(c[0].points.size(), 2u);
  EXPECT_EQ(c[0].points[0].x, 0.010);
  EXPECT_EQ(c[0].points[1].x, 0.012);
  EXPECT_EQ(c[0].points[0].y, 0.02);
  EXPECT_EQ(c[0].points[1].y, 0.02);
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(c[k].id, k);
    EXPECT_EQ(c[k].action, Marker::DELETE);
  }
}

TEST(Markers, ChainClassesAreOneTwoFourTimesTheMean) {
  EXPECT_EQ(chainClass(0.99, 1), -1);
  EXPECT_EQ(chainClass(1.0, 1), 0);
  EXPECT_EQ(chainClass(1.99, 1), 0);
  EXPECT_EQ(chainClass(2.0, 1), 1);
  EXPECT_EQ(chainClass(3.99, 1), 1);
  EXPECT_EQ(chainClass(4.0, 1), 2);
  EXPECT_EQ(chainClass(100, 1), 2);
  EXPECT_EQ(chainClass(-4.0, 1), 2);
  EXPECT_EQ(chainClass(1.0, 0), -1);

  // Forces 1, 1, 1, 9: mean 3, so only the 9 N contact is drawn, in class 1
  // (6 ≤ 9 < 12), with twice the base width.
  const ParticleStates p = disks({0.01, 0.012, 0.014, 0.016, 0.018}, 1e-3);
  MarkerOptions o;
  const auto c = chainMarkers(p, contacts({{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 4, 9}}), o);
  EXPECT_EQ(c[0].action, Marker::DELETE);
  EXPECT_EQ(c[2].action, Marker::DELETE);
  ASSERT_EQ(c[1].points.size(), 2u);
  EXPECT_EQ(c[1].points[0].x, 0.016);
  EXPECT_EQ(c[1].points[1].x, 0.018);
  EXPECT_EQ(c[1].scale.x, 2 * o.chain_width);
}

TEST(Markers, MeanNormalForcePerParticleAndPercentile) {
  // A–B 1 N, B–C 3 N, and a contact with a particle that is not there.
  const auto mean = meanNormalForces(4, contacts({{0, 1, 1}, {1, 2, -3}, {2, 7, 50}}));
  EXPECT_EQ(mean, (std::vector<double>{1, 2, 3, 0}));
  EXPECT_EQ(percentile({5, 1, 3, 2, 4}, 50), 3);
  EXPECT_EQ(percentile({5, 1, 3, 2, 4}, 100), 5);
  EXPECT_EQ(percentile({5, 1, 3, 2, 4}, 20), 1);
  EXPECT_EQ(percentile({5, 1, 3, 2, 4}, 1), 1);
  EXPECT_EQ(percentile({}, 95), 0);
}

TEST(Markers, DiskColourFollowsTheMeanNormalForce) {
  // Means 1, 2, 3 N; the 95th percentile of {1, 2, 3} is 3 N.
  const ParticleStates p = disks({0.010, 0.012, 0.014}, 1e-3);
  const ContactForces c = contacts({{0, 1, 1}, {1, 2, 3}});
  const Marker m = particleMarker(p, &c, MarkerOptions{});
  const std::size_t per_disk = 16 * 3;
  for (int i = 0; i < 3; ++i) {
    const std_msgs::ColorRGBA want = forceColor((i + 1) / 3.0);
    const std_msgs::ColorRGBA& centre = m.colors[i * per_disk];
    const std_msgs::ColorRGBA& rim = m.colors[i * per_disk + 1];
    EXPECT_EQ(centre, want);
    EXPECT_FLOAT_EQ(rim.g, static_cast<float>(want.g * kDiskRimShade));
  }
  const auto& a = m.colors[0];
  const auto& b = m.colors[per_disk];
  const auto& d = m.colors[2 * per_disk];
  EXPECT_GT(a.g, b.g);
  EXPECT_GT(b.g, d.g);
  EXPECT_GT(a.b, b.b);
  EXPECT_GT(b.b, d.b);
  // A fixed colour force of 6 N halves every t.
  MarkerOptions fixed;
  fixed.color_force = 6;
  EXPECT_EQ(particleMarker(p, &c, fixed).colors[2 * per_disk], forceColor(0.5));
  // No contacts message: every disk at the bottom of the scale.
  EXPECT_EQ(particleMarker(p, nullptr, fixed).colors[2 * per_disk], forceColor(0));
}

TEST(Markers, ColourRampEndsAndClamp) {
  EXPECT_EQ(forceColor(-1), forceColor(0));
  EXPECT_EQ(forceColor(7), forceColor(1));
  EXPECT_EQ(forceColor(NAN), forceColor(0));
  EXPECT_FLOAT_EQ(forceColor(0).r, 0.86f);
  EXPECT_FLOAT_EQ(forceColor(1).g, 0.05f);
  EXPECT_FLOAT_EQ(forceColor(0.5).b, 0.25f);
}

RootState bentRoot() {
  RootState r;
  r.radius = 5e-4;
  r.joint_x = {0.060, 0.060, 0.062};
  r.joint_y = {0.118, 0.110, 0.100};
  return r;
}

TEST(Markers, RootStripIsTwoRadiiWideThroughTheJoints) {
  const auto m = rootMarkers(bentRoot(), MarkerOptions{});
  ASSERT_EQ(m.size(), 3u);
  const Marker& strip = m[0];
  EXPECT_EQ(strip.ns, "root");
  EXPECT_EQ(strip.type, Marker::LINE_STRIP);
  EXPECT_EQ(strip.scale.x, 1e-3);
  ASSERT_EQ(strip.points.size(), 3u);
  EXPECT_EQ(strip.points[2].x, 0.062);
  EXPECT_EQ(strip.points[2].y, 0.100);
  // Round joints and tip: two disks of the root radius; the seed: one at joint 0.
  ASSERT_EQ(m[1].points.size(), 2u * 16 * 3);
  EXPECT_EQ(m[1].points[16 * 3].x, 0.062);
  EXPECT_NEAR(std::hypot(m[1].points[1].x - 0.060, m[1].points[1].y - 0.110), 5e-4, 1e-15);
  ASSERT_EQ(m[2].points.size(), 16u * 3);
  EXPECT_EQ(m[2].points[0].y, 0.118);
  EXPECT_NEAR(std::hypot(m[2].points[1].x - 0.060, m[2].points[1].y - 0.118), 5e-4, 1e-15);

  RootState seedling = bentRoot();
  seedling.joint_x.resize(1);
  seedling.joint_y.resize(1);
  for (const Marker& d : rootMarkers(seedling, MarkerOptions{})) EXPECT_EQ(d.action, Marker::DELETE);
}

TEST(Markers, CapForceArrowFromTheTipAlongTheForce) {
  RootCapForce c;
  c.tip_x = 0.062;
  c.tip_y = 0.100;
  c.force_x = 3;
  c.force_y = 4;
  MarkerOptions o;
  o.arrow_scale = 2e-3;
  Marker a = capForceMarker(c, o);
  EXPECT_EQ(a.type, Marker::ARROW);
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_EQ(a.points[0].x, 0.062);
  EXPECT_EQ(a.points[0].y, 0.100);
  EXPECT_NEAR(a.points[1].x, 0.062 + 0.006, 1e-15);
  EXPECT_NEAR(a.points[1].y, 0.100 + 0.008, 1e-15);
  // 100 N would be 0.2 m: cut to the maximum length.
  c.force_x = 0;
  c.force_y = -100;
  a = capForceMarker(c, o);
  EXPECT_EQ(a.points[1].x, 0.062);
  EXPECT_NEAR(a.points[1].y, 0.100 - o.arrow_max_length, 1e-15);
  c.force_y = 0;
  EXPECT_EQ(capForceMarker(c, o).action, Marker::DELETE);
}

TEST(Markers, BoxFromTheParticlesOrFromTheWidth) {
  MarkerOptions o;
  Marker b = boxMarker(kPair, o);
  ASSERT_EQ(b.points.size(), 6u);
  EXPECT_EQ(b.type, Marker::LINE_LIST);
  EXPECT_DOUBLE_EQ(b.points[1].x, 0.013);  // floor to the particles' right edge
  EXPECT_DOUBLE_EQ(b.points[3].y, 0.021);  // walls up to the top particle
  EXPECT_DOUBLE_EQ(b.points[4].x, 0.013);
  o.box_width = 0.124;
  b = boxMarker(kPair, o);
  EXPECT_EQ(b.points[1].x, 0.124);
  EXPECT_EQ(b.points[4].x, 0.124);
  EXPECT_EQ(b.points[5].x, 0.124);
}

TEST(Markers, ArrayHasStableUniqueIdsInTheConfiguredFrame) {
  LatestMessages m;
  MarkerOptions o;
  o.frame_id = "soil";
  m.particles = boost::make_shared<ParticleStates>(kPair);
  EXPECT_EQ(buildMarkers(m, o).markers.size(), 2u);  // box, particles
  m.contacts = boost::make_shared<ContactForces>(kPairContact);
  m.root = boost::make_shared<RootState>(bentRoot());
  auto cap = boost::make_shared<RootCapForce>();
  cap->force_y = 1;
  m.cap_force = cap;
  const auto all = buildMarkers(m, o);
  ASSERT_EQ(all.markers.size(), 9u);
  std::set<std::pair<std::string, int>> ids;
  for (const Marker& k : all.markers) {
    EXPECT_EQ(k.header.frame_id, "soil");
    EXPECT_EQ(k.pose.orientation.w, 1);
    ids.insert({k.ns, k.id});
  }
  EXPECT_EQ(ids.size(), all.markers.size());
}

TEST(Markers, InconsistentArraysAreRefused) {
  ParticleStates p = kPair;
  p.radius.pop_back();
  EXPECT_THROW(particleMarker(p, nullptr, MarkerOptions{}), ConfigError);
  ContactForces c = kPairContact;
  c.j.clear();
  EXPECT_THROW(chainMarkers(kPair, c, MarkerOptions{}), ConfigError);
  RootState r = bentRoot();
  r.joint_y.pop_back();
  EXPECT_THROW(rootMarkers(r, MarkerOptions{}), ConfigError);
}

}  // namespace
}  // namespace rhizodem
