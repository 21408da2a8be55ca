#include "rhizodem/ros/soil_sim_node.h"

#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>

#include <boost/make_shared.hpp>
#include <chrono>
#include <cmath>
#include <sstream>

#include "rhizodem/ContactForces.h"
#include "rhizodem/ParticleStates.h"
#include "rhizodem/RootCapForce.h"
#include "rhizodem/RootGrowthRequest.h"
#include "rhizodem/RootState.h"
#include "rhizodem/RunEnd.h"
#include "rhizodem/SoilDiagnostics.h"
#include "rhizodem/core/contact_report.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/io/cpu_time.h"
#include "rhizodem/io/sample_file.h"
#include "rhizodem/io/version.h"
#include "rhizodem/ros/msg_conversion.h"

namespace rhizodem {
namespace {

double wallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// An interval in steps that must be a multiple of the cap-force interval
// (everything is published from the cap-force record).
int interval(ParamReader& r, const std::string& key, int def, int record) {
  const int rounded = (def + record - 1) / record * record;
  const int v = r.integer(key, rounded, 1, 1000000000);
  if (v % record != 0)
    throw ParamError("parameter " + key + " = " + std::to_string(v) +
                     ": must be a multiple of the scene's root.record_interval = " +
                     std::to_string(record) + " steps");
  return v;
}

SoilSimOptions readOptions(ParamReader& r) {
  SoilSimOptions o;
  o.sample = r.existingFile("sample");
  o.experiment = readExperimentScene(r);
  const int rec = o.experiment.scene.root.record_interval;
  o.particles_interval = interval(r, "particles_interval", 20000, rec);
  o.contacts_interval = interval(r, "contacts_interval", o.particles_interval, rec);
  o.diagnostics_interval = interval(r, "diagnostics_interval", o.particles_interval, rec);
  o.root_state_interval = interval(r, "root_state_interval", 1000, rec);
  o.clock_interval = interval(r, "clock_interval", 1000, rec);
  o.command_timeout = r.number("command_timeout", 60.0, 0.1, 86400.0, "s (wall clock)");
  o.request_retry = r.number("request_retry", 1.0, 0.01, 3600.0, "s (wall clock)");
  o.progress_period = r.number("progress_period", 10.0, 0.1, 1e6, "s (wall clock)");
  o.linger = r.number("linger", 30.0, 0.0, 86400.0, "s (wall clock)");
  o.wait_for_recorder = r.flag("wait_for_recorder", true);
  o.exit_when_done = r.flag("exit_when_done", true);
  r.rejectUnknown();
  return o;
}

template <class M>
void put(ros::Publisher& pub, M&& msg, std::int64_t& count) {
  pub.publish(boost::make_shared<std::decay_t<M>>(std::forward<M>(msg)));
  ++count;
}

}  // namespace

SoilSimNode::SoilSimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  ParamReader params(pnh_);
  opt_ = readOptions(params);
  const Scene& run_scene = opt_.experiment.scene;
  try {
    sim_.emplace(loadSample(opt_.sample));
  } catch (const ConfigError& e) {
    throw ParamError("parameter " + pnh_.resolveName("sample") + " = '" + opt_.sample + "': " + e.what());
  }
  try {
    sim_->adoptRunScene(run_scene);
    sim_->checkRoot(run_scene.kind == SceneKind::Penetrometer);  // a bad root fails before advertising
  } catch (const ConfigError& e) {
    throw ParamError("parameter " + pnh_.resolveName("scene") + " = '" + opt_.experiment.path +
                     "' with sample '" + opt_.sample + "': " + e.what());
  }
  mg_ = sim_->particles().meanMass() * sim_->scene().gravity;

