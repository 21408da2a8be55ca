#include "rhizodem/ros/recorder_node.h"
#include "rhizodem/ros/run_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "recorder");
  return rhizodem::runNode<rhizodem::RecorderNode>();
}
