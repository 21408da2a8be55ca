// What every node's `main` does after ros::init: build the node class with
// the global and private node handles and spin. A parameter error (thrown
// before anything is advertised) is printed and exits 1, as does a run that
// failed.
#pragma once

#include <ros/ros.h>

#include <exception>

namespace rhizodem {
namespace detail {
template <class Node>
auto failed(const Node& n, int) -> decltype(n.failed()) {
  return n.failed();
}
template <class Node>
bool failed(const Node&, long) {
  return false;
}
}  // namespace detail

template <class Node>
int runNode() {
  // The handles outlive the node: the last one to go shuts ROS (and its
  // logging) down, and the error must still be printed.
  ros::NodeHandle nh, pnh("~");
  try {
    Node node(nh, pnh);
    ros::spin();
    return detail::failed(node, 0) ? 1 : 0;
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
}

}  // namespace rhizodem
