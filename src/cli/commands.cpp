#include "commands.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "args.h"
#include "progress.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/core/lattice.h"
#include "rhizodem/core/packing.h"
#include "rhizodem/core/sedimentation.h"
#include "rhizodem/io/checkpoint.h"
#include "rhizodem/io/sample_file.h"
#include "rhizodem/io/scene_yaml.h"
#include "rhizodem/io/version.h"

namespace rhizodem::cli {
namespace {

std::string sampleSummary(const Simulation& sim) {
  const Particles& p = sim.particles();
  const Diagnostics d = sim.diagnostics();
  const RemovalRecord pk = measurePacking(sim, 0);
  std::ostringstream os;
  os.precision(6);
  os << "particles: " << p.size() << "\n"
     << "r_min: " << p.minRadius() << "  # m\n"
     << "r_max: " << p.maxRadius() << "  # m\n"
     << "mean_diameter: " << p.meanDiameter() << "  # m\n"
     << "mean_mass: " << p.meanMass() << "  # kg per unit thickness\n"
     << "box_width: " << sim.boxWidth() << "  # m\n"
     << "surface_height: " << surfaceHeight(p) << "  # m\n"
     << "effects: [" << sim.scene().effects.describe() << "]\n"
     << "dt: " << sim.dt() << "  # s (stable bound " << sim.stableStep().bound << " s)\n"
     << "step: " << sim.stepCount() << "\n"
     << "time: " << sim.time() << "  # s\n"
     << "relaxation_time_tg: " << sim.relaxationTime() << "  # s, sqrt(<d>/g)\n"
     << "kinetic_energy: " << d.kinetic_energy << "  # J\n"
     << "mean_speed_ratio: " << d.mean_speed_ratio << "  # <|v|>/sqrt(g<d>)\n"
     << "max_overlap_ratio: " << d.max_overlap_ratio << "  # / R_min\n"
     << "contacts: " << d.contacts << "\n"
     << "wall_contacts: " << d.wall_contacts << "\n"
     << "coordination: " << d.coordination << "\n"
     << "packing_fraction: " << pk.phi << "  # window " << sim.scene().diagnostics.window_margin_d
     << " <d> from walls, floor and surface\n"
     << "layer_packing_fractions: [";
  for (std::size_t k = 0; k < pk.layers.size(); ++k) os << (k ? ", " : "") << pk.layers[k];
  os << "]  # bottom to top\n"
     << "neighbor_builds: " << d.neighbor_builds << "\n"
     << "code_version: " << codeVersion() << "\n";
  return os.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out || !(out << text)) throw ConfigError("cannot write '" + path + "'");
}

}  // namespace

