// Checkpoints of a root run: the whole dynamic state of a grow (or
// penetrometer) run between two steps, so that a run restarted from it gives
// the same bits as the uninterrupted one. A restart builds the Simulation as
// the run did (loadSample, adoptRunScene, plantRoot and its answer), reads
// the checkpoint against that fresh simulation's identity, then restores its
// state (Simulation::restoreState) and the growth run's statistics
// (GrowthRun with `resume`).
//
// File (binary, little-endian, README "The checkpoint file"):
//   "RHZDCKPT"  magic (8 bytes)
//   u32 format version (kCheckpointFormat), u32 byte-order mark 0x01020304
//   str code version, u64 identity hash, str identity (see runIdentity)
//   the state: Simulation::State with its NeighborList, Root, RootCoupling
//   and EnergyLedger states, GrowthStats, the run's output file sizes,
//   wall and CPU seconds so far, the number of restarts, the code versions
//   that ran parts of the run
//   u64 FNV-1a 64 of every byte above
// (str: u64 length then the bytes; arrays: u64 count then the elements.)
// Written to FILE.tmp, flushed to disk (fsync), then renamed: an existing
// checkpoint is only ever replaced by a complete one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rhizodem/core/growth.h"
#include "rhizodem/core/sedimentation.h"
#include "rhizodem/core/simulation.h"

namespace rhizodem {

constexpr std::uint32_t kCheckpointFormat = 2;

// What a checkpoint must have been made by: the effective scene (every key,
// as sceneToYaml writes it, one `section.key: value` per line), the sample's
// state as loaded (particle count, box width and a hash of radii, masses,
// positions, rotations, velocities and spins), the contact coefficients, δt,
// the sub-step counts and the surface the seed was planted on. Call it on the
// freshly built simulation, before its first step.
std::string runIdentity(const Simulation& fresh);

// A file the run appends to (cap_force.csv, shape.csv) and its size at the
// checkpoint: a restart cuts it back to that size.
struct OutputMark {
  std::string name;
  std::uint64_t bytes = 0;
};

struct RunCheckpoint {
  Simulation::State state;
  GrowthStats growth;
  std::vector<OutputMark> outputs;
  double wall_seconds = 0, cpu_seconds = 0;  // of the run so far
  std::int32_t restarts = 0;                 // how often it was continued from a checkpoint
  // The builds that ran the run up to the checkpoint, each once, in order;
  // writeCheckpoint adds the writer's own (codeVersion()) if it is not the last.
  std::vector<std::string> code_versions;
  // Set by readCheckpoint: the build that wrote it.
  std::string written_by;
};

// Writes atomically; ConfigError naming the file on an I/O error.
void writeCheckpoint(const std::string& path, const std::string& identity, const RunCheckpoint& c);

// Reads a checkpoint written for `identity` (runIdentity of the run that
// restarts). ConfigError naming the file and what is wrong: not a
// checkpoint, another format version, truncated or corrupt (checksum), or
// made by another scene or sample (naming the first key that differs, with
// both values). A checkpoint of another build is read (`written_by` says
// which): the restart is then exact only if that build computes the same
// bits, which the caller must say.
RunCheckpoint readCheckpoint(const std::string& path, const std::string& identity);

// A removal–relaxation between two relaxations (`prepare` of a removal scene
// writes one after each): the same header, then the state, a "REMV" section
// with the point (the disks removed, one per relaxation done, the generator, the
// rows) and the run's wall seconds, restarts and code versions. `identity`
// is runIdentity of the simulation freshly built from the scene's lattice.
struct RemovalCheckpoint {
  RemovalPoint point;
  double wall_seconds = 0;
  std::int32_t restarts = 0;
  std::vector<std::string> code_versions;
  std::string written_by;  // set by readRemovalCheckpoint
};
void writeRemovalCheckpoint(const std::string& path, const std::string& identity,
                            const RemovalCheckpoint& c);
RemovalCheckpoint readRemovalCheckpoint(const std::string& path, const std::string& identity);

}  // namespace rhizodem
