// soil_sim: the DEM of the soil and the root's mechanics, as a ROS node (or
// nodelet). Loads a prepared sample and a grow/penetrometer scene, plants the
// root and runs it to its stop depth in a worker thread; publishes /clock
// from its step counter, the cap force every root.record_interval steps,
// particle states, contact forces, the root state and diagnostics at their
// decimation. When the stepper reports a growth request (the root planted,
// an element matured) the node's loop sends it to root_growth
// (growth_request → growth_command) and waits for the answer before it
// finishes the step, so the run is the batch run whatever the scheduling.
#pragma once

#include <ros/ros.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "rhizodem/RootCapForce.h"
#include "rhizodem/RootGrowthCommand.h"
#include "rhizodem/core/growth.h"
#include "rhizodem/ros/experiment_params.h"

namespace rhizodem {

struct SoilSimOptions {
  std::string sample;
  ExperimentScene experiment;
  int particles_interval = 0, contacts_interval = 0, root_state_interval = 0;
  int clock_interval = 0, diagnostics_interval = 0;
  double command_timeout = 0, request_retry = 0, progress_period = 0, linger = 0;
  bool wait_for_recorder = true, exit_when_done = true;
};

class SoilSimNode {
 public:
  // Reads and validates every parameter and loads the sample (ParamError
  // on any problem, before anything is advertised), then starts the run.
  SoilSimNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~SoilSimNode();
  SoilSimNode(const SoilSimNode&) = delete;
  SoilSimNode& operator=(const SoilSimNode&) = delete;

  // The run stopped on an error (the process should exit non-zero).
  bool failed() const { return failed_; }

 private:
  // The worker thread: grow, then finish with its status.
  void run();
  // Plants the root and runs it to its stop; false if the node is shutting
  // down first (the run is then "interrupted").
  bool grow(std::string& summary);
  bool plant();
  bool waitForPeers();
  bool stopping() const;
  // Sends the request to root_growth and waits for its command; nullopt if
  // the node shuts down first, SimulationError after ~command_timeout.
  std::optional<GrowthCommand> awaitCommand(const GrowthRequest& r);
  void onCommand(const RootGrowthCommand::ConstPtr& m);
  void onCap(const CapForce& c);
  void publishSnapshot(std::int64_t step, bool everything);
  void progress(const GrowthProgress& p);
  void finish(const std::string& status, const std::string& reason, const std::string& summary);
  // The cap-force records go out from a publisher thread in batches: a
  // publish wakes the subscriber's thread, and at one record every few
  // steps that cost the simulation thread ~5 % when done inline.
  void publishCaps();
  void flushCaps();

  ros::NodeHandle nh_, pnh_;
  SoilSimOptions opt_;
  std::optional<Simulation> sim_;
  double mg_ = 0;
  ros::Publisher clock_, particles_, contacts_, root_state_, cap_, diagnostics_, request_,
      run_end_, scene_;
  ros::Subscriber command_sub_;
  std::int64_t n_cap_ = 0, n_root_ = 0, n_particles_ = 0, n_contacts_ = 0, n_diag_ = 0;
  double last_progress_ = -1e300;
  double wall_seconds_ = 0, cpu_seconds_ = 0;
  std::string stop_reason_;
  double graph_seconds_ = 0;  // publishing and waiting for root_growth, inside the loop

  std::mutex mutex_;
  std::condition_variable answered_;
  std::int64_t awaiting_ = -1;
  std::int64_t answered_step_ = -1;
  std::optional<GrowthCommand> command_;

  std::mutex cap_mutex_;
  std::condition_variable cap_cv_;
  std::vector<RootCapForce::Ptr> cap_queue_;
  std::int64_t caps_sent_ = 0;
  bool cap_stop_ = false;

  std::atomic<bool> stop_{false}, failed_{false};
  std::thread cap_publisher_;
  std::thread worker_;
};

}  // namespace rhizodem
