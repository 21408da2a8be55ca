#include "rhizodem/core/root.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/geometry.h"
#include "rhizodem/core/time_step.h"

namespace rhizodem {
namespace {

constexpr double kDown = -M_PI / 2;

// ω² of the two joint modes of Root::jointOmega: a mature element between
// two stiff joints, and the meristem on its soft one.
struct JointModes {
  double mature = 0, cap = 0;
};

JointModes jointModes(const RootOptions& o, double radius, double ke) {
  const double lg = o.element_length;
  const double l0 = o.meristem_mass_follows_length ? 0.0 : lg;
  const double mg = o.mass_scale * spherolineMass(lg, radius, o.density);
  const double ig = o.mass_scale * spherolineInertia(lg, radius, o.density);
  const double m0 = o.mass_scale * spherolineMass(l0, radius, o.density);
  const double i0 = o.mass_scale * spherolineInertia(l0, radius, o.density);
  const double lever_g = 1.0 / mg + 0.25 * lg * lg / ig;
  const double lever_0 = 1.0 / m0 + 0.25 * l0 * l0 / i0;
  const double kb2 = o.kb * o.kb_ratio;
  JointModes w;
  w.mature = 4.0 * kb2 / ig + 4.0 * ke * lever_g;
  w.cap = o.kb * (1.0 / i0 + 1.0 / ig) + ke * (lever_0 + lever_g);
  return w;
}

}  // namespace


Root::Root(const RootOptions& o, bool rigid, const Eigen::Vector2d& seed, double kn, double u_g)
    : opt_(o), rigid_(rigid), radius_(o.diameter / 2), u_g_(u_g), ke_(o.ke_over_kn * kn) {
  RootBody s;
  s.c = seed;
  s.alpha = kDown;
  setMassFromLength(s, 0.0);
  s.inv_mass = s.inv_inertia = 0.0;  // the seed is immobile
  bodies.push_back(s);
  RootBody m = s;
  setMassFromLength(m, 0.0);
  if (rigid_) m.inv_mass = m.inv_inertia = 0.0;
  bodies.push_back(m);
  rest.assign(2, 0.0);
  stiffness_ = {0.0, o.kb};
}

void Root::setMassFromLength(RootBody& b, double length) const {
  const double l = opt_.meristem_mass_follows_length ? length : opt_.element_length;
  b.length = length;
  b.mass = opt_.mass_scale * spherolineMass(l, radius_, opt_.density);
  b.inertia = opt_.mass_scale * spherolineInertia(l, radius_, opt_.density);
  b.inv_mass = 1.0 / b.mass;
  b.inv_inertia = 1.0 / b.inertia;
}

GrowthRequest Root::request(GrowthRequest::Kind kind, std::int64_t step) const {
  GrowthRequest r;
  r.kind = kind;
  r.step = step;
  for (const RootBody& b : bodies) r.angle.push_back(b.alpha);
  return r;
}

void Root::check(const GrowthCommand& c, std::size_t joints) const {
  std::ostringstream os;
  os << "growth command for step " << c.step << ": ";
  if (c.rest.size() != joints + 1 || c.stiffness.size() != joints + 1) {
    os << c.rest.size() << " rest angles and " << c.stiffness.size()
       << " stiffnesses, the root has " << joints << " joints (expected " << joints + 1 << " each)";
    throw ConfigError(os.str());
  }
  if (!std::isfinite(c.growth_rate) || c.growth_rate <= 0) {
    os << "growth_rate = " << c.growth_rate << " m/s, must be finite and > 0";
    throw ConfigError(os.str());
  }
  for (std::size_t k = 1; k <= joints; ++k) {
    const double limit = k == joints ? opt_.kb : opt_.kb * opt_.kb_ratio;
    if (!std::isfinite(c.rest[k]) || !(c.stiffness[k] >= 0) || c.stiffness[k] > limit) {
      os << "joint " << k << " has rest angle " << c.rest[k] << " rad and stiffness "
         << c.stiffness[k] << " N·m/rad; allowed: a finite angle and 0 ≤ K ≤ " << limit
         << " N·m/rad (" << (k == joints ? "root.kb" : "root.kb · root.kb_ratio")
         << ", what δt and the joint sub-steps were chosen for)";
      throw ConfigError(os.str());
    }
  }
}

void Root::adopt(const GrowthCommand& c) {
  u_g_ = c.growth_rate;
  rest = c.rest;
  stiffness_ = c.stiffness;
}

void Root::apply(const GrowthCommand& c) {
  check(c, bodies.size() - 1);
  adopt(c);
}

bool Root::elongate(double dt) {
  RootBody& m = bodies.back();
  const Eigen::Vector2d e = m.axis();
  const Eigen::Vector2d a = m.start();
  const double len = m.length + u_g_ * dt;
  const bool fixed = m.inv_mass == 0.0;
  const double inv_m = m.inv_mass, inv_i = m.inv_inertia;
  setMassFromLength(m, len);
  if (fixed) {
    m.inv_mass = inv_m;
    m.inv_inertia = inv_i;
  }
  m.c = a + 0.5 * len * e;
  return maturationDue();
}

bool Root::maturationDue() const {
  return !rigid_ && bodies.back().length >= opt_.element_length;
}

void Root::mature(const GrowthCommand& c) {
  if (!maturationDue())
    throw std::logic_error("Root::mature: the meristem (" + std::to_string(bodies.back().length) +
                           " m) is shorter than root.element_length");
  check(c, bodies.size());
  // The meristem's first ℓ_g become the mature element; the new meristem is
  // the rest of it, in its direction, moving with the element's end point.
  // The last step's contact forces stay with the element: the new meristem
  // starts without (its first half kick is its joints').
  RootBody& m = bodies.back();
  const Eigen::Vector2d e = m.axis(), a = m.start();
  const double excess = m.length - opt_.element_length;
  setMassFromLength(m, opt_.element_length);
  m.c = a + 0.5 * opt_.element_length * e;
  RootBody n = m;
  const Eigen::Vector2d b = m.end();
  n.v = m.pointVelocity(b);
  setMassFromLength(n, excess);
  n.c = b + 0.5 * excess * e;
  n.f_slow.setZero();
  n.t_slow = 0;
  bodies.push_back(n);
  adopt(c);
}

bool Root::grow(double dt) {
  if (!elongate(dt)) return false;
  GrowthCommand c = GrowthRules(opt_).decide(request(GrowthRequest::Kind::Mature, 0));
  c.growth_rate = u_g_;
  mature(c);
  return true;
}

void Root::jointDashpots(std::vector<JointDashpot>& out) const {
  const double zeta = opt_.joint_alpha;
  out.resize(bodies.size());
  for (std::size_t k = 1; k < bodies.size(); ++k) {
    const RootBody& a = bodies[k - 1];
    const RootBody& b = bodies[k];
    const double inv_m = a.inv_mass + b.inv_mass;
    const double inv_i = a.inv_inertia + b.inv_inertia;
    const double kb = torsionalStiffness(k);
    out[k].elongational = zeta > 0 ? 2 * zeta * std::sqrt(ke_ / inv_m) : 0.0;
    out[k].torsional = zeta > 0 ? 2 * zeta * std::sqrt(kb / inv_i) : 0.0;
  }
}

void Root::jointForces() {
  jointDashpots(dashpots_);
  exactAxes(axes_);
  jointForces(dashpots_, axes_);
}

void Root::exactAxes(std::vector<Eigen::Vector2d>& axes) const {
  axes.resize(bodies.size());
  for (std::size_t k = 0; k < bodies.size(); ++k) axes[k] = bodies[k].axis();
}

void Root::jointForces(const std::vector<JointDashpot>& dashpots,
                       const std::vector<Eigen::Vector2d>& axes) {
  for (RootBody& b : bodies) {
    b.f_joint.setZero();
    b.t_joint = 0;
  }
  if (rigid_) return;
  // Body k's start is on joint k, its end on joint k + 1.
  for (std::size_t k = 1; k < bodies.size(); ++k) {
    RootBody& a = bodies[k - 1];
    RootBody& b = bodies[k];
    const Eigen::Vector2d& axis_a = axes[k - 1];
    const Eigen::Vector2d& axis_b = axes[k];
    const Eigen::Vector2d p = a.c + 0.5 * a.length * axis_a, q = b.c - 0.5 * b.length * axis_b;
    const double ce = dashpots[k].elongational;
    const Eigen::Vector2d f = ke_ * (p - q) + ce * (a.pointVelocity(p) - b.pointVelocity(q));
    b.f_joint += f;
    b.t_joint += cross(q - b.c, f);
    a.f_joint -= f;
    a.t_joint -= cross(p - a.c, f);
    const double kb = torsionalStiffness(k);
    const double cb = dashpots[k].torsional;
    const double moment = kb * (a.alpha - b.alpha - rest[k]) + cb * (a.w - b.w);
    a.t_joint -= moment;
    b.t_joint += moment;
  }
}

namespace {

// Turns the unit vector e by the angle d: (cos, sin) of a small d from their
// series (to below a rounding of 1 for |d| < 1e-3), of a larger one from libm.
void turn(Eigen::Vector2d& e, double d) {
  double cd, sd;
  if (std::fabs(d) < 1e-3) {
    const double d2 = d * d;
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0));
    sd = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0)));
  } else {
    cd = std::cos(d);
    sd = std::sin(d);
  }
  e = Eigen::Vector2d(e.x() * cd - e.y() * sd, e.y() * cd + e.x() * sd);
}

}  // namespace

