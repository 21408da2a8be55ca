// The `markers` node: rviz markers of the soil, force chains, root and cap force.
#include "rhizodem/ros/marker_node.h"
#include "rhizodem/ros/run_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "markers");
  return rhizodem::runNode<rhizodem::MarkerNode>();
}
