#include "rhizodem/core/root_coupling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "contact_force.h"
#include "contact_record_of.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/core/geometry.h"
#include "rhizodem/core/neighbor_list.h"

namespace rhizodem {
namespace {

// Velocity of the root material at parameter t of body b: rigid motion plus,
// on the meristem (of axis `cap_axis`), the growth field (base fixed, free
// end at u_g; docs/MODEL.md §6.4).
Eigen::Vector2d rootPointVelocity(const Root& root, std::size_t b, const Eigen::Vector2d& p,
                                  double t, const Eigen::Vector2d& cap_axis) {
  const RootBody& body = root.bodies[b];
  Eigen::Vector2d v = body.pointVelocity(p);
  if (b == root.meristemIndex()) v += t * root.growthRate() * cap_axis;
  return v;
}

Eigen::Vector2d rootPointVelocity(const Root& root, std::size_t b, const Eigen::Vector2d& p,
                                  double t) {
  return rootPointVelocity(root, b, p, t, root.bodies[b].axis());
}

// A contact of a root body with a wall, another body or a disk (the sum of
// the inverse masses), as the law sees it: overlap, normal from the other
// side, velocity of the body's surface against the other side's; √m_eff only
// with damping. A disk's caller adds its spin, lever arm, μ and spring.
detail::ContactInput bodyContact(double overlap, const Eigen::Vector2d& n,
                                 const Eigen::Vector2d& dv, bool damp, double inv_mass_sum) {
  detail::ContactInput in;
  in.overlap = overlap;
  in.nx = n.x();
  in.ny = n.y();
  in.dvx = dv.x();
  in.dvy = dv.y();
  if (damp) in.sqrt_meff = detail::sqrtEffectiveMass(inv_mass_sum);
  return in;
}

// Two non-adjacent root bodies: closest points pi, pj of their axes, the unit
// normal from j to i and the gap of the two capsules of radius rr. False when
// they do not overlap (or their axes meet, where the normal is undefined).
struct SelfOverlap {
  Eigen::Vector2d pi, pj, n;
  double gap;
};

// The bodies' end points are ai, ei and aj, ej.
bool selfOverlap(const RootBody& bi, const RootBody& bj, const Eigen::Vector2d& ai,
                 const Eigen::Vector2d& ei, const Eigen::Vector2d& aj, const Eigen::Vector2d& ej,
                 double rr, SelfOverlap& o) {
  const double reach = 2 * rr + 0.5 * (bi.length + bj.length);
  if ((bi.c - bj.c).squaredNorm() >= reach * reach) return false;
  double si, tj;
  closestSegmentSegment(ai, ei, aj, ej, si, tj);
  o.pi = ai + si * (ei - ai);
  o.pj = aj + tj * (ej - aj);
  const double dist = (o.pi - o.pj).norm();
  o.gap = dist - 2 * rr;
  if (o.gap >= 0.0 || dist == 0.0) return false;
  o.n = (o.pi - o.pj) / dist;
  return true;
}

}  // namespace

void RootCoupling::configure(const ContactCoefficients& c, EffectSet effects, double gap_shrink,
                             double mu_cap, double mu_mature, double skin,
                             Eigen::Vector2d gravity) {
  coef_ = c;
  shrink_ = gap_shrink;
  mu_cap_ = mu_cap;
  mu_mature_ = mu_mature;
  skin_ = skin;
  gravity_ = effects.has(Effect::RootGravity) ? gravity : Eigen::Vector2d::Zero();
  self_contact_ = effects.has(Effect::RootSelfContact);
  const bool d = effects.has(Effect::Damping), f = effects.has(Effect::Friction);
  damping_ = d;
  friction_ = f;
  particle_kernel_ = d ? (f ? &RootCoupling::particleContacts<true, true>
                            : &RootCoupling::particleContacts<true, false>)
                       : (f ? &RootCoupling::particleContacts<false, true>
                            : &RootCoupling::particleContacts<false, false>);
  wall_kernel_ = d ? (self_contact_ ? &RootCoupling::wallAndSelfContacts<true, true>
                                   : &RootCoupling::wallAndSelfContacts<true, false>)
                   : (self_contact_ ? &RootCoupling::wallAndSelfContacts<false, true>
                                    : &RootCoupling::wallAndSelfContacts<false, false>);
  start_kernel_ = effects.has(Effect::RootGravity) ? &RootCoupling::startForces<true>
                                                   : &RootCoupling::startForces<false>;
  body_.clear();
  part_.clear();
  listed_.clear();
  hist_.clear();
  hist_trial_.clear();
  ref_a_.clear();
  ref_b_.clear();
}

void RootCoupling::update(const Root& root, const Particles& p, const NeighborList& soil,
                          bool soil_rebuilt) {
  bool rebuild = soil_rebuilt || ref_a_.size() != root.bodies.size();
  const double lim = 0.25 * skin_ * skin_;
  for (std::size_t b = 0; !rebuild && b < root.bodies.size(); ++b) {
    Eigen::Vector2d a, e;
    root.bodies[b].ends(a, e);
    rebuild = (a - ref_a_[b]).squaredNorm() > lim || (e - ref_b_[b]).squaredNorm() > lim;
  }
  if (rebuild) build(root, p, soil);
}

void RootCoupling::build(const Root& root, const Particles& p, const NeighborList& soil) {
  const CellGrid& grid = soil.grid();
  if (grid.size() != p.size())
    throw std::logic_error("RootCoupling::build: the soil's cell grid holds " +
                           std::to_string(grid.size()) + " particles, not " +
                           std::to_string(p.size()));
  const double rr = root.radius();
  const double rmax = p.size() ? p.maxRadius() : 0.0;
  Eigen::Vector2d lo = root.bodies[0].c, hi = lo;
  ref_a_.clear();
  ref_b_.clear();
  for (const RootBody& b : root.bodies) {
    ref_a_.push_back(b.start());
    ref_b_.push_back(b.end());
    lo = lo.cwiseMin(ref_a_.back()).cwiseMin(ref_b_.back());
    hi = hi.cwiseMax(ref_a_.back()).cwiseMax(ref_b_.back());
  }
  const double margin = rr + rmax + skin_;
  lo.array() -= margin;
  hi.array() += margin;

  // The pairs within reach of each body, from the cells around it: a
  // particle is binned where it was at the soil list's last build, at most
  // `drift` from where it is now. The look-up box is a little larger than
  // reach + drift, so that rounding in the exact test cannot matter.
  const double reach_max = rmax - shrink_ + rr + skin_;
  const double pad = 1.000001 * (reach_max + soil.maxDisplacement(p));
  found_.clear();
  for (std::size_t b = 0; b < root.bodies.size(); ++b) {
    const Eigen::Vector2d a = ref_a_[b], e = ref_b_[b];
    int col0, col1, row0, row1;
    grid.cellRange(a.cwiseMin(e).array() - pad, a.cwiseMax(e).array() + pad, col0, col1, row0,
                   row1);
    for (int row = row0; row <= row1; ++row)
      for (int col = col0; col <= col1; ++col) {
        const int c = row * grid.cols() + col;
        for (const int* k = grid.begin(c); k != grid.end(c); ++k) {
          const int i = *k;
          const Eigen::Vector2d x = p.x.col(i);
          if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) continue;
          const double reach = p.radius[i] - shrink_ + rr + skin_;
          const double t = closestOnSegment(a, e, x);
          const Eigen::Vector2d q = a + t * (e - a);
          if ((x - q).squaredNorm() >= reach * reach) continue;
          found_.push_back(static_cast<std::uint64_t>(i) << 32 | b);
        }
      }
  }
  std::sort(found_.begin(), found_.end());

