// A reported contact as a ContactRecord (private to the core): what the
// contact reports (contact_report.cpp) and the root's report
// (RootCoupling::report) fill in the same way.
#pragma once

#include "contact_force.h"
#include "rhizodem/core/contact_record.h"
#include "rhizodem/core/eigen_abi.h"

namespace rhizodem {
namespace detail {

// The law's parts f, the unit normal n (from j towards i), the branch line
// a (i's side) – b (j's side) and the contact point; fc stays 0.
inline ContactRecord recordOf(ContactKind kind, int i, int j, const ContactForce& f,
                              const Eigen::Vector2d& n, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b, const Eigen::Vector2d& point) {
  ContactRecord r;
  r.kind = kind;
  r.i = i;
  r.j = j;
  r.fn = f.elastic;
  r.fd = f.damping;
  r.ft = f.ft;
  r.sliding = f.slide;
  r.nx = n.x();
  r.ny = n.y();
  r.ax = a.x();
  r.ay = a.y();
  r.bx = b.x();
  r.by = b.y();
  r.cx = point.x();
  r.cy = point.y();
  return r;
}

}  // namespace detail
}  // namespace rhizodem
