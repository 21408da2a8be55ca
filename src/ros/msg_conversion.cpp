#include "rhizodem/ros/msg_conversion.h"

#include <algorithm>
#include <cmath>

#include "rhizodem/core/errors.h"

namespace rhizodem {
namespace {

// Every message: sim-time stamp in the fixed frame `map`.
template <class Msg>
Msg stamped(const ros::Time& stamp) {
  Msg m;
  m.header.stamp = stamp;
  m.header.frame_id = "map";
  return m;
}

}  // namespace

ros::Time simTime(std::int64_t step, double dt) {
  ros::Time t;
  const double ns = std::round(static_cast<double>(step) * dt * 1e9);
  t.fromNSec(static_cast<std::uint64_t>(std::max(1.0, ns)));
  return t;
}

ParticleStates toMsg(const Particles& p, std::int64_t step, const ros::Time& stamp) {
  ParticleStates m = stamped<ParticleStates>(stamp);
  m.step = step;
  const std::size_t n = p.size();
  for (auto* v : {&m.x, &m.y, &m.theta, &m.vx, &m.vy, &m.omega, &m.radius}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    m.x[i] = p.x(0, i);
    m.y[i] = p.x(1, i);
    m.theta[i] = p.theta[i];
    m.vx[i] = p.v(0, i);
    m.vy[i] = p.v(1, i);
    m.omega[i] = p.omega[i];
    m.radius[i] = p.radius[i];
  }
  return m;
}

Particles fromMsg(const ParticleStates& m, double density) {
  const std::size_t n = m.x.size();
  for (const auto* v : {&m.y, &m.theta, &m.vx, &m.vy, &m.omega, &m.radius})
    if (v->size() != n)
      throw ConfigError("ParticleStates: arrays of different lengths (x has " + std::to_string(n) +
                        ", another has " + std::to_string(v->size()) + ")");
  Particles p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x(0, i) = m.x[i];
    p.x(1, i) = m.y[i];
    p.theta[i] = m.theta[i];
    p.v(0, i) = m.vx[i];
    p.v(1, i) = m.vy[i];
    p.omega[i] = m.omega[i];
    p.setDisk(i, m.radius[i], density);
  }
  return p;
}

ContactForces toMsg(const std::vector<ContactRecord>& c, std::int64_t step,
                    const ros::Time& stamp) {
  ContactForces m = stamped<ContactForces>(stamp);
  m.step = step;
  for (const ContactRecord& r : c) {
    m.i.push_back(r.i);
    m.j.push_back(r.j);
    m.normal_force.push_back(r.fn);
    m.tangential_force.push_back(r.ft);
    m.point_x.push_back(r.cx);
    m.point_y.push_back(r.cy);
  }
  return m;
}

std::vector<ContactRecord> fromMsg(const ContactForces& m) {
  const std::size_t n = m.i.size();
  if (m.j.size() != n || m.normal_force.size() != n || m.tangential_force.size() != n ||
      m.point_x.size() != n || m.point_y.size() != n)
    throw ConfigError("ContactForces: arrays of different lengths");
  std::vector<ContactRecord> out(n);
  for (std::size_t k = 0; k < n; ++k)
    out[k] = {m.i[k], m.j[k], m.normal_force[k], m.tangential_force[k], m.point_x[k], m.point_y[k]};
  return out;
}

RootCapForce toMsg(const CapForce& c, const ros::Time& stamp) {
  RootCapForce m = stamped<RootCapForce>(stamp);
  m.step = c.step;
  m.axial = c.axial;
  m.force_x = c.force.x();
  m.force_y = c.force.y();
  m.contacts = c.contacts;
  m.tip_x = c.tip.x();
  m.tip_y = c.tip.y();
  m.depth = c.depth;
  m.elements = c.elements;
  return m;
}

CapForce fromMsg(const RootCapForce& m, double time) {
  CapForce c;
  c.step = m.step;
  c.time = time;
  c.axial = m.axial;
  c.force = Eigen::Vector2d(m.force_x, m.force_y);
  c.contacts = m.contacts;
  c.tip = Eigen::Vector2d(m.tip_x, m.tip_y);
  c.depth = m.depth;
  c.elements = m.elements;
  return c;
}

RootState toMsg(const Root& r, std::int64_t step, const ros::Time& stamp) {
  RootState m = stamped<RootState>(stamp);
  m.step = step;
  m.elements = r.elements();
  m.radius = r.radius();
  for (const Eigen::Vector2d& p : r.shape()) {
    m.joint_x.push_back(p.x());
    m.joint_y.push_back(p.y());
  }
  for (std::size_t b = 1; b < r.bodies.size(); ++b) m.angle.push_back(r.bodies[b].alpha);
  return m;
}

SoilDiagnostics toMsg(const Diagnostics& d, const ros::Time& stamp) {
  SoilDiagnostics m = stamped<SoilDiagnostics>(stamp);
  m.step = d.step;
  m.kinetic_energy = d.kinetic_energy;
  m.mean_speed_ratio = d.mean_speed_ratio;
  m.max_overlap_ratio = d.max_overlap_ratio;
  m.contacts = d.contacts;
  m.coordination = d.coordination;
  m.packing_fraction = d.packing_fraction;
  return m;
}

RootGrowthRequest toMsg(const GrowthRequest& r, const ros::Time& stamp) {
  RootGrowthRequest m = stamped<RootGrowthRequest>(stamp);
  m.kind = r.kind == GrowthRequest::Kind::Start ? RootGrowthRequest::START : RootGrowthRequest::MATURE;
  m.step = r.step;
  m.angle = r.angle;
  m.mean_diameter = r.mean_diameter;
  m.relaxation_time = r.relaxation_time;
  return m;
}

GrowthRequest fromMsg(const RootGrowthRequest& m) {
  GrowthRequest r;
  r.kind = m.kind == RootGrowthRequest::START ? GrowthRequest::Kind::Start : GrowthRequest::Kind::Mature;
  r.step = m.step;
  r.angle = m.angle;
  r.mean_diameter = m.mean_diameter;
  r.relaxation_time = m.relaxation_time;
  return r;
}

RootGrowthCommand toMsg(const GrowthCommand& c, const ros::Time& stamp) {
  RootGrowthCommand m = stamped<RootGrowthCommand>(stamp);
  m.step = c.step;
  m.growth_rate = c.growth_rate;
  m.rest_angle = c.rest;
  m.stiffness = c.stiffness;
  return m;
}

GrowthCommand fromMsg(const RootGrowthCommand& m) {
  GrowthCommand c;
  c.step = m.step;
  c.growth_rate = m.growth_rate;
  c.rest = m.rest_angle;
  c.stiffness = m.stiffness;
  return c;
}

}  // namespace rhizodem
