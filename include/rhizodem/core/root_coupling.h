// Forces between the root and everything else: soil particles (through a
// Verlet list of particle–body pairs with their friction histories, using the
// particles' reduced radius R'_p = R_p − d_gap/2), the box walls, the root
// itself (non-adjacent elements, an optional effect) and gravity (optional).
// The kernels are chosen once for the scene's effect set, like the soil's:
// an effect that is off (damping, friction, self-contact, root gravity) is
// not in the compiled kernel at all.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rhizodem/core/body_id.h"
#include "rhizodem/core/contact_law.h"
#include "rhizodem/core/contact_record.h"
#include "rhizodem/core/effects.h"
#include "rhizodem/core/eigen_abi.h"
#include "rhizodem/core/neighbor_list.h"
#include "rhizodem/core/particles.h"
#include "rhizodem/core/root.h"

namespace rhizodem {

struct RootForceStats {
  Eigen::Vector2d cap_force = Eigen::Vector2d::Zero();  // soil force on the meristem [N]
  int cap_contacts = 0;
  std::int64_t particle_contacts = 0;  // touching particle–body pairs
  std::int64_t self_contacts = 0;
  std::int64_t wall_contacts = 0;
  double min_gap = 0;                  // most negative gap seen [m]
  int worst_body = -1;  // the root body of the most negative gap
  BodyId worst_other;   // what it overlaps: a particle, a wall or another root body
};

class RootCoupling {
 public:
  // gap_shrink: d_gap / 2, subtracted from every particle radius for root contacts.
  void configure(const ContactCoefficients& c, EffectSet effects, double gap_shrink,
                 double mu_cap, double mu_mature, double skin, Eigen::Vector2d gravity);

  // Rebuilds the pair list when the soil list was rebuilt, a body appeared,
  // or a root point moved more than skin/2 since the last build.
  void update(const Root& root, const Particles& p, const NeighborList& soil, bool soil_rebuilt);
  // The pairs within reach, looked up in the soil list's cell grid near each
  // body (std::logic_error if that grid does not hold p's particles).
  void build(const Root& root, const Particles& p, const NeighborList& soil);

  // Zeroes the root's slow forces, then adds gravity, particle, wall and
  // self contacts; particle forces/torques are accumulated into `p`.
  RootForceStats forces(Root& root, Particles& p) { return forces(root, p, p.f, p.torque); }
  // The same with the particles' share accumulated into f and torque
  // (indexed as the particles) instead: the sub-stepped root contacts.
  RootForceStats forces(Root& root, const Particles& p, Eigen::Matrix2Xd& f,
                        Eigen::VectorXd& torque);

  // The root's contacts (particles, walls, itself) with the parts of their
  // forces, appended to `out`, changing nothing (src/core/contact_force.h:
  // reportLaw): with `pass`, called just before forces() with the same state,
  // they are that pass's; without, they are read off the state after one
  // (elastic forces and tangential springs, no dashpots).
  void report(const Root& root, const Particles& p, bool pass,
              std::vector<ContactRecord>& out) const;

  // forces() reads the committed friction histories and writes the advanced
  // ones to a trial buffer; this makes them the committed ones (a swap). The
  // trial buffer equals the committed one after build and setState, so a
  // commit without a pass in between changes nothing.
  void commitHistories() { hist_.swap(hist_trial_); }
  // The particles on the pair list (sorted, each once): all that can touch
  // the root before the list is rebuilt.
  const std::vector<int>& particles() const { return listed_; }
  // δt of the tangential springs' increments (the sub-step when the root
  // contacts are sub-stepped).
  void setStep(double dt) { coef_.dt = dt; }

  // The pair list with its friction histories, the listed particles and the
  // root points at the last build (a checkpoint; the committed histories
  // only); the coefficients and kernels come from configure().
  struct State {
    std::vector<int> body, part, listed;
    std::vector<double> hist;
    std::vector<Eigen::Vector2d> ref_a, ref_b;
  };
  State state() const { return {body_, part_, listed_, hist_, ref_a_, ref_b_}; }
  // ConfigError (naming `what`) if it names bodies or particles beyond
  // `bodies`, `particles` or its arrays differ in length.
  void setState(State s, std::size_t bodies, std::size_t particles, const std::string& what);

 private:
  template <bool Damp, bool Fric>
  void particleContacts(Root& root, const Particles& p, Eigen::Matrix2Xd& f,
                        Eigen::VectorXd& torque, RootForceStats& s);
  template <bool Damp, bool Self>
  void wallAndSelfContacts(Root& root, RootForceStats& s);
  template <bool Gravity>
  void startForces(Root& root) const;

  using Kernel = void (RootCoupling::*)(Root&, const Particles&, Eigen::Matrix2Xd&,
                                        Eigen::VectorXd&, RootForceStats&);
  Kernel particle_kernel_ = nullptr;
  void (RootCoupling::*wall_kernel_)(Root&, RootForceStats&) = nullptr;
  void (RootCoupling::*start_kernel_)(Root&) const = nullptr;

  ContactCoefficients coef_;
  double shrink_ = 0, mu_cap_ = 0, mu_mature_ = 0, skin_ = 0;
  Eigen::Vector2d gravity_ = Eigen::Vector2d::Zero();
  bool self_contact_ = false;
  bool damping_ = false, friction_ = false;  // the effects, for report()
  std::vector<int> body_, part_, listed_;
  std::vector<double> hist_, hist_trial_;
  std::vector<Eigen::Vector2d> ref_a_, ref_b_;
  std::vector<std::uint64_t> found_;  // scratch of build(): (particle, body) keys
  std::vector<Eigen::Vector2d> body_start_, body_end_;  // scratch of a force pass
};

}  // namespace rhizodem
