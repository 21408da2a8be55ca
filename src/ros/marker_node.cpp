#include "rhizodem/ros/marker_node.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "rhizodem/core/errors.h"

namespace rhizodem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kKnownParameters[] = {"frame_id",         "rate",        "box_width",
                                        "disk_segments",    "color_force", "color_percentile",
                                        "chain_width",      "arrow_scale", "arrow_max_length"};

std::string show(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A parameter value as the user wrote it, with its type: `"abc" (a string)`.
std::string describe(XmlRpc::XmlRpcValue v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      return '"' + static_cast<std::string>(v) + "\" (a string)";
    case XmlRpc::XmlRpcValue::TypeDouble:
      return show(static_cast<double>(v)) + " (a real number)";
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return std::string(static_cast<bool>(v) ? "true" : "false") + " (a boolean)";
    default:
      return v.toXml();
  }
}

// An interval with open or closed ends, and the unit of its values.
struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  const char* unit;

  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    return (lo_open ? "(" : "[") + show(lo) + ", " + (std::isinf(hi) ? "inf" : show(hi)) +
           (hi_open ? ")" : "]") + (*unit ? std::string(" ") + unit : "");
  }
};

double readDouble(const ros::NodeHandle& pnh, const std::string& name, double def,
                  const Range& r) {
  XmlRpc::XmlRpcValue v;
  double x = def;
  if (pnh.getParam(name, v)) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
      x = static_cast<double>(v);
    else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
      x = static_cast<int>(v);
    else
      throw ConfigError("parameter " + pnh.resolveName(name) + " must be a number in " + r.text() +
                        ", got " + describe(v));
  }
  if (!r.contains(x))
    throw ConfigError("parameter " + pnh.resolveName(name) + " = " + show(x) +
                      " is out of its range " + r.text());
  return x;
}

int readInt(const ros::NodeHandle& pnh, const std::string& name, int def, int lo, int hi) {
  XmlRpc::XmlRpcValue v;
  int x = def;
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (pnh.getParam(name, v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt)
      throw ConfigError("parameter " + pnh.resolveName(name) + " must be an integer in " + range +
                        ", got " + describe(v));
    x = static_cast<int>(v);
  }
  if (x < lo || x > hi)
    throw ConfigError("parameter " + pnh.resolveName(name) + " = " + std::to_string(x) +
                      " is out of its range " + range);
  return x;
}

std::string readFrame(const ros::NodeHandle& pnh, const std::string& name, const std::string& def) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam(name, v)) return def;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString || static_cast<std::string>(v).empty())
    throw ConfigError("parameter " + pnh.resolveName(name) +
                      " must be a non-empty frame name, got " + describe(v));
  return static_cast<std::string>(v);
}

// Parameters in the node's private namespace that nobody reads are typos.
void refuseUnknown(const ros::NodeHandle& pnh) {
  std::vector<std::string> names;
  if (!pnh.getParamNames(names)) return;
  const std::string prefix = pnh.getNamespace() + "/";
  for (const std::string& n : names) {
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string key = n.substr(prefix.size());
    if (std::find(std::begin(kKnownParameters), std::end(kKnownParameters), key) ==
        std::end(kKnownParameters)) {
      std::string known;
      for (const char* k : kKnownParameters) known += std::string(known.empty() ? "" : ", ") + k;
      throw ConfigError("unknown parameter " + n + " (known: " + known + ")");
    }
  }
}

}  // namespace

MarkerNode::MarkerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  readParameters();
  pub_ = nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  subs_.push_back(nh_.subscribe("particles", 2, &MarkerNode::onParticles, this));
  subs_.push_back(nh_.subscribe("contacts", 2, &MarkerNode::onContacts, this));
  subs_.push_back(nh_.subscribe("root_state", 2, &MarkerNode::onRoot, this));
  subs_.push_back(nh_.subscribe("cap_force", 2, &MarkerNode::onCapForce, this));
  timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / rate_), &MarkerNode::onTimer, this);
}

void MarkerNode::readParameters() {
  refuseUnknown(pnh_);
  const MarkerOptions d;
  options_.frame_id = readFrame(pnh_, "frame_id", d.frame_id);
  rate_ = readDouble(pnh_, "rate", 10, {0, 1000, true, false, "Hz"});
  options_.box_width = readDouble(pnh_, "box_width", d.box_width, {0, kInf, false, true, "m"});
  options_.disk_segments = readInt(pnh_, "disk_segments", d.disk_segments, 3, 64);
  options_.color_force = readDouble(pnh_, "color_force", d.color_force, {0, kInf, false, true, "N"});
  options_.color_percentile =
      readDouble(pnh_, "color_percentile", d.color_percentile, {0, 100, true, false, ""});
  options_.chain_width = readDouble(pnh_, "chain_width", d.chain_width, {0, kInf, true, true, "m"});
  options_.arrow_scale = readDouble(pnh_, "arrow_scale", d.arrow_scale, {0, kInf, true, true, "m/N"});
  options_.arrow_max_length =
      readDouble(pnh_, "arrow_max_length", d.arrow_max_length, {0, kInf, true, true, "m"});
}

void MarkerNode::onParticles(const ParticleStates::ConstPtr& m) {
  latest_.particles = m;
  requestPublish();
}

void MarkerNode::onContacts(const ContactForces::ConstPtr& m) {
  latest_.contacts = m;
  requestPublish();
}

void MarkerNode::onRoot(const RootState::ConstPtr& m) {
  latest_.root = m;
  requestPublish();
}

void MarkerNode::onCapForce(const RootCapForce::ConstPtr& m) {
  latest_.cap_force = m;
  requestPublish();
}

void MarkerNode::requestPublish() {
  pending_ = true;
  if ((ros::WallTime::now() - last_publish_).toSec() >= 1.0 / rate_) publish();
}

void MarkerNode::onTimer(const ros::WallTimerEvent&) {
  if (pending_) publish();
}

void MarkerNode::publish() {
  pending_ = false;
  last_publish_ = ros::WallTime::now();
  try {
    pub_.publish(buildMarkers(latest_, options_));
  } catch (const ConfigError& e) {
    ROS_ERROR_THROTTLE(5, "markers: skipping an inconsistent message: %s", e.what());
  }
}

}  // namespace rhizodem
