// grow: one root (or penetrometer) run through a prepared sample, written as
// CSV files: the effective scene, the cap-force series, the root's shape at every new element,
// the final particles and root, and a summary.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "args.h"
#include "commands.h"
#include "snapshots.h"
#include "rhizodem/core/contact_report.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth.h"
#include "rhizodem/io/cpu_time.h"
#include "rhizodem/io/sample_file.h"
#include "rhizodem/io/scene_yaml.h"
#include "rhizodem/io/version.h"

namespace rhizodem::cli {
namespace {

std::ofstream openCsv(const std::string& path, const std::string& header, int digits = 10) {
  std::ofstream out(path);
  if (!out) throw ConfigError("cannot write '" + path + "'");
  out.precision(digits);
  out << header << "\n";
  return out;
}

void writeFinalState(const Simulation& sim, const std::string& dir) {
  // Read off the state whether or not the last pass was recorded: the
  // touching pairs, elastic force and tangential spring (README.md).
  const ContactNetwork net = stateContactNetwork(sim);
  const auto mean_fn = meanNormalForce(sim, net);
  std::ofstream pf = openCsv(dir + "/particles.csv", "x,y,r,mean_fn");
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    pf << p.x(0, i) << "," << p.x(1, i) << "," << p.radius[i] << "," << mean_fn[i] << "\n";
  std::ofstream cf = openCsv(dir + "/contacts.csv", "i,j,fn,ft,cx,cy");
  for (const ContactRecord& c : net.contacts)
    if (c.kind == ContactKind::Pair && c.fn > 0.0)
      cf << c.i << "," << c.j << "," << c.fn << "," << c.ft << "," << c.cx << "," << c.cy << "\n";
  std::ofstream rf = openCsv(dir + "/root_final.csv", "body,ax,ay,bx,by,radius");
  const Root& r = sim.root();
  for (std::size_t b = 0; b < r.bodies.size(); ++b) {
    const Eigen::Vector2d a = r.bodies[b].start(), e = r.bodies[b].end();
    rf << b << "," << a.x() << "," << a.y() << "," << e.x() << "," << e.y() << "," << r.radius()
       << "\n";
  }
}

}  // namespace

int grow(const Args& args) {
  const Parsed a = parse(args, {"sample", "out", "set", "snapshots"}, {"quiet"}, 1, "grow");
  if (!a.has("sample") || !a.has("out"))
    throw ConfigError("grow: usage: grow SCENE.yaml --sample FILE -o OUTDIR [--set root.kb=0.1,…] [--snapshots N]\n" + usage());
  const std::string scene_path = a.pos[0], sample = a.get("sample"), out = a.get("out");
  const bool quiet = a.has("quiet");
  const Scene run = loadScene(scene_path, a.overrides());
  if (run.kind != SceneKind::Grow && run.kind != SceneKind::Penetrometer)
    throw ConfigError(scene_path + ": scene = " + sceneKindName(run.kind) +
                      ", the grow command needs scene: grow or scene: penetrometer");
  std::int64_t snapshot_every = 0;
  if (a.has("snapshots")) {
    const double n = a.num("snapshots", 0);
    const int rec = run.root.record_interval;
    if (!(n >= 1) || n != std::floor(n) || n > 1e15 || static_cast<std::int64_t>(n) % rec != 0)
      throw ConfigError("grow: --snapshots = '" + a.get("snapshots") +
                        "': must be a whole number of steps >= 1 and a multiple of the scene's "
                        "root.record_interval = " + std::to_string(rec));
    snapshot_every = static_cast<std::int64_t>(n);
  }
  Simulation sim = loadSample(sample);
  sim.adoptRunScene(run);
  // The snapshots' contacts carry the parts of their step's force pass
  // (recording only reads: the run is the same bit for bit).
  sim.setContactRecordInterval(snapshot_every);
  sim.addRoot(run.kind == SceneKind::Penetrometer);
  std::filesystem::create_directories(out);
  std::optional<SnapshotWriter> snapshots;
  if (snapshot_every > 0) {
    snapshots.emplace(out);
    snapshots->write(sim);  // step 0: the root planted
  }
  // The effective scene (file, overrides and defaults together), every key.
  std::ofstream(out + "/scene.yaml") << "# effective scene of " << scene_path << " with its overrides\n"
                                      << sceneToYaml(run);

  const double tg = sim.relaxationTime(), mg = sim.particles().meanMass() * sim.scene().gravity;
  const Root& root = sim.root();
  std::fprintf(stderr,
               "[grow] %s in %s: %s, d_root %.3g m, s %.3g, u_g %.4g m/s (tau/t_g %.3g), "
               "K_b %.3g N m, K'_b/K_b %.3g\n",
               scene_path.c_str(), sample.c_str(), sceneKindName(run.kind).c_str(),
               root.options().diameter, root.options().gap_ratio, root.growthRate(),
               sim.particles().meanDiameter() / root.growthRate() / tg, root.options().kb,
               root.options().kb_ratio);
  std::istringstream policy(sim.stepPolicy().describe());
  for (std::string line; std::getline(policy, line);) std::fprintf(stderr, "[grow] %s\n", line.c_str());
  if (sim.scene().time.unsafe)
    std::fprintf(stderr,
                 "[grow] time.unsafe: 1 - a given time.dt or root.substeps may exceed %.2g x its "
                 "bound (dt/bound %.3g, joint step/joint bound %.3g)\n",
                 kSafeStepFraction, sim.dt() / sim.stableStep().bound,
                 sim.dt() / sim.rootSubsteps() / sim.jointStepBound());

  // Every double of the cap force to the last bit (17 digits), so the ROS
  // graph's bag can be compared with it exactly.
  std::ofstream cap = openCsv(out + "/cap_force.csv",
                              "step,time,time_tg,force_mg,axial,fx,fy,contacts,tip_x,tip_y,depth,elements",
                              17);
  std::ofstream shape = openCsv(out + "/shape.csv", "step,joint,x,y");
  RootObserver obs;
  obs.on_cap = [&](const CapForce& c) {
    cap << c.step << "," << c.time << "," << c.time / tg << "," << c.axial / mg << "," << c.axial
        << "," << c.force.x() << "," << c.force.y() << "," << c.contacts << "," << c.tip.x() << ","
        << c.tip.y() << "," << c.depth << "," << c.elements << "\n";
    if (snapshots && c.step % snapshot_every == 0) snapshots->write(sim);
  };
  obs.on_new_element = [&](std::int64_t step, const Root& r) {
    const auto pts = r.shape();
    for (std::size_t k = 0; k < pts.size(); ++k)
      shape << step << "," << k << "," << pts[k].x() << "," << pts[k].y() << "\n";
  };
  const bool tty = isatty(fileno(stderr)) != 0;
  auto last = std::chrono::steady_clock::now();
  bool open_line = false;
  const auto progress = [&](const GrowthProgress& p) {
    if (quiet) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last).count() < (tty ? 0.25 : 5.0)) return;
    last = now;
    const double eta = p.fraction > 0 ? p.wall_seconds * (1 - p.fraction) / p.fraction : 0.0;
    std::fprintf(stderr, "%s[grow] depth %.2f mm (%.0f%%)  <F> %.2f <m>g  F %.2f <m>g  %d elements  %.0f steps/s  ETA %.0f s%s",
                 tty ? "\r\033[K" : "", 1e3 * p.cap.depth, 100 * p.fraction, p.mean_f / mg,
                 p.cap.axial / mg, p.cap.elements, p.steps_per_second, eta, tty ? "" : "\n");
    open_line = tty;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = threadCpuSeconds();
  GrowthSummary summary;
  try {
    summary = runGrowth(sim, obs, progress);
  } catch (const SimulationError&) {
    if (open_line) std::fprintf(stderr, "\n");
    cap.flush();
    shape.flush();
    if (snapshots) snapshots->flush();
    writeFinalState(sim, out);
    std::fprintf(stderr, "[grow] what was recorded so far is in %s/\n", out.c_str());
    throw;
  }
  const double cpu = threadCpuSeconds() - cpu0;
  if (open_line) std::fprintf(stderr, "\n");
  obs.on_new_element(sim.stepCount(), sim.root());
  if (snapshots) snapshots->write(sim);  // the end (exact only on a multiple of N)
  writeFinalState(sim, out);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string text = "# " + sceneKindName(run.kind) + " run of " + scene_path + " in " + sample +
                     "\n" + formatGrowthSummary(summary);
  char extra[512];
  std::snprintf(extra, sizeof extra,
                "dt: %.6g  # s\nsubsteps: %d\ntime_unsafe: %d  # 1: dt or substeps beyond the safe fraction\n"
                "particles: %zu\nbox_width: %.6g  # m\n"
                "wall_seconds: %.1f\ncpu_seconds: %.2f  # of the growth loop's thread\n"
                "steps_per_second: %.0f\ncode_version: %s\n",
                sim.dt(), sim.rootSubsteps(), sim.scene().time.unsafe, sim.particles().size(),
                sim.boxWidth(), wall, cpu, summary.steps / wall, codeVersion());
  text += extra;
  if (sim.energyLedger()) {
    std::snprintf(extra, sizeof extra,
                  "energy_seconds: %.2f  # CPU seconds of the energy budget (in cpu_seconds)\n",
                  sim.stageTimes().energy);
    text += extra;
  }
  text += sim.stepPolicy().yaml();
  if (snapshots)
    text += "snapshots: " + std::to_string(snapshot_every) + "  # steps between snapshots/\n" +
            "snapshot_count: " + std::to_string(snapshots->count()) + "\n";
  std::ofstream(out + "/summary.yaml") << text;
  std::printf("%s# outputs in %s/: scene.yaml, cap_force.csv, shape.csv, particles.csv, contacts.csv, root_final.csv, summary.yaml%s\n",
              text.c_str(), out.c_str(), snapshots ? ", snapshots/" : "");
  return 0;
}

}  // namespace rhizodem::cli
