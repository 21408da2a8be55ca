// The DEM world and its step: a short fixed sequence of named, timed stages
// (integrate½ → root motion → neighbors → forces → integrate½), Box2D/LAMMPS
// style. The integer step counter is the clock: t = step · δt. The stepper
// never calls out: a step reports what happened (StepEvents) and the driver
// acts on it before the next call (docs/DESIGN.md).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "rhizodem/core/contact_law.h"
#include "rhizodem/core/contact_record.h"
#include "rhizodem/core/diagnostics.h"
#include "rhizodem/core/eigen_abi.h"
#include "rhizodem/core/energy_ledger.h"
#include "rhizodem/core/neighbor_list.h"
#include "rhizodem/core/particles.h"
#include "rhizodem/core/root.h"
#include "rhizodem/core/root_coupling.h"
#include "rhizodem/core/scene.h"
#include "rhizodem/core/time_step.h"
#include "rhizodem/core/world.h"

namespace rhizodem {

struct StageTimes {
  double integrate = 0, neighbors = 0, forces = 0, root = 0;  // accumulated wall-clock [s]
  double energy = 0;  // thread CPU [s] of the energy budget (diagnostics.energy), not in total()
  double total() const { return integrate + neighbors + forces + root; }
};

// What one call of the stepper (step, answerGrowth) reports. The driver acts
// on it before its next call.
struct StepEvents {
  // The root needs its growth rules before the next step (the meristem
  // reached ℓ_g in the last one; or, from plantRoot, the root was just
  // planted), and no step was taken: the driver answers with
  // answerGrowth(rules.decide(*growth)), which matures the element and takes
  // the step. Until then step() returns the same request again.
  std::optional<GrowthRequest> growth;
  bool stepped = false;      // a step was completed: stepCount() is its number
  bool new_element = false;  // an element matured at its start (the root's shape changed)
  bool record_due = false;   // its step is a multiple of root.record_interval: capForce() is a record
};

class Simulation {
 public:
  // Takes the particles with their masses set; validates the scene's time
  // step against the stable bound (ConfigError if too large).
  Simulation(const Scene& scene, Particles particles, double box_width);
  // What a saved soil sample (sample_file.h) holds beyond the particles: the
  // last forces and torques (velocity Verlet kicks with them), every
  // contact's tangential spring, and the step counter.
  struct SavedSoil {
    Eigen::Matrix2Xd f;
    Eigen::VectorXd torque;
    std::vector<PairHistory> pairs, walls;
    std::int64_t step = 0;
  };
  // Builds as above, then continues `saved` bit for bit. ConfigError naming
  // `what` (e.g. the sample file) if it does not fit: arrays of another
  // size, or a history of two particles that are not neighbors.
  Simulation(const Scene& scene, Particles particles, double box_width, SavedSoil saved,
             const std::string& what);

  // One velocity-Verlet step of the own World (world()). When the root's
  // meristem reached ℓ_g in the last step, no step is taken: events.growth
  // is the Mature request, between two whole steps, and answerGrowth takes
  // the step. Throws SimulationError (step, body, quantity) on a non-finite
  // state or an overlap above the configured bound; std::logic_error while
  // planting is not answered.
  StepEvents step() { return step(w_); }
  // The same for `w`, any World of this run's set-up (a copy of world(), one
  // restored from a state of it): the stepper keeps nothing of a World
  // between calls. std::invalid_argument if `w` has another particle count,
  // or a root where the own World has none (or the other way round).
  StepEvents step(World& w);
  // Answers the open growth request of the own World: a Start command
  // finishes planting the root (δt, sub-steps, forces; events.stepped
  // false), a Mature command matures the element and takes the step.
  // ConfigError if the command answers another step or does not fit the root
  // (Root::apply, Root::mature); std::logic_error if no request is open.
  StepEvents answerGrowth(const GrowthCommand& c);
  // Answers the Mature request of `w` (as step(World&)).
  StepEvents answerGrowth(World& w, const GrowthCommand& c);
  // The open growth request of the own World, if any: planting's, or the
  // maturation that the next step() asks for.
  std::optional<GrowthRequest> openGrowthRequest() const;
  // plantRoot was called and its Start request is not answered yet.
  bool plantingOpen() const { return planting_.has_value(); }
  // `steps` steps of a run without a root (std::logic_error if one asks for
  // growth rules); the observer (if any) sees diagnostics every interval.
  void run(std::int64_t steps);
  // `k` steps, the same bits as k calls of step(). Without a root, an energy
  // budget or contact records, each step's second half kick is taken with
  // the next step's first half kick and drift, in one pass over the disks
  // (nothing reads the velocities in between); otherwise it is k calls of
  // step(). std::logic_error if the root asks for its growth rules.
  void steps(std::int64_t k);
  // Renumbers the disks in horizontal strips, bottom to top, each strip by
  // x (a strip is as high as a cell of the neighbor list: 2 R_max + skin +
  // cohesive reach), carrying every spring and the forces over. A disk's
  // pairs are then within about one strip of it in number: the pair pass
  // reads disks close to those it writes (docs/MODEL.md §4.3).
  // std::logic_error with a root.
  void sortIntoStrips();

