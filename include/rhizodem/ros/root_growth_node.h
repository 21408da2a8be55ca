// root_growth: the meristem's growth rules as a ROS node (or nodelet).
// Answers each of soil_sim's growth requests (the start, each maturing
// meristem) with the growth rate, the joint stiffnesses (K_b on the meristem
// joint, K'_b on older ones) and the remodeled rest angles, computed by the
// core's GrowthRules from the same scene file and overrides as soil_sim.
#pragma once

#include <ros/ros.h>

#include "rhizodem/RootCapForce.h"
#include "rhizodem/RootGrowthCommand.h"
#include "rhizodem/RootGrowthRequest.h"
#include "rhizodem/core/growth_rules.h"

namespace rhizodem {

class RootGrowthNode {
 public:
  // Reads and validates the parameters (ParamError before advertising).
  RootGrowthNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onRequest(const RootGrowthRequest::ConstPtr& m);

  ros::NodeHandle nh_;
  RootOptions options_;
  GrowthRules rules_;
  ros::Publisher command_;
  ros::Subscriber request_sub_;
  std::int64_t answered_ = 0;
  RootGrowthCommand::Ptr last_;  // the last answer, re-sent for a repeated request
};

}  // namespace rhizodem
