// Prepared soil samples on disk. A sample holds everything needed to continue
// the run bit-for-bit: positions, rotations, velocities, spins, the last
// forces and torques, every contact's tangential spring history, the step
// counter, δt, the box and the scene it was made with, the seed and the code
// version. Numbers are written as hexadecimal floats, so nothing is rounded.
//
// Format (text, see README "Sample file format"):
//   rhizodem-sample 1
//   <YAML header: code_version, seed, step, dt, box_width, particles, pairs, walls, scene>
//   --- data
//   particles N      then N lines: x y theta vx vy omega fx fy torque radius
//   pairs M          then M lines: i j history     (touching particle pairs)
//   walls K          then K lines: i wall history  (wall 0 floor, 1 left, 2 right)
//   checksum <16 hex digits: FNV-1a 64 of every data line above>
#pragma once

#include <cstdint>
#include <string>

#include "rhizodem/core/simulation.h"

namespace rhizodem {

struct SampleInfo {
  std::string code_version;
  std::uint64_t seed = 0;
  std::int64_t step = 0;
  double dt = 0;
  double box_width = 0;
  int particles = 0;
};

// Writes durably (replaceFileDurably: FILE.tmp, fsync, rename): an existing
// file is replaced only by a complete one, and a save that fails leaves it as
// it was (ConfigError naming the path and the system's reason).
void saveSample(const Simulation& sim, const std::string& path);

// Reads a sample and rebuilds the simulation exactly as it was saved.
// Missing, truncated or corrupt files raise ConfigError naming the file, the
// line and what was expected.
Simulation loadSample(const std::string& path, SampleInfo* info = nullptr);

}  // namespace rhizodem