  Diagnostics diagnostics() const;
  using Observer = std::function<void(const Diagnostics&)>;
  void setObserver(Observer obs) { observer_ = std::move(obs); }

  const Scene& scene() const { return scene_; }
  // The state this stepper advances (world.h): what every accessor below reads.
  const World& world() const { return w_; }
  const Particles& particles() const { return w_.particles; }
  // Changes the disks (and the root, null without one) by hand between two
  // steps, for set-up and tests: a disk placed or kicked, a mass changed, a
  // root body spun. Then what derives from them follows: the neighbor list
  // is rebuilt (it reads the masses), the root's pair list with it, and the
  // forces are recomputed as computeForces() does (no spring changes).
  // std::invalid_argument if the change adds or removes disks
  // (removeParticle does), std::logic_error while planting is not answered.
  void edit(const std::function<void(Particles&, Root*)>& change);
  const NeighborList& neighbors() const { return w_.contacts; }

  std::int64_t stepCount() const { return w_.step; }
  double dt() const { return dt_; }
  double time() const { return static_cast<double>(w_.step) * dt_; }
  double boxWidth() const { return box_width_; }
  const StableStep& stableStep() const { return stable_; }
  const ContactCoefficients& coefficients() const { return coef_; }
  const ForceStats& lastForceStats() const { return w_.last; }
  const StageTimes& stageTimes() const { return times_; }
  const EffectCounters& effectCounters() const { return w_.counters; }
  // The soil's energy budget since the first step of this scene (null unless
  // diagnostics.energy = 1).
  const EnergyLedger* energyLedger() const { return scene_.diagnostics.energy ? &w_.ledger : nullptr; }

  // Gravity vector [m/s²]; (0, −g) from the scene, or (0, 0) without the effect.
  void setGravity(const Eigen::Vector2d& g) { gravity_ = g; }
  const Eigen::Vector2d& gravity() const { return gravity_; }
  // Changes μ between particles and with the walls (the removal protocol
  // pours with μ = 0 everywhere).
  void setFriction(double mu, double mu_wall);
  // Removes particle i (last one takes its index); forces are recomputed.
  void removeParticle(std::size_t i);
  // Recomputes forces from the current state (after set-up); leaves the
  // contact springs (friction histories) unchanged: the pass writes its
  // springs to the trial buffers, and only a step commits them.
  void computeForces();

  // Contact records (contact_report.h): the force pass of every step that is
  // a multiple of `every`, and every pass outside a step (computeForces, as
  // in addRoot), also writes each contact with the parts of its force as
  // that pass had them; 0 (the default) records none. Recording only reads:
  // the run is the same bit for bit.
  void setContactRecordInterval(std::int64_t every) { record_every_ = every; }
  std::int64_t contactRecordInterval() const { return record_every_; }
  // The last recorded pass (step −1 before the first).
  const RecordedContacts& recordedContacts() const { return recorded_; }

  // √(⟨d⟩/g): relaxation time of a dislodged grain.
  double relaxationTime() const;

  // Takes a root run's scene (growScene of this one's): new kind, effects,
  // root, time, neighbor and diagnostics options; the soil state, forces and
  // contact histories are kept. The step counter restarts at 0 (the run's
  // own clock; the sample's step count stays in its file header).
  void adoptRunScene(const Scene& run_scene);

  // Plants the scene's root (a penetrometer bar if `rigid`) with its seed
  // resting on the sample's surface at root.seed_x of the box width (or at
  // `seed` if given); depths are measured from the bottom of the seed.
  // Returns the Start request; its answer (answerGrowth) re-chooses δt for
  // the root contacts and the joint sub-steps for the joint springs
  // (ConfigError if a user-given δt or sub-step count is above its bound).
  // addRoot (growth.h) plants and answers with the scene's GrowthRules.
  GrowthRequest plantRoot(bool rigid, std::optional<Eigen::Vector2d> seed = std::nullopt);
  // Throws the ConfigError that plantRoot and the answer of the scene's own
  // GrowthRules would, and changes nothing (a node checks its root before it
  // advertises).
  void checkRoot(bool rigid, std::optional<Eigen::Vector2d> seed = std::nullopt) const;
  bool hasRoot() const { return w_.root.has_value(); }
  const Root& root() const { return *w_.root; }
  const CapForce& capForce() const { return w_.cap; }
  const RootForceStats& lastRootStats() const { return w_.root_stats; }
  const RootCoupling& rootCoupling() const { return w_.root_contacts; }
  // Joint sub-steps per step, and the bound δt/rootSubsteps() was chosen
  // against (the joint springs).
  int rootSubsteps() const { return substeps_; }
  double jointStepBound() const { return joint_.bound; }
  const StableStep& jointStep() const { return joint_; }
  // δt and the sub-step levels of the root run (root contacts, joints), with
  // the bound and body behind each.
  const StepPolicy& stepPolicy() const { return policy_; }
  double surfaceAtPlanting() const { return surface_; }

