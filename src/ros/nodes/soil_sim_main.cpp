#include "rhizodem/ros/soil_sim_node.h"
#include "rhizodem/ros/run_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "soil_sim");
  return rhizodem::runNode<rhizodem::SoilSimNode>();
}
