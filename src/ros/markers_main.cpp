// The `markers` node: rviz markers of the soil, force chains, root and cap force.
#include <ros/ros.h>

#include <exception>
#include <memory>

#include "rhizodem/ros/marker_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "markers");
  // Held here: the last node handle going away shuts ROS (and its logging) down.
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<rhizodem::MarkerNode> node;
  try {
    node = std::make_unique<rhizodem::MarkerNode>(nh, pnh);
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  ros::spin();
  return 0;
}
