// Hot particle state in dense arrays (positions, velocities, forces contiguous),
// cold per-particle properties beside them. Index i is the particle's id.
#pragma once

#include <cstddef>
#include <vector>

#include "rhizodem/core/eigen_abi.h"

namespace rhizodem {

struct Particles {
  Eigen::Matrix2Xd x;   // centre [m]
  Eigen::Matrix2Xd v;   // velocity [m/s]
  Eigen::Matrix2Xd f;   // force accumulator [N]
  Eigen::VectorXd theta;   // rotation [rad]
  Eigen::VectorXd omega;   // spin [rad/s]
  Eigen::VectorXd torque;  // [N·m]
  Eigen::VectorXd radius;  // [m]
  Eigen::VectorXd mass;    // per unit thickness [kg]
  Eigen::VectorXd inv_mass;
  Eigen::VectorXd inv_inertia;  // 1 / (m R²/2)

  std::size_t size() const { return static_cast<std::size_t>(radius.size()); }

  // Resizes every array; new entries are zero.
  void resize(std::size_t n);
  // Sets radius and density-derived mass/inertia of particle i (disk, I = m R²/2).
  void setDisk(std::size_t i, double r, double density);
  // Removes particle i; the last particle takes index i.
  void removeSwapLast(std::size_t i);
  // The same disks renumbered: disk k of the result is disk order[k] here
  // (order: a permutation of 0 … n − 1).
  Particles permuted(const std::vector<int>& order) const;

  double meanMass() const;
  double meanDiameter() const;
  double minRadius() const;
  double maxRadius() const;
  double minMass() const;
};

}  // namespace rhizodem
