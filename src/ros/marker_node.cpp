#include "rhizodem/ros/marker_node.h"

#include <limits>

#include "rhizodem/core/errors.h"
#include "rhizodem/ros/params.h"

namespace rhizodem {

MarkerNode::MarkerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  readParameters();
  pub_ = nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  subs_.push_back(nh_.subscribe("particles", 2, &MarkerNode::onParticles, this));
  subs_.push_back(nh_.subscribe("contacts", 2, &MarkerNode::onContacts, this));
  subs_.push_back(nh_.subscribe("root_state", 2, &MarkerNode::onRoot, this));
  subs_.push_back(nh_.subscribe("cap_force", 2, &MarkerNode::onCapForce, this));
  timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / rate_), &MarkerNode::onTimer, this);
}

void MarkerNode::readParameters() {
  ParamReader p(pnh_);
  const MarkerOptions d;
  const double inf = std::numeric_limits<double>::infinity();
  options_.frame_id = p.text("frame_id", d.frame_id, true);
  rate_ = p.number("rate", 10, 0, 1000, "Hz", true);
  options_.box_width = p.number("box_width", d.box_width, 0, inf, "m");
  options_.disk_segments = p.integer("disk_segments", d.disk_segments, 3, 64);
  options_.color_force = p.number("color_force", d.color_force, 0, inf, "N");
  options_.color_percentile = p.number("color_percentile", d.color_percentile, 0, 100, "%", true);
  options_.chain_width = p.number("chain_width", d.chain_width, 0, inf, "m", true);
  options_.arrow_scale = p.number("arrow_scale", d.arrow_scale, 0, inf, "m/N", true);
  options_.arrow_max_length = p.number("arrow_max_length", d.arrow_max_length, 0, inf, "m", true);
  p.rejectUnknown();
}

void MarkerNode::onParticles(const ParticleStates::ConstPtr& m) {
  latest_.particles = m;
  requestPublish();
}

void MarkerNode::onContacts(const ContactForces::ConstPtr& m) {
  latest_.contacts = m;
  requestPublish();
}

void MarkerNode::onRoot(const RootState::ConstPtr& m) {
  latest_.root = m;
  requestPublish();
}

void MarkerNode::onCapForce(const RootCapForce::ConstPtr& m) {
  latest_.cap_force = m;
  requestPublish();
}

void MarkerNode::requestPublish() {
  pending_ = true;
  if ((ros::WallTime::now() - last_publish_).toSec() >= 1.0 / rate_) publish();
}

void MarkerNode::onTimer(const ros::WallTimerEvent&) {
  if (pending_) publish();
}

void MarkerNode::publish() {
  pending_ = false;
  last_publish_ = ros::WallTime::now();
  try {
    pub_.publish(buildMarkers(latest_, options_));
  } catch (const ConfigError& e) {
    ROS_ERROR_THROTTLE(5, "markers: skipping an inconsistent message: %s", e.what());
  }
}

}  // namespace rhizodem
