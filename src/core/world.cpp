// The World's saved form (world.h: WorldState), which checkpoints hold.
#include "rhizodem/core/world.h"

#include <utility>

#include "rhizodem/core/errors.h"

namespace rhizodem {

WorldState World::save() const {
  WorldState s;
  s.step = step;
  s.x = particles.x;
  s.v = particles.v;
  s.f = particles.f;
  s.theta = particles.theta;
  s.omega = particles.omega;
  s.torque = particles.torque;
  s.neighbors = contacts.state();
  s.last = last;
  s.counters = counters;
  s.has_root = root.has_value();
  if (root) {
    s.root = root->state();
    s.coupling = root_contacts.state();
    s.root_stats = root_stats;
    s.cap = cap;
    s.fast_f = fast_f;
    s.fast_t = fast_t;
  }
  s.ledger = ledger.state();
  return s;
}

void World::restore(WorldState s, const std::string& what) {
  const Eigen::Index n = static_cast<Eigen::Index>(particles.size());
  if (s.x.cols() != n || s.v.cols() != n || s.f.cols() != n || s.theta.size() != n ||
      s.omega.size() != n || s.torque.size() != n)
    throw ConfigError(what + ": the state holds " + std::to_string(s.x.cols()) +
                      " particles, this run has " + std::to_string(n));
  if (s.has_root != root.has_value())
    throw ConfigError(what + ": the state is of a run " + (s.has_root ? "with" : "without") +
                      " a root, this run has " + (root ? "one" : "none"));
  if (s.step < 0) throw ConfigError(what + ": negative step count " + std::to_string(s.step));
  if (root) {
    const bool sized = s.fast_f.cols() == 0 || (s.fast_f.cols() == n && s.fast_t.size() == n);
    if (!sized) throw ConfigError(what + ": the root's forces on the disks are not one per particle");
    const std::size_t bodies = s.root.bodies.size();
    root->setState(std::move(s.root), what);
    root_contacts.setState(std::move(s.coupling), bodies, particles.size(), what);
    root_stats = s.root_stats;
    cap = s.cap;
    fast_f = std::move(s.fast_f);
    fast_t = std::move(s.fast_t);
  }
  contacts.setState(std::move(s.neighbors), particles.size(), what);
  step = s.step;
  particles.x = std::move(s.x);
  particles.v = std::move(s.v);
  particles.f = std::move(s.f);
  particles.theta = std::move(s.theta);
  particles.omega = std::move(s.omega);
  particles.torque = std::move(s.torque);
  last = s.last;
  counters = s.counters;
  ledger.setState(s.ledger);
}

}  // namespace rhizodem