  // The new list in (particle, body) order, carrying the springs of pairs
  // that were listed before (docs/MODEL.md §4.3).
  std::vector<int> old_body, old_part;
  std::vector<double> old_hist;
  old_body.swap(body_);
  old_part.swap(part_);
  old_hist.swap(hist_);
  listed_.clear();
  std::size_t o = 0;  // merge cursor: both lists are sorted by (particle, body)
  for (const std::uint64_t key : found_) {
    const int i = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    double h = 0.0;
    while (o < old_part.size() &&
           (old_part[o] < i || (old_part[o] == i && old_body[o] < b)))
      ++o;
    if (o < old_part.size() && old_part[o] == i && old_body[o] == b) h = old_hist[o];
    if (listed_.empty() || listed_.back() != i) listed_.push_back(i);
    part_.push_back(i);
    body_.push_back(b);
    hist_.push_back(h);
  }
  hist_trial_ = hist_;
}

void RootCoupling::setState(State s, std::size_t bodies, std::size_t particles,
                            const std::string& what) {
  const auto fail = [&](const std::string& why) {
    throw ConfigError(what + ": the root's pair list " + why);
  };
  if (s.part.size() != s.body.size() || s.hist.size() != s.body.size())
    fail("has arrays of different lengths");
  for (std::size_t k = 0; k < s.body.size(); ++k)
    if (s.body[k] < 0 || s.body[k] >= static_cast<int>(bodies) || s.part[k] < 0 ||
        s.part[k] >= static_cast<int>(particles))
      fail("entry " + std::to_string(k) + " names a body or particle out of range");
  for (int i : s.listed)
    if (i < 0 || i >= static_cast<int>(particles)) fail("lists a particle out of range");
  if (s.ref_a.size() != s.ref_b.size() || s.ref_a.size() > bodies)
    fail("has " + std::to_string(s.ref_a.size()) + " reference points for " +
         std::to_string(bodies) + " bodies");
  body_ = std::move(s.body);
  part_ = std::move(s.part);
  listed_ = std::move(s.listed);
  hist_ = std::move(s.hist);
  hist_trial_ = hist_;
  ref_a_ = std::move(s.ref_a);
  ref_b_ = std::move(s.ref_b);
}

