// Spheroline geometry: closest points, distances, mass and inertia.
#pragma once

#include "rhizodem/core/eigen_abi.h"

namespace rhizodem {

// z-component of a × b, and a turned by +90°.
inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}
inline Eigen::Vector2d perp(const Eigen::Vector2d& a) { return Eigen::Vector2d(-a.y(), a.x()); }

// Parameter t ∈ [0, 1] of the point of segment [a, b] closest to p.
double closestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& p);

// Closest points of segments [a, b] and [c, d]: returns s, t ∈ [0, 1] with
// points a + s (b − a) and c + t (d − c).
void closestSegmentSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Eigen::Vector2d& c, const Eigen::Vector2d& d, double& s,
                           double& t);

// Area-based mass (per unit thickness) and inertia about the centre of a
// spheroline of segment length L and radius R (rectangle 2R × L plus two
// half-disk caps).
double spherolineMass(double length, double radius, double density);
double spherolineInertia(double length, double radius, double density);

}  // namespace rhizodem
