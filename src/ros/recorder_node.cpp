#include "rhizodem/ros/recorder_node.h"

#include <std_msgs/String.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <type_traits>

#include "rhizodem/ContactForces.h"
#include "rhizodem/ParticleStates.h"
#include "rhizodem/RootCapForce.h"
#include "rhizodem/RootGrowthCommand.h"
#include "rhizodem/RootGrowthRequest.h"
#include "rhizodem/RootState.h"
#include "rhizodem/SoilDiagnostics.h"
#include "rhizodem/io/version.h"
#include "rhizodem/ros/params.h"

namespace rhizodem {
namespace {

namespace fs = std::filesystem;

// The recorded topics, in the order of RunEnd's counts (then the others).
enum : std::size_t { kCap, kRootState, kParticles, kContacts, kDiagnostics, kRequest, kCommand, kScene };

// Growth requests and commands may be repeated (soil_sim's ~request_retry):
// the bag keeps the first of each step.
template <class M>
constexpr bool kOnePerStep =
    std::is_same_v<M, RootGrowthRequest> || std::is_same_v<M, RootGrowthCommand>;

template <class M>
ros::Time stampOf(const M& m, ros::Time fallback) {
  if constexpr (ros::message_traits::HasHeader<M>::value) return m.header.stamp;
  return fallback;
}

}  // namespace

RecorderNode::RecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh) {
  ParamReader params(pnh);
  bag_path_ = params.text("bag", "", true);
  const bool overwrite = params.flag("overwrite", false);
  end_timeout_ = params.number("end_timeout", 60.0, 0.1, 86400.0, "s (wall clock)");
  exit_when_done_ = params.flag("exit_when_done", true);
  params.rejectUnknown();
  const std::string key = pnh.resolveName("bag");
  if (bag_path_.size() < 5 || bag_path_.substr(bag_path_.size() - 4) != ".bag")
    throw ParamError("parameter " + key + " = '" + bag_path_ + "': must end in .bag");
  active_path_ = bag_path_ + ".active";
  const fs::path dir = fs::absolute(bag_path_).parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw ParamError("parameter " + key + " = '" + bag_path_ + "': no directory " + dir.string());
  if (!overwrite && fs::exists(bag_path_, ec))
    throw ParamError("parameter " + key + " = '" + bag_path_ +
                     "': the bag exists and ~overwrite is false (pass overwrite:=true to replace "
                     "it, or choose another path); nothing was touched");
  try {
    bag_.open(active_path_, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw ParamError("parameter " + key + " = '" + bag_path_ + "': cannot write " + active_path_ +
                     ": " + e.what());
  }
  open_ = true;
  writeParams(params.record());

  topics_.resize(kScene + 1);  // each record() below names its slot
  record<RootCapForce>("cap_force", kCap);
  record<RootState>("root_state", kRootState);
  record<ParticleStates>("particles", kParticles);
  record<ContactForces>("contacts", kContacts);
  record<SoilDiagnostics>("diagnostics", kDiagnostics);
  record<RootGrowthRequest>("growth_request", kRequest);
  record<RootGrowthCommand>("growth_command", kCommand);
  record<std_msgs::String>("run_scene", kScene);
  subs_.push_back(nh_.subscribe("run_end", 10, &RecorderNode::onRunEnd, this));
  ROS_INFO("recorder: recording to %s (renamed to %s at the end)", active_path_.c_str(),
           bag_path_.c_str());
}

RecorderNode::~RecorderNode() { finish("shutdown"); }

template <class M>
void RecorderNode::record(const std::string& topic, std::size_t index) {
  topics_[index].name = nh_.resolveName(topic);
  const boost::function<void(const boost::shared_ptr<const M>&)> cb =
      [this, index](const boost::shared_ptr<const M>& m) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!open_) return;
          if constexpr (kOnePerStep<M>) {
            if (m->step == topics_[index].last_step) return;
            topics_[index].last_step = m->step;
          }
          const ros::Time t = stampOf(*m, last_stamp_);
          last_stamp_ = std::max(last_stamp_, t);
          bag_.write(topics_[index].name, t, *m);
          ++topics_[index].received;
        }
        checkComplete();
      };
  subs_.push_back(nh_.subscribe<M>(topic, 1000000, cb, ros::VoidConstPtr(),
                                   ros::TransportHints().tcpNoDelay()));
}

void RecorderNode::writeParams(const std::vector<std::string>& own) {
  std::ostringstream os;
  os << "# the run's parameters, as the recorder found them at start\n"
     << "code_version: " << codeVersion() << "\nbag: '" << bag_path_ << "'\n";
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  std::sort(names.begin(), names.end());
  os << "parameters:\n";
  for (const std::string& n : names) {
    if (n == "/run_id" || n.rfind("/roslaunch/", 0) == 0) continue;
    XmlRpc::XmlRpcValue v;
    if (ros::param::get(n, v)) os << "  " << n << ": " << paramText(v) << "\n";
  }
  os << "recorder:\n";
  for (const std::string& line : own) os << "  " << line << "\n";
  std_msgs::String m;
  m.data = os.str();
  bag_.write(nh_.resolveName("run_params"), ros::TIME_MIN, m);
}

void RecorderNode::onRunEnd(const RunEnd::ConstPtr& m) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_) return;
    bag_.write(nh_.resolveName("run_end"), std::max(last_stamp_, m->header.stamp), *m);
    end_ = m;
  }
  ROS_INFO("recorder: soil_sim ended (%s%s%s); waiting for the last messages",
           m->status.c_str(), m->reason.empty() ? "" : ": ", m->reason.c_str());
  end_timer_ = nh_.createWallTimer(ros::WallDuration(end_timeout_),
                                   [this](const ros::WallTimerEvent&) { finish("end_timeout"); }, true);
  checkComplete();
}

std::int64_t RecorderNode::announced(std::size_t k) const {
  const std::int64_t counts[] = {end_->cap_force_count, end_->root_state_count,
                                 end_->particles_count, end_->contacts_count,
                                 end_->diagnostics_count};
  return k < 5 ? counts[k] : 0;
}

void RecorderNode::checkComplete() {
  std::string why = "complete";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!end_ || !open_) return;
    if (end_->status == "interrupted")
      why = "soil_sim interrupted";
    else
      for (std::size_t k = 0; k < topics_.size(); ++k)
        if (topics_[k].received < announced(k)) return;
  }
  finish(why);
}

void RecorderNode::finish(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_) return;
    open_ = false;
    std::ostringstream counts;
    for (std::size_t k = 0; k < topics_.size(); ++k) {
      counts << (k ? ", " : "") << topics_[k].name << " " << topics_[k].received;
      if (end_ && topics_[k].received < announced(k))
        ROS_WARN("recorder: %s: %ld of the %ld messages soil_sim published arrived",
                 topics_[k].name.c_str(), static_cast<long>(topics_[k].received),
                 static_cast<long>(announced(k)));
    }
    bag_.close();
    std::error_code ec;
    fs::rename(active_path_, bag_path_, ec);
    if (ec)
      ROS_ERROR("recorder: cannot rename %s to %s: %s (the closed bag keeps the first name)",
                active_path_.c_str(), bag_path_.c_str(), ec.message().c_str());
    else
      ROS_INFO("recorder: %s: wrote %s (%s)", why.c_str(), bag_path_.c_str(), counts.str().c_str());
  }
  if (why == "shutdown") return;
  end_timer_.stop();
  for (ros::Subscriber& s : subs_) s.shutdown();
  if (exit_when_done_) ros::requestShutdown();
}

}  // namespace rhizodem