RootForceStats RootCoupling::forces(Root& root, const Particles& p, Eigen::Matrix2Xd& f,
                                    Eigen::VectorXd& torque) {
  RootForceStats s;
  // Each body's end points once for the pass, not once per pair or cap.
  body_start_.resize(root.bodies.size());
  body_end_.resize(root.bodies.size());
  for (std::size_t b = 0; b < root.bodies.size(); ++b)
    root.bodies[b].ends(body_start_[b], body_end_[b]);
  (this->*start_kernel_)(root);
  (this->*particle_kernel_)(root, p, f, torque, s);
  (this->*wall_kernel_)(root, s);
  return s;
}

// The kernels' geometry and law once more, reading only (report()).
void RootCoupling::report(const Root& root, const Particles& p, bool pass,
                          std::vector<ContactRecord>& out) const {
  const double rr = root.radius(), w = coef_.box_width;
  const std::size_t cap = root.meristemIndex();
  for (std::size_t k = 0; k < part_.size(); ++k) {
    const int i = part_[k];
    const std::size_t b = static_cast<std::size_t>(body_[k]);
    const RootBody& body = root.bodies[b];
    const Eigen::Vector2d a = body.start(), e = body.end();
    const Eigen::Vector2d x = p.x.col(i);
    const double t = closestOnSegment(a, e, x);
    const Eigen::Vector2d q = a + t * (e - a);
    const Eigen::Vector2d d = x - q;
    const double rp = p.radius[i] - shrink_;
    const double dist = d.norm();
    const double gap = dist - rp - rr;
    if (gap >= 0.0) continue;
    const Eigen::Vector2d n = d / dist;
    const Eigen::Vector2d c = q + rr * n;
    const Eigen::Vector2d dv = p.v.col(i) - rootPointVelocity(root, b, c, t);
    const double mu = b == cap ? mu_cap_ : mu_mature_;
    detail::ContactInput in = bodyContact(-gap, n, dv, damping_, p.inv_mass[i] + body.inv_mass);
    in.ri = rp;
    in.wi = p.omega[i];
    in.mu = mu;
    in.hist = hist_[k];
    const detail::ContactForce f = detail::reportLaw(pass, damping_, friction_, in, coef_);
    out.push_back(detail::recordOf(ContactKind::Root, i, static_cast<int>(b), f, n, x, q,
                                   q + (rr + 0.5 * gap) * n));
  }
  for (std::size_t b = 1; b < root.bodies.size(); ++b) {
    const RootBody& body = root.bodies[b];
    if (body.inv_mass == 0.0) continue;
    for (const Eigen::Vector2d& pt : {body.start(), body.end()}) {
      const double gaps[3] = {pt.y() - rr, pt.x() - rr, w - pt.x() - rr};
      const Eigen::Vector2d normals[3] = {{0, 1}, {1, 0}, {-1, 0}};
      for (int wall = 0; wall < 3; ++wall) {
        if (!(gaps[wall] < 0.0)) continue;
        const Eigen::Vector2d& n = normals[wall];
        const Eigen::Vector2d dv = body.pointVelocity(pt - rr * n);
        const detail::ContactInput in = bodyContact(-gaps[wall], n, dv, damping_, body.inv_mass);
        const detail::ContactForce f = detail::reportLaw(pass, damping_, false, in, coef_);
        out.push_back(detail::recordOf(ContactKind::RootWall, static_cast<int>(b), wall, f, n, pt,
                                       pt - (rr + gaps[wall]) * n,
                                       pt - (rr + 0.5 * gaps[wall]) * n));
      }
    }
  }
  if (!self_contact_) return;
  for (std::size_t i = 0; i < root.bodies.size(); ++i)
    for (std::size_t j = i + 2; j < root.bodies.size(); ++j) {
      const RootBody& bi = root.bodies[i];
      const RootBody& bj = root.bodies[j];
      SelfOverlap o;
      if (!selfOverlap(bi, bj, bi.start(), bi.end(), bj.start(), bj.end(), rr, o)) continue;
      const Eigen::Vector2d &pi = o.pi, &pj = o.pj, &n = o.n;
      const double gap = o.gap;
      const Eigen::Vector2d dv = bi.pointVelocity(pi - rr * n) - bj.pointVelocity(pj + rr * n);
      const detail::ContactInput in = bodyContact(-gap, n, dv, damping_, bi.inv_mass + bj.inv_mass);
      const detail::ContactForce f = detail::reportLaw(pass, damping_, false, in, coef_);
      out.push_back(detail::recordOf(ContactKind::RootSelf, static_cast<int>(i),
                                     static_cast<int>(j), f, n, pi, pj, 0.5 * (pi + pj)));
    }
}