void Root::integrateJoints(double dt, int n) {
  const double h = dt / n;
  jointDashpots(dashpots_);
  // The axes from the angles once; each sub-step turns them with the angles
  // (docs/MODEL.md §6.6): a sine and cosine per body per sub-step were a
  // third of a grown root's step.
  exactAxes(axes_);
  jointForces(dashpots_, axes_);
  for (int s = 0; s < n; ++s) {
    for (std::size_t k = 0; k < bodies.size(); ++k) {
      RootBody& b = bodies[k];
      b.v += 0.5 * h * b.inv_mass * b.f_joint;
      b.w += 0.5 * h * b.inv_inertia * b.t_joint;
      b.c += h * b.v;
      const double turned = h * b.w;
      b.alpha += turned;
      turn(axes_[k], turned);
    }
    jointForces(dashpots_, axes_);
    for (RootBody& b : bodies) {
      b.v += 0.5 * h * b.inv_mass * b.f_joint;
      b.w += 0.5 * h * b.inv_inertia * b.t_joint;
    }
  }
}

void Root::kickSlow(double half_dt) {
  for (RootBody& b : bodies) {
    b.v += half_dt * b.inv_mass * b.f_slow;
    b.w += half_dt * b.inv_inertia * b.t_slow;
  }
}

void Root::setState(State s, const std::string& what) {
  if (s.bodies.size() < 2 || s.rest.size() != s.bodies.size() ||
      s.stiffness.size() != s.bodies.size())
    throw ConfigError(what + ": the root has " + std::to_string(s.bodies.size()) + " bodies, " +
                      std::to_string(s.rest.size()) + " rest angles and " +
                      std::to_string(s.stiffness.size()) +
                      " stiffnesses (expected a seed and at least one element, one of each per body)");
  if (rigid_ && s.bodies.size() != 2)
    throw ConfigError(what + ": a penetrometer bar has one element, the state has " +
                      std::to_string(s.bodies.size() - 1));
  bodies = std::move(s.bodies);
  rest = std::move(s.rest);
  stiffness_ = std::move(s.stiffness);
  u_g_ = s.growth_rate;
}