std::string usage() {
  return "usage: rhizodem_cli <command> ...\n"
         "  prepare SCENE.yaml -o FILE [--set particles.seed=2,...] [--resume | --overwrite] [--quiet]\n"
         "                                           prepare a sample (sediment or removal scene);\n"
         "                                           a removal scene checkpoints to FILE.ckpt after\n"
         "                                           every relaxation, --resume goes on from it;\n"
         "                                           FILE (or its checkpoint) already there is\n"
         "                                           refused without --resume or --overwrite\n"
         "  removal SCENE.yaml -o PHI.csv [--sample FILE] [--checkpoint CKPT [--resume]] [--overwrite]\n"
         "            [--set KEY=V,...] [--quiet]\n"
         "                                           removal-relaxation: phi(N*) to CSV (outputs\n"
         "                                           or CKPT already there: as prepare)\n"
         "  summary FILE                             print a sample's summary\n"
         "  defaults                                 print every scene key at this build's default\n"
         "  check SCENE.yaml [--set K=V,... | --sets FILE]\n"
         "                                           does the scene load with these overrides (keys,\n"
         "                                           ranges)? runs nothing; FILE: one K=V,... list per\n"
         "                                           line; prints ok or refused: WHY per list, exit 2\n"
         "                                           if one is refused\n"
         "  grow SCENE.yaml --sample FILE -o OUTDIR [--set root.kb=0.1,root.max_depth=0.01] [--quiet]\n"
         "            [--snapshots N] [--checkpoint-every S] [--resume | --overwrite]\n"
         "                                           grow a root (or push a penetrometer) through a sample;\n"
         "                                           --snapshots N: particles, contacts (with their\n"
         "                                           force parts) and root every N steps to OUTDIR/snapshots/;\n"
         "                                           --checkpoint-every S: checkpoint to OUTDIR/checkpoint.bin\n"
         "                                           every S wall seconds and on SIGTERM/SIGUSR1 (then exit 75);\n"
         "                                           --resume continues from it; a run's outputs\n"
         "                                           already in OUTDIR are refused without one of\n"
         "                                           --resume or --overwrite (replaces them)\n"
         "  bench-run --scene SCENE.yaml (--lattice TXT --width W | --sample FILE)\n"
         "            --steps S [--dt DT] [--settle] [--strips] [--save FILE] [--export-lammps DATA]\n"
         "            [--root GROW.yaml [--effects E1,E2,...] [--depth M]]\n"
         "                                           time S steps, print one JSON line; with\n"
         "                                           --root, of the sample's disks under the\n"
         "                                           effects E (default: the grow scene's) with\n"
         "                                           the root grown M (0.003) m deep first;\n"
         "                                           --strips renumbers the disks in strips\n"
         "                                           (Simulation::sortIntoStrips) before saving\n"
         "  bench-ab --samples A[:strips],B[:strips],... [--dt DT] [--chunk K | --work P] [--rounds R]\n"
         "                                           step the beds in turn in one process, K (48)\n"
         "                                           steps each per round (or P / N steps: about\n"
         "                                           P particle-steps), R (25) rounds, at DT\n"
         "                                           (3e-7 s), springs released; :strips\n"
         "                                           renumbers a bed first;\n"
         "                                           one JSON line per bed: ns per particle-step\n";
}

int prepare(const Args& args) {
  const Parsed a = parse(args, {"out", "set"}, {"quiet", "resume", "overwrite"}, 1, "prepare");
  if (!a.has("out")) throw ConfigError("prepare: -o FILE is required");
  const Replacing replace = replacing(a, "prepare");
  const Scene scene = loadScene(a.pos[0], a.overrides());
  checkWritable(a.get("out"), "-o");
  const std::string out = a.get("out");
  const bool removal_scene = scene.kind == SceneKind::Removal;
  refuseToReplace(replace, "prepare", "preparation", removal_scene ? out + ".ckpt" : "",
                  removal_scene ? std::vector<std::string>{out, out + ".phi.csv"}
                                : std::vector<std::string>{out});
  if (removal_scene) {
    Args r = {a.pos[0], "-o", out + ".phi.csv", "--sample", out, "--checkpoint", out + ".ckpt"};
    if (a.has("set")) r.insert(r.end(), {"--set", a.get("set")});
    r.push_back(replace.resume ? "--resume" : "--overwrite");  // checked above
    if (a.has("quiet")) r.push_back("--quiet");
    return removal(r);
  }
  if (a.has("resume"))
    std::fprintf(stderr, "[prepare] --resume: a sediment scene has no checkpoint; preparing it\n");
  ProgressLine progress(a.has("quiet"));
  const auto t0 = std::chrono::steady_clock::now();
  std::fprintf(stderr, "[prepare] %s%s%s: %d disks, effects [%s]\n", a.pos[0].c_str(),
               a.has("set") ? " --set " : "", a.get("set").c_str(), scene.particles.count,
               scene.effects.describe().c_str());
  Simulation sim = sediment(scene, std::ref(progress));
  progress.finish();
  saveSample(sim, a.get("out"));
  const std::string sum = sampleSummary(sim);
  writeText(a.get("out") + ".summary.yaml", sum);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("# sample %s (%.1f s wall, %lld steps)\n%s", a.get("out").c_str(), wall,
              static_cast<long long>(sim.stepCount()), sum.c_str());
  std::printf("# summary saved to %s.summary.yaml\n", a.get("out").c_str());
  return 0;
}

namespace {

void writeRow(std::ostream& csv, const RemovalRecord& r) {
  csv << r.removed << "," << r.particles << "," << r.phi << "," << r.settle_time;
  for (double l : r.layers) csv << "," << l;
  csv << "\n" << std::flush;
}

}  // namespace