template <bool Damp, bool Fric>
void RootCoupling::particleContacts(Root& root, const Particles& p, Eigen::Matrix2Xd& f_out,
                                    Eigen::VectorXd& torque, RootForceStats& s) {
  const double rr = root.radius();
  const std::size_t cap = root.meristemIndex();
  const Eigen::Vector2d cap_axis = root.meristem().axis();
  for (std::size_t k = 0; k < part_.size(); ++k) {
    const int i = part_[k];
    const std::size_t b = static_cast<std::size_t>(body_[k]);
    RootBody& body = root.bodies[b];
    const Eigen::Vector2d a = body_start_[b], e = body_end_[b];
    const Eigen::Vector2d x = p.x.col(i);
    const double t = closestOnSegment(a, e, x);
    const Eigen::Vector2d q = a + t * (e - a);
    const Eigen::Vector2d d = x - q;
    const double rp = p.radius[i] - shrink_;
    const double dist = d.norm();
    const double gap = dist - rp - rr;
    if (gap >= 0.0) {
      if constexpr (Fric) hist_trial_[k] = 0.0;
      continue;
    }
    if (gap < s.min_gap) {
      s.min_gap = gap;
      s.worst_body = static_cast<int>(b);
      s.worst_other = BodyId::particle(i);
    }
    const Eigen::Vector2d n = d / dist;  // from the root to the particle
    const Eigen::Vector2d c = q + rr * n;  // contact point on the root surface
    const Eigen::Vector2d dv = p.v.col(i) - rootPointVelocity(root, b, c, t, cap_axis);
    const double mu = b == cap ? mu_cap_ : mu_mature_;
    detail::ContactInput in = bodyContact(-gap, n, dv, Damp, p.inv_mass[i] + body.inv_mass);
    in.ri = rp;
    in.wi = p.omega[i];
    in.mu = mu;
    if constexpr (Fric) in.hist = hist_[k];
    const detail::ContactForce law =
        detail::contactLaw<Damp, Fric, false, detail::BodyArithmetic>(in, coef_);
    const double fn = law.fn, ft = law.ft;
    if constexpr (Fric) hist_trial_[k] = law.hist;
    const Eigen::Vector2d f = fn * n + ft * perp(n);  // on the particle
    f_out.col(i) += f;
    if constexpr (Fric) torque[i] -= rp * ft;
    body.f_slow -= f;
    body.t_slow -= cross(c - body.c, f);
    ++s.particle_contacts;
    if (b == cap) {
      s.cap_force -= f;
      ++s.cap_contacts;
    }
  }
}

