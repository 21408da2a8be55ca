// recorder: writes the run to a bag — the cap-force series, root states,
// the decimated particle states, contact forces and diagnostics, the growth
// protocol, the run's scene and parameters and the code version. Writes to
// BAG.active and renames it to BAG when the run has ended and every message
// soil_sim announced in run_end has arrived (or on SIGINT/shutdown: then the
// bag holds what was recorded so far). Refuses to overwrite BAG unless
// ~overwrite is true. A SIGKILLed recorder leaves BAG.active, which
// `rosbag reindex` makes readable.
#pragma once

#include <ros/ros.h>
#include <rosbag/bag.h>

#include <mutex>
#include <string>
#include <vector>

#include "rhizodem/RunEnd.h"

namespace rhizodem {

class RecorderNode {
 public:
  // Validates the parameters and opens BAG.active (ParamError on a problem).
  RecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~RecorderNode();
  RecorderNode(const RecorderNode&) = delete;
  RecorderNode& operator=(const RecorderNode&) = delete;

 private:
  struct Topic {
    std::string name;
    std::int64_t received = 0;
    std::int64_t last_step = -1;  // growth requests and commands: the last step written
  };
  template <class M>
  void record(const std::string& topic, std::size_t index);
  void writeParams(const std::vector<std::string>& own);
  void onRunEnd(const RunEnd::ConstPtr& m);
  // Messages of topic k soil_sim said it published (end_ must be set).
  std::int64_t announced(std::size_t k) const;
  void checkComplete();
  void finish(const std::string& why);

  ros::NodeHandle nh_;
  std::string bag_path_, active_path_;
  double end_timeout_ = 0;
  bool exit_when_done_ = true;
  rosbag::Bag bag_;
  std::mutex mutex_;
  bool open_ = false;
  ros::Time last_stamp_ = ros::TIME_MIN;
  std::vector<Topic> topics_;
  std::vector<ros::Subscriber> subs_;
  RunEnd::ConstPtr end_;
  ros::WallTimer end_timer_;
};

}  // namespace rhizodem
