#include "rhizodem/ros/root_growth_node.h"

#include <boost/make_shared.hpp>

#include "rhizodem/RootGrowthCommand.h"
#include "rhizodem/ros/experiment_params.h"
#include "rhizodem/ros/msg_conversion.h"

namespace rhizodem {
namespace {

RootOptions readOptions(ros::NodeHandle& pnh) {
  ParamReader params(pnh);
  const ExperimentScene e = readExperimentScene(params);
  params.rejectUnknown();
  return e.scene.root;
}

}  // namespace

RootGrowthNode::RootGrowthNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), options_(readOptions(pnh)), rules_(options_) {
  // Latched: a subscriber whose link comes up late still gets the last answer.
  command_ = nh_.advertise<RootGrowthCommand>("growth_command", 100, true);
  request_sub_ = nh_.subscribe("growth_request", 100, &RootGrowthNode::onRequest, this);
  ROS_INFO("root_growth: K_b %.4g N m/rad, K'_b/K_b %.4g, l_g %.4g m; waiting for soil_sim",
           options_.kb, options_.kb_ratio, options_.element_length);
}

void RootGrowthNode::onRequest(const RootGrowthRequest::ConstPtr& m) {
  if (last_ && m->step == last_->step) {  // soil_sim did not get the answer: the same again
    command_.publish(last_);
    return;
  }
  GrowthCommand c;
  try {
    c = rules_.decide(fromMsg(*m));
  } catch (const std::exception& e) {
    ROS_ERROR("root_growth: cannot answer the request of step %ld: %s", static_cast<long>(m->step),
              e.what());
    return;
  }
  last_ = boost::make_shared<RootGrowthCommand>(toMsg(c, m->header.stamp));
  command_.publish(last_);
  ++answered_;
  if (m->kind == RootGrowthRequest::START)
    ROS_INFO("root_growth: start at step %ld, u_g = %.4g m/s", static_cast<long>(m->step),
             c.growth_rate);
  else
    ROS_INFO("root_growth: element %zu matured at step %ld, %zu joints remodeled",
             m->angle.size() - 1, static_cast<long>(m->step), m->angle.size() - 1);
}

}  // namespace rhizodem
