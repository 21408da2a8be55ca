#include "rhizodem/ros/root_growth_node.h"
#include "rhizodem/ros/run_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "root_growth");
  return rhizodem::runNode<rhizodem::RootGrowthNode>();
}
