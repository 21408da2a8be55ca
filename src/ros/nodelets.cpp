// The three node classes as nodelets, so the graph can run in one process
// with zero-copy message passing (launch/experiment.launch nodelets:=true).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "rhizodem/ros/recorder_node.h"
#include "rhizodem/ros/root_growth_node.h"
#include "rhizodem/ros/soil_sim_node.h"

namespace rhizodem {

template <class Node>
class NodeletOf : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<Node>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      // The manager refuses the load, so the `nodelet load` process (a
      // required node in experiment.launch) exits non-zero.
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }
  std::unique_ptr<Node> node_;
};

class SoilSimNodelet : public NodeletOf<SoilSimNode> {};
class RootGrowthNodelet : public NodeletOf<RootGrowthNode> {};
class RecorderNodelet : public NodeletOf<RecorderNode> {};

}  // namespace rhizodem

PLUGINLIB_EXPORT_CLASS(rhizodem::SoilSimNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(rhizodem::RootGrowthNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(rhizodem::RecorderNodelet, nodelet::Nodelet)
