#include "rhizodem/core/geometry.h"

#include <algorithm>
#include <cmath>

namespace rhizodem {

double closestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 <= 0.0) return 0.0;
  return std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
}

void closestSegmentSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Eigen::Vector2d& c, const Eigen::Vector2d& d, double& s,
                           double& t) {
  // Minimum of |a + s u − c − t v|² over the unit square: the interior
  // stationary point if it is inside, else the best of the four edges.
  const Eigen::Vector2d u = b - a, v = d - c, w = a - c;
  const double uu = u.squaredNorm(), vv = v.squaredNorm(), uv = u.dot(v);
  const double den = uu * vv - uv * uv;
  double best = INFINITY;
  const auto consider = [&](double ss, double tt) {
    const double dist = (w + ss * u - tt * v).squaredNorm();
    if (dist < best) {
      best = dist;
      s = ss;
      t = tt;
    }
  };
  if (den > 1e-30 * uu * vv) {
    const double ss = (uv * v.dot(w) - vv * u.dot(w)) / den;
    const double tt = (uu * v.dot(w) - uv * u.dot(w)) / den;
    if (ss >= 0 && ss <= 1 && tt >= 0 && tt <= 1) {
      consider(ss, tt);
      return;
    }
  }
  consider(0.0, closestOnSegment(c, d, a));
  consider(1.0, closestOnSegment(c, d, b));
  consider(closestOnSegment(a, b, c), 0.0);
  consider(closestOnSegment(a, b, d), 1.0);
}

double spherolineMass(double length, double radius, double density) {
  return density * (2.0 * radius * length + M_PI * radius * radius);
}

double spherolineInertia(double length, double radius, double density) {
  const double m_rect = density * 2.0 * radius * length;
  const double i_rect = m_rect * (length * length + 4.0 * radius * radius) / 12.0;
  // Two half disks; each centroid at 4R/(3π) beyond its segment end.
  const double m_half = density * M_PI * radius * radius / 2.0;
  const double g = 4.0 * radius / (3.0 * M_PI);
  const double off = length / 2.0 + g;
  const double i_half = m_half * (radius * radius / 2.0 - g * g + off * off);
  return i_rect + 2.0 * i_half;
}

}  // namespace rhizodem
