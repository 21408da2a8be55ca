// The root (docs/MODEL.md §6): body 0 is the immobile seed (a disk of radius R_r),
// bodies 1…n are spheroline elements, body n is the meristem (cap) that
// elongates at its free end. Joint k joins the end of body k−1 to the start
// of body k with an elongational spring K_e and a torsional spring
// M = K (α_{k−1} − α_k − α⁰_k); K = K_b on the meristem joint, K'_b on older
// ones. A penetrometer is the same root with one rigid, immobile bar.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rhizodem/core/eigen_abi.h"
#include "rhizodem/core/geometry.h"
#include "rhizodem/core/growth_rules.h"
#include "rhizodem/core/scene.h"

namespace rhizodem {

struct RootBody {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();  // centre [m]
  double alpha = 0;   // axis direction, from start A to end B [rad]
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  double w = 0;
  Eigen::Vector2d f_slow = Eigen::Vector2d::Zero();  // contacts, gravity [N]
  double t_slow = 0;
  Eigen::Vector2d f_joint = Eigen::Vector2d::Zero();  // joint springs [N]
  double t_joint = 0;
  double length = 0;
  double mass = 0, inertia = 0, inv_mass = 0, inv_inertia = 0;

  // Defined here, so that the joints' and contacts' loops inline them.
  Eigen::Vector2d axis() const { return Eigen::Vector2d(std::cos(alpha), std::sin(alpha)); }
  Eigen::Vector2d start() const { return c - 0.5 * length * axis(); }  // A
  Eigen::Vector2d end() const { return c + 0.5 * length * axis(); }    // B
  // Both end points with one axis: the same values as start() and end().
  void ends(Eigen::Vector2d& a, Eigen::Vector2d& b) const {
    const Eigen::Vector2d e = axis();
    a = c - 0.5 * length * e;
    b = c + 0.5 * length * e;
  }
  // Velocity of the body's material point at p (rigid motion only): v + w × (p − c).
  Eigen::Vector2d pointVelocity(const Eigen::Vector2d& p) const {
    return v + w * perp(p - c);
  }
};

// Per-step measurement of the cap (docs/MODEL.md §8.1).
struct CapForce {
  std::int64_t step = 0;
  double time = 0;
  double axial = 0;               // soil force on the meristem along −axis [N] (> 0 resists growth)
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  // total soil force on the meristem [N]
  int contacts = 0;               // particles touching the meristem
  Eigen::Vector2d tip = Eigen::Vector2d::Zero();    // free end of the meristem [m]
  double depth = 0;               // surface height − tip height [m]
  int elements = 0;
};

struct StableStep;

class Root {
 public:
  // `rigid`: a penetrometer bar (never bends, never splits, never moves but grows).
  Root(const RootOptions& o, bool rigid, const Eigen::Vector2d& seed, double kn, double u_g);

  std::vector<RootBody> bodies;   // [0] = seed
  std::vector<double> rest;       // α⁰ of joint k (index k, rest[0] unused)
  const RootOptions& options() const { return opt_; }
  bool rigid() const { return rigid_; }
  double radius() const { return radius_; }
  double growthRate() const { return u_g_; }
  int elements() const { return static_cast<int>(bodies.size()) - 1; }
  const RootBody& meristem() const { return bodies.back(); }
  std::size_t meristemIndex() const { return bodies.size() - 1; }
  Eigen::Vector2d tip() const { return bodies.back().end(); }

  // Joint stiffness of joint k (K_b for the meristem joint, K'_b otherwise,
  // as the growth rules last said).
  double torsionalStiffness(std::size_t k) const { return stiffness_[k]; }
  double elongationalStiffness() const { return ke_; }

  // What the growth rules need to decide: the body angles at `step`.
  GrowthRequest request(GrowthRequest::Kind kind, std::int64_t step) const;
  // Applies a Start command (growth rate, the one joint's stiffness).
  // ConfigError if it does not fit this root or asks for a joint stiffer
  // than the one δt was chosen for (root.kb, root.kb · root.kb_ratio).
  void apply(const GrowthCommand& c);
  // Elongates the meristem by u_g·dt. Returns maturationDue(): once the
  // meristem reached ℓ_g it grows on past it (the rest of its step and its
  // sub-steps) until `mature` splits it, at the start of the next step
  // (docs/MODEL.md §7.3).
  bool elongate(double dt);
  // The meristem reached ℓ_g: the next step starts by asking the growth
  // rules, and `mature` splits it. Never for a penetrometer bar.
  bool maturationDue() const;
  // A Mature command (maturationDue() must hold; std::logic_error if not):
  // the meristem becomes a mature element of length ℓ_g, the length it grew
  // past ℓ_g starts the new meristem; remodeled rest angles, stiffnesses.
  void mature(const GrowthCommand& c);
  // elongate + mature with this root's own GrowthRules (tests, tools).
  bool grow(double dt);
  // Joint forces/torques into f_joint/t_joint (zeroes them first).
  void jointForces();
  // RESPA inner loop: `n` velocity-Verlet sub-steps of the joint springs over dt.
  void integrateJoints(double dt, int n);
  // Half kick with the slow forces.
  void kickSlow(double half_dt);

  // Joint points (A₁ = seed, A₂, …, tip): the root's shape.
  std::vector<Eigen::Vector2d> shape() const;

  // Largest joint frequency (elongational + torsional modes of the lightest
  // body) and the bound of velocity Verlet for it; jointStep also names the
  // mode that sets it (infinite bound for a rigid bar).
  double jointOmega() const;
  double jointStepBound() const;
  StableStep jointStep() const;
  // Lightest mass / inertia a root body can have during the run.
  double minMass() const;

  // The root's dynamic state (a checkpoint): bodies, rest angles, joint
  // stiffnesses and growth rate (a meristem longer than ℓ_g is one due to
  // mature). The options, rigidity, radius and K_e come from the scene and
  // are not in it.
  struct State {
    std::vector<RootBody> bodies;
    std::vector<double> rest, stiffness;
    double growth_rate = 0;
  };
  State state() const { return {bodies, rest, stiffness_, u_g_}; }
  // ConfigError (naming `what`) if the state is not one of a root (a seed
  // and at least one element, one rest angle and stiffness per joint).
  void setState(State s, const std::string& what);

 private:
  // The dashpot coefficients 2ζ√(K/m⁻¹) of each joint's elongational and
  // torsional springs (docs/MODEL.md §6.2). They change only with the masses
  // and stiffnesses, so integrateJoints takes them once for its sub-steps.
  struct JointDashpot {
    double elongational = 0, torsional = 0;
  };
  void jointDashpots(std::vector<JointDashpot>& out) const;
  void jointForces(const std::vector<JointDashpot>& dashpots,
                   const std::vector<Eigen::Vector2d>& axes);
  // Every body's axis (cos α, sin α) into axes.
  void exactAxes(std::vector<Eigen::Vector2d>& axes) const;
  void setMassFromLength(RootBody& b, double length) const;
  // ConfigError unless `c` fits a root of `joints` joints (see apply).
  void check(const GrowthCommand& c, std::size_t joints) const;
  void adopt(const GrowthCommand& c);

  RootOptions opt_;
  bool rigid_;
  double radius_;
  double u_g_;
  double ke_;
  std::vector<double> stiffness_;  // K of joint k (index 0 unused)
  std::vector<JointDashpot> dashpots_;  // scratch of integrateJoints
  std::vector<Eigen::Vector2d> axes_;   // ... and the bodies' axes in its sub-steps
};

}  // namespace rhizodem