int removal(const Args& args) {
  const Parsed a =
      parse(args, {"out", "sample", "checkpoint", "set"}, {"quiet", "resume", "overwrite"}, 1,
            "removal");
  if (!a.has("out")) throw ConfigError("removal: -o PHI.csv is required");
  const Replacing replace = replacing(a, "removal");
  if (a.has("resume") && !a.has("checkpoint"))
    throw ConfigError("removal: --resume needs --checkpoint CKPT (the file to go on from)");
  const Scene scene = loadScene(a.pos[0], a.overrides());
  if (scene.kind != SceneKind::Removal)
    throw ConfigError(a.pos[0] + ": scene = " + sceneKindName(scene.kind) +
                      ", the removal command needs scene: removal");
  Lattice lat = triangularLattice(scene.particles);
  Simulation sim(scene, std::move(lat.particles),
                 scene.box.width > 0 ? scene.box.width : lat.box_width);
  const std::string ckpt = a.get("checkpoint");
  if (a.has("sample")) checkWritable(a.get("sample"), "--sample");
  if (!ckpt.empty()) checkWritable(ckpt, "--checkpoint");
  std::vector<std::string> outputs = {a.get("out")};
  if (a.has("sample")) outputs.push_back(a.get("sample"));
  refuseToReplace(replace, "removal", "removal-relaxation", ckpt, outputs);
  const std::string identity = ckpt.empty() ? "" : runIdentity(sim);
  RemovalCheckpoint from;
  const bool resumed = a.has("resume") && std::filesystem::exists(ckpt);
  if (resumed) {
    from = readRemovalCheckpoint(ckpt, identity);
    std::fprintf(stderr, "[removal] resuming after relaxation %d of %d from %s (written by %s)\n",
                 from.point.done(), scene.removal.removals, ckpt.c_str(), from.written_by.c_str());
  } else if (a.has("resume")) {
    std::fprintf(stderr, "[removal] --resume: no checkpoint %s, starting the protocol\n", ckpt.c_str());
  }
  // The rows up to the checkpoint come from it: the file holds each row once.
  std::ofstream csv(a.get("out"));
  if (!csv) throw ConfigError("cannot write '" + a.get("out") + "'");
  csv << "# removal-relaxation, scene " << a.pos[0] << ", code " << codeVersion() << "\n";
  csv << "removed,particles,phi,settle_time";
  for (int k = 0; k < scene.diagnostics.layers; ++k) csv << ",phi_layer" << k;
  csv << "\n";
  if (resumed)
    for (const RemovalRecord& r : from.point.rows) writeRow(csv, r);
  ProgressLine progress(a.has("quiet"));
  const auto t0 = std::chrono::steady_clock::now();
  const auto checkpoint = [&](const RemovalPoint& pt) {
    RemovalCheckpoint c;
    c.point = pt;
    c.wall_seconds = from.wall_seconds +
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.restarts = resumed ? from.restarts + 1 : 0;
    c.code_versions = from.code_versions;
    writeRemovalCheckpoint(ckpt, identity, c);
  };
  removalRelaxation(sim, std::ref(progress), [&](const RemovalRecord& r) { writeRow(csv, r); },
                    resumed ? &from.point : nullptr,
                    ckpt.empty() ? std::function<void(const RemovalPoint&)>() : checkpoint,
                    "checkpoint '" + ckpt + "'");
  progress.finish();
  if (a.has("sample")) saveSample(sim, a.get("sample"));
  if (!ckpt.empty()) std::filesystem::remove(ckpt);  // the sample and the CSV hold the result
  std::printf("# phi(N*) written to %s\n%s", a.get("out").c_str(), sampleSummary(sim).c_str());
  return 0;
}

int defaults(const Args& args) {
  parse(args, {}, {}, 0, "defaults");
  std::printf("# every scene key at the defaults of this build (%s)\n%s", codeVersion(),
              sceneToYaml(Scene()).c_str());
  return 0;
}

int summary(const Args& args) {
  const Parsed a = parse(args, {}, {}, 1, "summary");
  SampleInfo info;
  const Simulation sim = loadSample(a.pos[0], &info);
  std::printf("# sample %s (made by %s, seed %llu)\n%s", a.pos[0].c_str(),
              info.code_version.c_str(), static_cast<unsigned long long>(info.seed),
              sampleSummary(sim).c_str());
  return 0;
}

}  // namespace rhizodem::cli
