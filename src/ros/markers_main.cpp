// The `markers` node: rviz markers of the soil, force chains, root and cap force.
#include <ros/ros.h>

#include <exception>
#include <memory>

#include "rhizodem/ros/marker_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "markers");
  std::unique_ptr<rhizodem::MarkerNode> node;
  try {
    node = std::make_unique<rhizodem::MarkerNode>(ros::NodeHandle(), ros::NodeHandle("~"));
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  ros::spin();
  return 0;
}
