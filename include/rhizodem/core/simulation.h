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
  // The step is paused where the root needs its growth rules (the meristem
  // reached ℓ_g in it; or, from plantRoot, the root was just planted): the
  // driver answers with answerGrowth(rules.decide(*growth)), which finishes
  // the step; step() is refused until then.
  std::optional<GrowthRequest> growth;
  bool stepped = false;      // a step was completed: stepCount() is its number
  bool new_element = false;  // an element matured in it (the root's shape changed)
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

  // One velocity-Verlet step, or (with a root) its first part up to the
  // point where the meristem reached ℓ_g: then events.growth is the request
  // and answerGrowth finishes the step. Throws SimulationError (step, body,
  // quantity) on a non-finite state or an overlap above the configured bound;
  // std::logic_error while a growth request is open.
  StepEvents step();
  // Answers the open growth request: a Start command finishes planting the
  // root (δt, sub-steps, forces; events.stepped false), a Mature command the
  // paused step. ConfigError if the command answers another step or does not
  // fit the root (Root::apply, Root::mature); std::logic_error if no request
  // is open.
  StepEvents answerGrowth(const GrowthCommand& c);
  // The open growth request, if any.
  const std::optional<GrowthRequest>& openGrowthRequest() const { return awaiting_; }
  // `steps` steps of a run without a root (std::logic_error if one asks for
  // growth rules); the observer (if any) sees diagnostics every interval.
  void run(std::int64_t steps);

  Diagnostics diagnostics() const;
  using Observer = std::function<void(const Diagnostics&)>;
  void setObserver(Observer obs) { observer_ = std::move(obs); }

  const Scene& scene() const { return scene_; }
  // The state this stepper advances (world.h): what every accessor below reads.
  const World& world() const { return w_; }
  const Particles& particles() const { return w_.particles; }
  // Mutable access for set-up and tests; call `stateChanged()` after
  // changing positions by hand.
  Particles& mutableParticles() { return w_.particles; }
  void stateChanged();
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
  Root& mutableRoot() { return *w_.root; }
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
  // Throws std::logic_error while a step is paused for a growth request.
  State state() const;
  // Continues from `s`, a state of this same run (same scene, sample and
  // root); see World::restore for what is refused.
  void restoreState(State s, const std::string& what);

 private:
  // The two parts of a step, either side of the one point where the root may
  // need its growth rules (after the meristem's elongation, before the forces
  // that see the new element), then its bookkeeping.
  void moveStage();
  void settleStage();
  StepEvents endStep();
  StepEvents awaitGrowth(GrowthRequest::Kind kind);
  void finishPlanting(const GrowthCommand& c);
  Root seededRoot(bool rigid, std::optional<Eigen::Vector2d> seed, double& surface) const;
  StepPolicy rootStepPolicy(const Root& root) const;
  GrowthRequest growthRequest(const Root& root, GrowthRequest::Kind kind) const;
  void integrateFirstHalf();
  void integrateSecondHalf();
  // time.root_respa: the step with the root's contacts and joints sub-stepped
  // (simulation_respa.cpp), in the same two parts.
  void moveRespa();
  void settleRespa();
  void rootFastForces();
  void recordRootContacts();  // before the root's force pass, when recording_
  void kickFast(double h);
  void driftListed(double h);
  bool updateNeighbors();
  void forceStage();
  // Makes the last force pass's trial spring histories (soil and root) the
  // committed ones: a step does, computeForces() does not.
  void commitHistories();
  void soilForces();
  void rootMotionStage();
  void updateCapForce();
  void checkStability() const;
  void checkRootStability() const;
  void checkJoints() const;
  [[noreturn]] void failNonFinite() const;
  EnergySnapshot energyNow() const;

  Scene scene_;
  World w_;  // the state this stepper advances
  double box_width_;
  ContactCoefficients coef_;
  ForceKernel kernel_ = nullptr;
  StableStep stable_;
  double dt_ = 0;
  double r_min_ = 0;
  Eigen::Vector2d gravity_ = Eigen::Vector2d::Zero();
  StageTimes times_;
  Observer observer_;

  std::optional<GrowthRequest> awaiting_;  // the open growth request
  int substeps_ = 0;
  StableStep joint_;
  StepPolicy policy_;
  std::vector<int> fast_ids_;       // the listed particles at the step's start
  std::vector<double> fast_save_;   // their x, y, θ there
  double surface_ = 0;
  Eigen::Matrix2Xd f_before_root_;  // diagnostics.energy, plain step: the soil's share
  Eigen::VectorXd t_before_root_;
  std::int64_t record_every_ = 0;
  bool recording_ = false;  // this pass records its contacts
  RecordedContacts recorded_;
};

}  // namespace rhizodem
