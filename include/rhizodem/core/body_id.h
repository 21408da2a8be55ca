// What a contact's other side is, as a type: a particle, a wall or a root
// body (the soil kernels' worst overlap, ForceStats::worst_j, and the root's).
#pragma once

#include <cstdint>
#include <string>

#include "rhizodem/core/neighbor_list.h"  // Wall

namespace rhizodem {

struct BodyId {
  enum class Kind : std::uint8_t { None, Particle, Wall, RootBody };
  Kind kind = Kind::None;
  int index = -1;  // particle index, Wall (kFloor, kLeftWall, kRightWall) or root body

  static BodyId particle(int i) { return {Kind::Particle, i}; }
  static BodyId wall(int w) { return {Kind::Wall, w}; }
  static BodyId rootBody(int b) { return {Kind::RootBody, b}; }
  // The checkpoint file's int32 (format 1): a particle its index, a wall
  // −1 − wall, a root body −100 − body, none INT32_MIN.
  std::int32_t code() const {
    switch (kind) {
      case Kind::Particle: return index;
      case Kind::Wall: return -1 - index;
      case Kind::RootBody: return -100 - index;
      case Kind::None: break;
    }
    return INT32_MIN;
  }
  static BodyId fromCode(std::int32_t c) {
    if (c == INT32_MIN) return {};
    if (c >= 0) return particle(c);
    return c <= -100 ? rootBody(-100 - c) : wall(-1 - c);
  }

  // "particle 7", "the floor", "the left wall", "the right wall", "root body 3", "nothing".
  std::string describe() const {
    switch (kind) {
      case Kind::Particle: return "particle " + std::to_string(index);
      case Kind::Wall:
        return index == kFloor ? "the floor" : index == kLeftWall ? "the left wall" : "the right wall";
      case Kind::RootBody: return "root body " + std::to_string(index);
      case Kind::None: break;
    }
    return "nothing";
  }

  bool operator==(const BodyId& o) const { return kind == o.kind && index == o.index; }
  bool operator!=(const BodyId& o) const { return !(*this == o); }
};

}  // namespace rhizodem
