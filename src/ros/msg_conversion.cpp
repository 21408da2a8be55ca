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

ContactForces toMsg(const ContactNetwork& net, std::int64_t step, const ros::Time& stamp) {
  ContactForces m = stamped<ContactForces>(stamp);
  m.step = step;
  m.exact = net.exact;
  const std::size_t n = net.contacts.size();
  for (auto* v : {&m.i, &m.j}) v->reserve(n);
  m.kind.reserve(n);
  m.sliding.reserve(n);
  for (auto* v : {&m.normal_force, &m.tangential_force, &m.damping_force, &m.cohesive_force,
                  &m.point_x, &m.point_y, &m.normal_x, &m.normal_y, &m.branch_ax, &m.branch_ay,
                  &m.branch_bx, &m.branch_by})
    v->reserve(n);
  for (const ContactRecord& r : net.contacts) {
    m.i.push_back(r.i);
    m.j.push_back(r.j);
    m.kind.push_back(static_cast<std::uint8_t>(r.kind));
    m.normal_force.push_back(r.fn);
    m.tangential_force.push_back(r.ft);
    m.damping_force.push_back(r.fd);
    m.cohesive_force.push_back(r.fc);
    m.sliding.push_back(r.sliding);
    m.point_x.push_back(r.cx);
    m.point_y.push_back(r.cy);
    m.normal_x.push_back(r.nx);
    m.normal_y.push_back(r.ny);
    m.branch_ax.push_back(r.ax);
    m.branch_ay.push_back(r.ay);
    m.branch_bx.push_back(r.bx);
    m.branch_by.push_back(r.by);
  }
  return m;
}

ContactNetwork fromMsg(const ContactForces& m) {
  const std::size_t n = m.i.size();
  for (std::size_t size : {m.j.size(), m.kind.size(), m.normal_force.size(),
                           m.tangential_force.size(), m.damping_force.size(),
                           m.cohesive_force.size(), m.sliding.size(), m.point_x.size(), m.point_y.size(),
                           m.normal_x.size(), m.normal_y.size(), m.branch_ax.size(),
                           m.branch_ay.size(), m.branch_bx.size(), m.branch_by.size()})
    if (size != n)
      throw ConfigError("ContactForces: arrays of different lengths (i has " + std::to_string(n) +
                        ", another has " + std::to_string(size) + ")");
  ContactNetwork net;
  net.exact = m.exact;
  net.contacts.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (m.kind[k] > static_cast<std::uint8_t>(ContactKind::RootSelf))
      throw ConfigError("ContactForces: unknown kind " + std::to_string(m.kind[k]) +
                        " of contact " + std::to_string(k));
    ContactRecord& r = net.contacts[k];
    r.i = m.i[k];
    r.j = m.j[k];
    r.kind = static_cast<ContactKind>(m.kind[k]);
    r.fn = m.normal_force[k];
    r.ft = m.tangential_force[k];
    r.fd = m.damping_force[k];
    r.fc = m.cohesive_force[k];
    r.sliding = m.sliding[k] != 0;
    r.cx = m.point_x[k];
    r.cy = m.point_y[k];
    r.nx = m.normal_x[k];
    r.ny = m.normal_y[k];
    r.ax = m.branch_ax[k];
    r.ay = m.branch_ay[k];
    r.bx = m.branch_bx[k];
    r.by = m.branch_by[k];
  }
  return net;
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