template <bool Gravity>
void RootCoupling::startForces(Root& root) const {
  for (RootBody& b : root.bodies) {
    if constexpr (Gravity)
      b.f_slow = b.inv_mass > 0 ? Eigen::Vector2d(b.mass * gravity_) : Eigen::Vector2d::Zero();
    else
      b.f_slow.setZero();
    b.t_slow = 0;
  }
}

template <bool Damp, bool Self>
void RootCoupling::wallAndSelfContacts(Root& root, RootForceStats& s) {
  const double rr = root.radius(), w = coef_.box_width;
  const auto push = [&](std::size_t b, const Eigen::Vector2d& pt, const Eigen::Vector2d& n,
                        double gap, double inv_m_other, const Eigen::Vector2d& v_other,
                        BodyId other) {
    RootBody& body = root.bodies[b];
    if (gap < s.min_gap) {
      s.min_gap = gap;
      s.worst_body = static_cast<int>(b);
      s.worst_other = other;
    }
    const Eigen::Vector2d c = pt - rr * n;
    const Eigen::Vector2d dv = body.pointVelocity(c) - v_other;
    const double fn = detail::contactLaw<Damp, false, false, detail::BodyArithmetic>(
                          bodyContact(-gap, n, dv, Damp, body.inv_mass + inv_m_other), coef_)
                          .fn;
    const Eigen::Vector2d f = fn * n;
    body.f_slow += f;
    body.t_slow += cross(c - body.c, f);
    return f;
  };
  // Walls: the two end caps of every movable body, frictionless.
  for (std::size_t b = 1; b < root.bodies.size(); ++b) {
    if (root.bodies[b].inv_mass == 0.0) continue;
    for (const Eigen::Vector2d& pt : {body_start_[b], body_end_[b]}) {
      const double gaps[3] = {pt.y() - rr, pt.x() - rr, w - pt.x() - rr};
      const Eigen::Vector2d normals[3] = {{0, 1}, {1, 0}, {-1, 0}};
      for (int wall = 0; wall < 3; ++wall)
        if (gaps[wall] < 0.0) {
          push(b, pt, normals[wall], gaps[wall], 0.0, Eigen::Vector2d::Zero(), BodyId::wall(wall));
          ++s.wall_contacts;
        }
    }
  }
  if constexpr (!Self) return;
  // Non-adjacent bodies (the seed included), frictionless.
  for (std::size_t i = 0; i < root.bodies.size(); ++i)
    for (std::size_t j = i + 2; j < root.bodies.size(); ++j) {
      const RootBody& bj = root.bodies[j];
      SelfOverlap o;
      if (!selfOverlap(root.bodies[i], bj, body_start_[i], body_end_[i], body_start_[j],
                       body_end_[j], rr, o))
        continue;
      const Eigen::Vector2d cj = o.pj + rr * o.n;
      const Eigen::Vector2d f =
          push(i, o.pi, o.n, o.gap, bj.inv_mass, bj.pointVelocity(cj), BodyId::rootBody(static_cast<int>(j)));
      root.bodies[j].f_slow -= f;
      root.bodies[j].t_slow -= cross(cj - bj.c, f);
      ++s.self_contacts;
    }
}

}  // namespace rhizodem