  const std::uint32_t big = 1000000;  // no drops: the recorder must get every message
  clock_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 100);
  cap_ = nh_.advertise<RootCapForce>("cap_force", big);
  root_state_ = nh_.advertise<RootState>("root_state", big);
  particles_ = nh_.advertise<ParticleStates>("particles", 10000);
  contacts_ = nh_.advertise<ContactForces>("contacts", 10000);
  diagnostics_ = nh_.advertise<SoilDiagnostics>("diagnostics", 10000);
  request_ = nh_.advertise<RootGrowthRequest>("growth_request", 100);
  run_end_ = nh_.advertise<RunEnd>("run_end", 1, true);
  scene_ = nh_.advertise<std_msgs::String>("run_scene", 1, true);
  command_sub_ = nh_.subscribe("growth_command", 100, &SoilSimNode::onCommand, this);
  cap_publisher_ = std::thread([this] { publishCaps(); });
  worker_ = std::thread([this] { run(); });
}

SoilSimNode::~SoilSimNode() {
  stop_ = true;
  answered_.notify_all();
  if (worker_.joinable()) worker_.join();
  {
    std::lock_guard<std::mutex> lock(cap_mutex_);
    cap_stop_ = true;
  }
  cap_cv_.notify_all();
  if (cap_publisher_.joinable()) cap_publisher_.join();
}

void SoilSimNode::publishCaps() {
  std::vector<RootCapForce::Ptr> batch;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(cap_mutex_);
      cap_cv_.wait_for(lock, std::chrono::milliseconds(5), [this] { return cap_stop_; });
      batch.swap(cap_queue_);
      if (batch.empty() && cap_stop_) return;
    }
    for (const RootCapForce::Ptr& m : batch) cap_.publish(m);
    {
      std::lock_guard<std::mutex> lock(cap_mutex_);
      caps_sent_ += static_cast<std::int64_t>(batch.size());
    }
    cap_cv_.notify_all();
    batch.clear();
  }
}

void SoilSimNode::flushCaps() {
  std::unique_lock<std::mutex> lock(cap_mutex_);
  cap_cv_.wait_for(lock, std::chrono::seconds(30), [this] { return caps_sent_ >= n_cap_ || cap_stop_; });
}

