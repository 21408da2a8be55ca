// The `markers` node: subscribes to particles, contacts, root_state and
// cap_force (relative names) and publishes a MarkerArray on `markers`
// (latched) built by marker_builder. Any new message asks for a republish;
// republishing happens at most ~rate times per wall-clock second, and an
// update held back by that limit goes out from a wall timer.
#pragma once

#include <ros/ros.h>

#include "rhizodem/ros/marker_builder.h"

namespace rhizodem {

class MarkerNode {
 public:
  // Reads and checks the private parameters first: a bad or unknown one
  // throws ParamError naming it, its value and the allowed range.
  MarkerNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void readParameters();
  void onParticles(const ParticleStates::ConstPtr& m);
  void onContacts(const ContactForces::ConstPtr& m);
  void onRoot(const RootState::ConstPtr& m);
  void onCapForce(const RootCapForce::ConstPtr& m);
  void requestPublish();
  void onTimer(const ros::WallTimerEvent&);
  void publish();

  ros::NodeHandle nh_, pnh_;
  MarkerOptions options_;
  double rate_ = 10;  // [Hz] wall time
  LatestMessages latest_;
  bool pending_ = false;
  ros::WallTime last_publish_;
  ros::Publisher pub_;
  std::vector<ros::Subscriber> subs_;
  ros::WallTimer timer_;
};

}  // namespace rhizodem
