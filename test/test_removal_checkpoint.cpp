// Checkpoint and restart of a removal–relaxation (rhizodem/io/checkpoint.h,
// RemovalCheckpoint): a small removal scene runs its 4 relaxations once in
// full, writing a checkpoint after relaxation 2; a fresh simulation built from
// the same lattice and resumed from the file runs the other two and must end
// with the same bits (particles, forces, neighbor list and springs) and the
// same rows. A checkpoint of another scene is refused naming the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/lattice.h"
#include "rhizodem/core/sedimentation.h"
#include "rhizodem/io/checkpoint.h"
#include "test_util.h"

namespace rhizodem {
namespace {

Scene removalScene(int removals) {
  Scene s;
  s.kind = SceneKind::Removal;
  s.particles.count = 200;
  s.particles.columns = 10;
  s.removal.removals = removals;
  return s;
}

Simulation fromLattice(const Scene& s) {
  Lattice lat = triangularLattice(s.particles);
  return Simulation(s, std::move(lat.particles), lat.box_width);
}

std::uint64_t mix(std::uint64_t h, const void* data, std::size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 0x100000001b3ull;
  return h;
}

// Every bit of the disks, their forces, the neighbor list and its springs.
std::uint64_t soilHash(const Simulation& sim) {
  const Particles& p = sim.particles();
  std::uint64_t h = test::stateHash(p);
  h = mix(h, p.f.data(), sizeof(double) * p.f.size());
  h = mix(h, p.torque.data(), sizeof(double) * p.torque.size());
  h = mix(h, p.radius.data(), sizeof(double) * p.radius.size());
  const NeighborList::State nl = sim.neighbors().state();  // the whole list
  h = mix(h, nl.nb.data(), sizeof(int) * nl.nb.size());
  h = mix(h, nl.hist.data(), sizeof(double) * nl.hist.size());
  h = mix(h, nl.wall_hist.data(), sizeof(double) * nl.wall_hist.size());
  return h;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("test_removal_checkpoint-" + std::to_string(::getpid()) + "-" + name))
      .string();
}

TEST(RemovalCheckpoint, AResumedRemovalEndsWithTheUninterruptedOnesBits) {
  const Scene scene = removalScene(4);
  const std::string path = tempPath("resume.ckpt");
  const std::string identity = runIdentity(fromLattice(scene));
  Simulation whole = fromLattice(scene);
  std::vector<int> points;
  const std::vector<RemovalRecord> full = removalRelaxation(
      whole, nullptr, nullptr, nullptr, [&](const RemovalPoint& pt) {
        points.push_back(pt.done());
        if (pt.done() == 2) writeRemovalCheckpoint(path, identity, {pt, 12.5, 0, {"v0"}, ""});
      });
  EXPECT_EQ(points, (std::vector<int>{0, 1, 2, 3, 4})) << "a point after the pour and each relaxation";

  const RemovalCheckpoint c = readRemovalCheckpoint(path, identity);
  EXPECT_EQ(c.point.done(), 2);
  EXPECT_EQ(c.point.removed.size(), 2u);
  EXPECT_EQ(c.point.rows.size(), 3u);
  EXPECT_EQ(c.wall_seconds, 12.5);
  ASSERT_FALSE(c.code_versions.empty());
  EXPECT_EQ(c.code_versions.front(), "v0");

  Simulation resumed = fromLattice(scene);
  std::vector<RemovalRecord> later;
  const std::vector<RemovalRecord> out = removalRelaxation(
      resumed, nullptr, [&](const RemovalRecord& r) { later.push_back(r); }, &c.point, {}, path);
  ASSERT_EQ(later.size(), 2u) << "only the rows after the checkpoint are new";
  EXPECT_EQ(later[0].removed, 3);
  ASSERT_EQ(out.size(), full.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(out[k].particles, full[k].particles);
    EXPECT_EQ(std::memcmp(&out[k].phi, &full[k].phi, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&out[k].settle_time, &full[k].settle_time, sizeof(double)), 0);
    EXPECT_EQ(out[k].layers, full[k].layers);
  }
  EXPECT_EQ(resumed.stepCount(), whole.stepCount());
  EXPECT_EQ(soilHash(resumed), soilHash(whole));
  EXPECT_EQ(resumed.scene().contact.mu, whole.scene().contact.mu);
  std::filesystem::remove(path);
}

TEST(RemovalCheckpoint, RefusesAnotherScenesCheckpointNamingTheKey) {
  const Scene scene = removalScene(2);
  const std::string path = tempPath("refuse.ckpt");
  Simulation sim = fromLattice(scene);
  const std::string identity = runIdentity(sim);
  RemovalCheckpoint saved;
  saved.point = RemovalPoint{{}, 7, {RemovalRecord{}}, sim.state()};
  writeRemovalCheckpoint(path, identity, saved);
  const std::string other = runIdentity(fromLattice(removalScene(3)));
  try {
    readRemovalCheckpoint(path, other);
    ADD_FAILURE() << "another scene's checkpoint was read";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("removal.removals"), std::string::npos) << e.what();
  }
  // A point that does not fit the scene: 3 relaxations done of 2.
  RemovalPoint bad{{0, 1, 2}, 7, std::vector<RemovalRecord>(4), sim.state()};
  Simulation fresh = fromLattice(scene);
  try {
    removalRelaxation(fresh, nullptr, nullptr, &bad, {}, path);
    ADD_FAILURE() << "a point beyond removal.removals was taken";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("removal.removals = 2"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rhizodem