bool SoilSimNode::waitForPeers() {
  double last_log = -1e300;
  for (;;) {
    if (stop_ || !ros::ok()) return false;
    std::string missing;
    if (request_.getNumSubscribers() == 0 || command_sub_.getNumPublishers() == 0)
      missing = "root_growth (" + request_.getTopic() + " / " + command_sub_.getTopic() + ")";
    if (opt_.wait_for_recorder &&
        (run_end_.getNumSubscribers() == 0 || cap_.getNumSubscribers() == 0 ||
         root_state_.getNumSubscribers() == 0 || particles_.getNumSubscribers() == 0 ||
         contacts_.getNumSubscribers() == 0 || diagnostics_.getNumSubscribers() == 0))
      missing += std::string(missing.empty() ? "" : " and ") + "the recorder (~wait_for_recorder)";
    if (missing.empty()) return true;
    if (wallNow() - last_log > 5.0) {
      ROS_INFO("soil_sim: waiting for %s", missing.c_str());
      last_log = wallNow();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::optional<GrowthCommand> SoilSimNode::awaitCommand(const GrowthRequest& r) {
  const double t0 = wallNow();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    awaiting_ = r.step;
    command_.reset();
  }
  // A subscriber count above zero does not prove that root_growth's own link
  // is up (the recorder subscribes too), so the request is sent again every
  // ~request_retry until answered; root_growth answers a repeat from its cache.
  const auto request = boost::make_shared<RootGrowthRequest>(toMsg(r, simTime(r.step, sim_->dt())));
  request_.publish(request);
  std::unique_lock<std::mutex> lock(mutex_);
  const double deadline = wallNow() + opt_.command_timeout;
  double next_retry = wallNow() + opt_.request_retry;
  while (!command_) {
    if (stopping()) return std::nullopt;
    if (wallNow() > next_retry) {
      ROS_WARN("soil_sim: no growth command yet for step %ld; sending the request again",
               static_cast<long>(r.step));
      request_.publish(request);
      next_retry = wallNow() + opt_.request_retry;
    }
    if (wallNow() > deadline) {
      std::ostringstream os;
      os << "no growth command from root_growth on " << command_sub_.getTopic() << " for step "
         << r.step << " within ~command_timeout = " << opt_.command_timeout
         << " s (is root_growth running?)";
      throw SimulationError(os.str());
    }
    answered_.wait_for(lock, std::chrono::milliseconds(100));
  }
  GrowthCommand c = *command_;
  answered_step_ = r.step;
  awaiting_ = -1;
  graph_seconds_ += wallNow() - t0;
  return c;
}

bool SoilSimNode::stopping() const { return stop_ || !ros::ok(); }

void SoilSimNode::onCommand(const RootGrowthCommand::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (m->step == answered_step_) return;  // the answer to a repeated request
  if (m->step != awaiting_) {
    ROS_WARN("soil_sim: ignoring a growth command for step %ld (waiting for %ld)",
             static_cast<long>(m->step), static_cast<long>(awaiting_));
    return;
  }
  command_ = fromMsg(*m);
  answered_.notify_all();
}

void SoilSimNode::publishSnapshot(std::int64_t step, bool everything) {
  const Simulation& s = *sim_;
  const ros::Time t = simTime(step, s.dt());
  if (everything || step % opt_.particles_interval == 0)
    put(particles_, toMsg(s.particles(), step, t), n_particles_);
  if (everything || step % opt_.contacts_interval == 0)
    put(contacts_, toMsg(contactNetwork(s), step, t), n_contacts_);
  if (everything || step % opt_.diagnostics_interval == 0)
    put(diagnostics_, toMsg(s.diagnostics(), t), n_diag_);
  if (everything || step % opt_.root_state_interval == 0)
    put(root_state_, toMsg(s.root(), step, t), n_root_);
}

void SoilSimNode::onCap(const CapForce& c) {
  const double t0 = wallNow();
  const ros::Time t = simTime(c.step, sim_->dt());
  if (c.step % opt_.clock_interval == 0) {
    rosgraph_msgs::Clock clock;
    clock.clock = t;
    clock_.publish(clock);
  }
  {
    auto m = boost::make_shared<RootCapForce>(toMsg(c, t));
    std::lock_guard<std::mutex> lock(cap_mutex_);
    cap_queue_.push_back(std::move(m));
    ++n_cap_;
  }
  publishSnapshot(c.step, false);
  graph_seconds_ += wallNow() - t0;
}

void SoilSimNode::progress(const GrowthProgress& p) {
  const double now = wallNow();
  if (now - last_progress_ < opt_.progress_period) return;
  last_progress_ = now;
  const double rtf = p.steps_per_second * sim_->dt();
  ROS_INFO("soil_sim: depth %.2f mm (%.0f%%)  <F> %.2f <m>g  F %.2f <m>g  %d elements  "
           "%.0f steps/s  real-time factor %.3g",
           1e3 * p.cap.depth, 100 * p.fraction, p.mean_f / mg_, p.cap.axial / mg_, p.cap.elements,
           p.steps_per_second, rtf);
}

void SoilSimNode::run() {
  std::string status = "failed", reason, summary;
  try {
    if (grow(summary)) {
      status = "done";
      reason = stop_reason_;
    } else {
      status = "interrupted";
      reason = "shutdown before the run ended";
    }
  } catch (const std::exception& e) {
    reason = e.what();
    failed_ = true;
    ROS_ERROR("soil_sim: %s", e.what());
  }
  finish(status, reason, summary);
}

bool SoilSimNode::plant() {
  Simulation& sim = *sim_;
  // The published contacts carry the parts of their step's force pass
  // (recording only reads: the run is the batch run's bit for bit).
  sim.setContactRecordInterval(opt_.contacts_interval);
  const GrowthRequest start = sim.plantRoot(opt_.experiment.scene.kind == SceneKind::Penetrometer);
  const std::optional<GrowthCommand> c = awaitCommand(start);
  if (!c) return false;
  sim.answerGrowth(*c);
  std::ostringstream info;
  info << "# the run as soil_sim planted it\nsample: '" << opt_.sample << "'\nscene_file: '"
       << opt_.experiment.path << "'\n";
  for (const auto& [key, v] : opt_.experiment.overrides) info << "# override " << key << ": " << v << "\n";
  info << "dt: " << sim.dt() << "\nsubsteps: " << sim.rootSubsteps()
       << "\ntime_unsafe: " << sim.scene().time.unsafe
       << "\ncode_version: " << codeVersion() << "\n" << sim.stepPolicy().yaml()
       << sceneToYaml(sim.scene());
  std_msgs::String scene_msg;
  scene_msg.data = info.str();
  scene_.publish(scene_msg);
  ROS_INFO("soil_sim: %zu disks, u_g %.4g m/s, K_b %.3g N m; growing to %.1f mm\n%s",
           sim.particles().size(), sim.root().growthRate(), sim.root().options().kb,
           1e3 * sim.scene().root.max_depth, sim.stepPolicy().describe().c_str());
  publishSnapshot(sim.stepCount(), true);
  return true;
}

bool SoilSimNode::grow(std::string& summary) {
  if (!waitForPeers() || !plant()) return false;
  Simulation& sim = *sim_;
  const double t0 = wallNow(), cpu0 = threadCpuSeconds();
  // The run's loop: the stepper reports, root_growth answers the growth
  // requests between the step's two parts, and this node publishes what
  // each step says is due.
  GrowthRun growth(sim);
  for (;;) {
    if (stopping()) return false;
    StepEvents e = sim.step();
    if (e.growth) {
      const std::optional<GrowthCommand> c = awaitCommand(*e.growth);
      if (!c) return false;
      e = sim.answerGrowth(*c);
    }
    if (e.new_element)
      put(root_state_, toMsg(sim.root(), sim.stepCount(), simTime(sim.stepCount(), sim.dt())), n_root_);
    if (e.record_due) onCap(sim.capForce());
    growth.afterStep(e);
    if (growth.progressDue()) progress(growth.progress());
    if (!growth.stopReason().empty()) break;
  }
  const GrowthSummary s = growth.summary();
  publishSnapshot(sim.stepCount(), true);
  std::ostringstream text;
  text << formatGrowthSummary(s) << "dt: " << sim.dt() << "  # s\nsubsteps: " << sim.rootSubsteps()
       << "\ntime_unsafe: " << sim.scene().time.unsafe
       << "\nparticles: " << sim.particles().size() << "\nbox_width: " << sim.boxWidth()
       << "  # m\ncode_version: " << codeVersion() << "\n" << sim.stepPolicy().yaml();
  summary = text.str();
  stop_reason_ = s.stop_reason;
  wall_seconds_ = wallNow() - t0;
  cpu_seconds_ = threadCpuSeconds() - cpu0;
  ROS_INFO("soil_sim: run done (%s) after %ld steps in %.1f s wall: <F> = %.4g <m>g",
           s.stop_reason.c_str(), static_cast<long>(s.steps), wall_seconds_, s.mean_f / mg_);
  return true;
}

void SoilSimNode::finish(const std::string& status, const std::string& reason,
                         const std::string& summary) {
  flushCaps();
  RunEnd end;
  end.header.stamp = simTime(sim_->stepCount(), sim_->dt());
  end.step = sim_->stepCount();
  end.status = status;
  end.reason = reason;
  end.cap_force_count = n_cap_;
  end.root_state_count = n_root_;
  end.particles_count = n_particles_;
  end.contacts_count = n_contacts_;
  end.diagnostics_count = n_diag_;
  end.summary = summary;
  end.wall_seconds = wall_seconds_;
  end.cpu_seconds = cpu_seconds_;
  end.graph_seconds = graph_seconds_;
  run_end_.publish(end);
  if (status == "interrupted") return;
  // The recorder unsubscribes once it holds everything; wait for that.
  const double t0 = wallNow();
  while (!stop_ && ros::ok() && run_end_.getNumSubscribers() > 0 && wallNow() - t0 < opt_.linger)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (opt_.exit_when_done) ros::requestShutdown();
}

}  // namespace rhizodem