std::vector<Eigen::Vector2d> Root::shape() const {
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t k = 1; k < bodies.size(); ++k) pts.push_back(bodies[k].start());
  pts.push_back(tip());
  return pts;
}

double Root::minMass() const {
  const double l = opt_.meristem_mass_follows_length ? 0.0 : opt_.element_length;
  return opt_.mass_scale * spherolineMass(l, radius_, opt_.density);
}

double Root::jointOmega() const {
  if (rigid_) return 0.0;
  const JointModes w = jointModes(opt_, radius_, ke_);
  return std::sqrt(std::max(w.mature, w.cap));
}

double Root::jointStepBound() const {
  const double w = jointOmega();
  if (w == 0.0) return INFINITY;
  const double z = opt_.joint_alpha;
  return 2.0 / w * (std::sqrt(1.0 + z * z) - z);
}

StableStep Root::jointStep() const {
  StableStep s;
  s.omega_max = jointOmega();
  s.bound = jointStepBound();
  if (rigid_) {
    s.limited_by = "nothing (a rigid bar has no joints)";
    return s;
  }
  const JointModes w = jointModes(opt_, radius_, ke_);
  std::ostringstream os;
  if (w.mature >= w.cap)
    os << "the joints of a mature element (torsional K'_b = " << opt_.kb * opt_.kb_ratio
       << " N·m/rad on both ends, elongational K_e = " << ke_ << " N/m; mass "
       << opt_.mass_scale * spherolineMass(opt_.element_length, radius_, opt_.density) << " kg)";
  else
    os << "the meristem's joint (torsional K_b = " << opt_.kb << " N·m/rad, elongational K_e = "
       << ke_ << " N/m; lightest meristem mass " << minMass() << " kg)";
  s.limited_by = os.str();
  return s;
}

}  // namespace rhizodem
