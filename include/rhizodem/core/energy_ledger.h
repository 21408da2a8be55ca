// The soil's energy budget over a run (diagnostics.energy = 1, docs/MODEL.md §4.5), with the root
// as an outside driver: what the root's contacts did on the disks goes in,
// the disks' kinetic, gravitational and contact (spring and cohesive) energy
// holds it, damping and sliding take it out. The residual is what the time
// integration did not account for: zero for exact dynamics, shrinking with δt
// (docs/ACCURACY.md). Energies per unit thickness [J/m]. The root's own
// energy (its joints, bodies and contacts' springs) is not in the budget.
#pragma once

#include "rhizodem/core/eigen_abi.h"
#include <cstdint>
#include <vector>

#include "rhizodem/core/contact_law.h"
#include "rhizodem/core/effects.h"
#include "rhizodem/core/neighbor_list.h"
#include "rhizodem/core/particles.h"

namespace rhizodem {

// The disks' energies and the budget's rates at one instant.
struct EnergySnapshot {
  double kinetic = 0;        // ½mv² + ½Iω²
  double gravity = 0;        // −m g·x
  double normal_spring = 0;  // ½K_n δ² over pairs and walls
  double tangential_spring = 0;  // ½K_t δ_t²
  double cohesive = 0;       // f_c (δ_n − δ_c) while bonded (≤ 0)
  double damping_power = 0;  // normal damping's dissipation rate [W/m]
  double tangential_power = 0;  // Σ f_t·δ̇_t: the tangential forces' power on the disks
  double root_power = 0;     // the root contacts' power on the disks
  double stored() const { return kinetic + gravity + normal_spring + tangential_spring + cohesive; }
};

// Root contact forces on the disks, for the root's power: `ids` lists the
// disks that have one (all disks when null).
struct RootLoad {
  const Eigen::Matrix2Xd* force = nullptr;
  const Eigen::VectorXd* torque = nullptr;
  const std::vector<int>* ids = nullptr;
};

EnergySnapshot energySnapshot(const Particles& p, const NeighborList& nl,
                              const ContactCoefficients& c, EffectSet effects,
                              const Eigen::Vector2d& gravity, const RootLoad& root);

// The running budget: rates integrated by the trapezoid rule over the steps.
class EnergyLedger {
 public:
  void start(const EnergySnapshot& s);
  void add(const EnergySnapshot& s, double dt);
  bool started() const { return steps_ >= 0; }

  double initial() const { return initial_; }
  const EnergySnapshot& now() const { return last_; }
  double damping() const { return damping_; }        // dissipated by normal damping
  double tangential() const { return tangential_; }  // by sliding and tangential damping
  double rootWork() const { return root_work_; }     // done on the disks by the root
  std::int64_t steps() const { return steps_; }
  // (stored now − stored at start) + dissipated − root work.
  double residual() const;

  // The running sums and the last snapshot (a checkpoint).
  struct State {
    EnergySnapshot last;
    double initial = 0, damping = 0, tangential = 0, root_work = 0;
    std::int64_t steps = -1;
  };
  State state() const { return {last_, initial_, damping_, tangential_, root_work_, steps_}; }
  void setState(const State& s) {
    last_ = s.last;
    initial_ = s.initial;
    damping_ = s.damping;
    tangential_ = s.tangential;
    root_work_ = s.root_work;
    steps_ = s.steps;
  }

 private:
  EnergySnapshot last_;
  double initial_ = 0, damping_ = 0, tangential_ = 0, root_work_ = 0;
  std::int64_t steps_ = -1;
};

}  // namespace rhizodem