  // A checkpoint: the World's saved form (WorldState: what a step reads
  // that earlier steps wrote) and the stage timers. What the scene, the
  // sample and addRoot give (masses, radii, coefficients, δt, sub-steps, the
  // surface) is not in it: a restart builds the Simulation as the run did,
  // then calls restoreState.
  struct State : WorldState {
    StageTimes times;
  };
  // Throws std::logic_error while planting is not answered. A state taken
  // while a maturation is due holds it: the restored run asks again.
  State state() const;
  // Continues from `s`, a state of this same run (same scene, sample and
  // root); see World::restore for what is refused.
  void restoreState(State s, const std::string& what);

 private:
  // Every stage below advances or reads the World it is given. A whole step:
  // its two parts (motion; neighbors, forces and the second half kick), then
  // its bookkeeping.
  StepEvents wholeStep(World& w, bool matured);
  void moveStage(World& w);
  void settleStage(World& w);
  StepEvents endStep(World& w);
  // std::invalid_argument unless `w` is a World of this run's set-up.
  void checkFits(const World& w, const char* who) const;
  void finishPlanting(const GrowthCommand& c);
  // The disks become `next`, disk k of the old numbering disk renumber[k]
  // (−1: gone), with the springs of every pair and wall contact that stays.
  void carrySpringsOver(Particles next, const std::vector<int>& renumber);
  Root seededRoot(bool rigid, std::optional<Eigen::Vector2d> seed, double& surface) const;
  StepPolicy rootStepPolicy(const Root& root) const;
  GrowthRequest growthRequest(const World& w, const Root& root, GrowthRequest::Kind kind) const;
  double timeOf(const World& w) const { return static_cast<double>(w.step) * dt_; }
  // Returns a bound on how far a disk drifted [m] (kickDrift).
  double integrateFirstHalf(World& w);
  void integrateSecondHalf(World& w);
  // The last step's second half kick, then the next step's first half kick
  // and drift: the operations of integrateSecondHalf and integrateFirstHalf,
  // in one pass. Returns a bound on how far a disk drifted [m].
  double integrateBetweenSteps(World& w);
  // time.root_respa: the step with the root's contacts and joints sub-stepped
  // (simulation_respa.cpp), in the same two parts.
  void moveRespa(World& w);
  void settleRespa(World& w);
  void rootFastForces(World& w);
  void recordRootContacts(const World& w);  // before the root's force pass, when recording_
  void kickFast(World& w, double h);
  void driftListed(World& w, double h);
  // The step's neighbor check, told how far a disk moved since the last one
  // (travel_; the check is skipped when it could find nothing,
  // neighbor.skip_checks), or a whole check (computeForces).
  bool updateNeighbors(World& w, bool whole = false);
  void forceStage(World& w);
  // Makes the last force pass's trial spring histories (soil and root) the
  // committed ones: a step does, computeForces() does not.
  void commitHistories(World& w);
  void soilForces(World& w);
  void rootMotionStage(World& w);
  void updateCapForce(World& w);
  void checkStability(const World& w) const;
  void checkRootStability(const World& w) const;
  void checkJoints(const World& w) const;
  [[noreturn]] void failNonFinite(const World& w) const;
  EnergySnapshot energyNow(const World& w) const;

  Scene scene_;
  World w_;  // the own World: what step() advances and the accessors read
  double box_width_;
  ContactCoefficients coef_;
  ForceKernel kernel_ = nullptr;
  StableStep stable_;
  double dt_ = 0;
  double r_min_ = 0;
  Eigen::Vector2d gravity_ = Eigen::Vector2d::Zero();
  StageTimes times_;
  Observer observer_;

  std::optional<GrowthRequest> planting_;  // plantRoot's Start request, until answered
  int substeps_ = 0;
  StableStep joint_;
  StepPolicy policy_;
  // Scratch of one step, nothing kept between calls: the particles listed for
  // the root's sub-steps at the step's start, their x, y, θ there and their
  // velocities in the slow force pass.
  std::vector<int> fast_ids_;
  double travel_ = 0.0;  // how far a disk moved in this step's first part [m]
  std::vector<double> fast_save_;
  double surface_ = 0;
  Eigen::Matrix2Xd f_before_root_;  // diagnostics.energy, plain step: the soil's share
  Eigen::VectorXd t_before_root_;
  std::int64_t record_every_ = 0;
  bool recording_ = false;  // this pass records its contacts
  RecordedContacts recorded_;
};

}  // namespace rhizodem
