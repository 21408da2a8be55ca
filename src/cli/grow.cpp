// grow: one root (or penetrometer) run through a prepared sample, written as
// CSV files: the effective scene, the cap-force series, the root's shape at every new element,
// the final particles and root, and a summary. With --checkpoint-every the run
// saves its whole state to OUTDIR/checkpoint.bin every S wall seconds and when
// SIGTERM or SIGUSR1 comes (then it exits 75); --resume continues from it.
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "snapshots.h"
#include "rhizodem/core/contact_report.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth.h"
#include "rhizodem/core/growth_rules.h"
#include "rhizodem/io/checkpoint.h"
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

volatile std::sig_atomic_t g_signal = 0;
extern "C" void onStopSignal(int s) { g_signal = s; }

void catchStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGTERM, SIGUSR1}) sigaction(s, &sa, nullptr);
}

// The appended outputs reach the disk before a checkpoint that counts their bytes.
std::uint64_t syncedSize(std::ofstream& out, const std::string& path) {
  out.flush();
  if (!out) throw ConfigError("error writing '" + path + "'");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  return std::filesystem::file_size(path);
}

// The checkpoint's outputs, checked before anything is cut: each must still
// hold at least the bytes it had then.
void checkOutputs(const RunCheckpoint& c, const std::string& ckpt, const std::string& out) {
  for (const char* name : {"cap_force.csv", "shape.csv"}) {
    const OutputMark* m = nullptr;
    for (const OutputMark& o : c.outputs)
      if (o.name == name) m = &o;
    if (!m) throw ConfigError("checkpoint '" + ckpt + "' does not record the size of " + name);
    const std::string path = out + "/" + name;
    std::error_code ec;
    const std::uintmax_t have = std::filesystem::file_size(path, ec);
    if (ec || have < m->bytes)
      throw ConfigError("checkpoint '" + ckpt + "' is at step " + std::to_string(c.state.step) +
                        ", when " + path + " had " + std::to_string(m->bytes) + " bytes, but it " +
                        (ec ? "cannot be read (" + ec.message() + ")"
                            : "has only " + std::to_string(have)) +
                        ": records were lost; nothing was changed (remove the checkpoint to start "
                        "the run over)");
  }
}

std::uint64_t markOf(const RunCheckpoint& c, const std::string& name) {
  for (const OutputMark& o : c.outputs)
    if (o.name == name) return o.bytes;
  return 0;
}

}  // namespace

int grow(const Args& args) {
  const Parsed a = parse(args, {"sample", "out", "set", "snapshots", "checkpoint-every"},
                         {"quiet", "resume", "overwrite"}, 1, "grow");
  if (!a.has("sample") || !a.has("out"))
    throw ConfigError("grow: usage: grow SCENE.yaml --sample FILE -o OUTDIR [--set root.kb=0.1,…] [--snapshots N]\n" + usage());
  const std::string scene_path = a.pos[0], sample = a.get("sample"), out = a.get("out");
  const bool quiet = a.has("quiet");
  const Replacing replace = replacing(a, "grow");
  const bool checkpointing = a.has("checkpoint-every"), resume = replace.resume;
  const double every = a.num("checkpoint-every", 0.0);
  if (!(every >= 0) || !std::isfinite(every))
    throw ConfigError("grow: option --checkpoint-every = '" + a.get("checkpoint-every") +
                      "': allowed: wall seconds >= 0 (0: a checkpoint only on SIGTERM or SIGUSR1)");
  // From here on a stop signal is noted, and acted on after the next step.
  if (checkpointing) catchStopSignals();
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
    if (checkpointing || resume)
      throw ConfigError("grow: --snapshots with --checkpoint-every or --resume: not supported yet "
                        "(a resumed run would write the snapshots since its checkpoint twice); "
                        "take the snapshots in a run without checkpoints");
  }
  const std::string ckpt = out + "/checkpoint.bin";
  refuseToReplace(replace, "grow", "run", ckpt,
                  {out + "/summary.yaml", out + "/cap_force.csv", out + "/shape.csv"});
  Simulation sim = loadSample(sample);
  sim.adoptRunScene(run);
  // The snapshots' contacts carry the parts of their step's force pass
  // (recording only reads: the run is the same bit for bit).
  sim.setContactRecordInterval(snapshot_every);
  addRoot(sim, run.kind == SceneKind::Penetrometer);
  // What a checkpoint of this run must match, taken before the first step.
  const std::string identity = runIdentity(sim);
  RunCheckpoint from;  // where a resumed run starts (its outputs, times, statistics)
  bool resumed = false;
  if (resume && std::filesystem::exists(ckpt)) {
    from = readCheckpoint(ckpt, identity);
    checkOutputs(from, ckpt, out);
    const std::int64_t at = from.state.step;
    sim.restoreState(std::move(from.state), "checkpoint '" + ckpt + "'");
    resumed = true;
    if (from.written_by != codeVersion())
      std::fprintf(stderr,
                   "[grow] warning: %s was written by code version %s, this is %s: the run goes "
                   "on, but it is the uninterrupted run bit for bit only if both builds compute "
                   "the same (summary.yaml lists both in code_versions)\n",
                   ckpt.c_str(), from.written_by.c_str(), codeVersion());
    std::fprintf(stderr,
                 "[grow] resuming from %s: step %lld (t = %.6g s, depth %.3f mm, %d elements), "
                 "restart %d\n",
                 ckpt.c_str(), static_cast<long long>(at), sim.time(), 1e3 * sim.capForce().depth,
                 sim.root().elements(), from.restarts + 1);
  } else if (resume) {
    std::fprintf(stderr, "[grow] --resume: no checkpoint %s, starting the run\n", ckpt.c_str());
  }
  std::error_code made;
  std::filesystem::create_directories(out, made);
  if (made) throw ConfigError("grow: -o '" + out + "': cannot create the directory (" + made.message() + ")");
  if (!resumed) {
    // What an earlier run left here (replaced: --overwrite, or --resume
    // without a checkpoint) goes, so that no file of it passes for this
    // run's: its checkpoint, its final files, its snapshots.
    for (const std::string& path :
         {ckpt, ckpt + ".tmp", out + "/summary.yaml", out + "/particles.csv",
          out + "/contacts.csv", out + "/root_final.csv"})
      std::filesystem::remove(path);
    std::filesystem::remove_all(out + "/snapshots");
  }
  std::optional<SnapshotWriter> snapshots;
  if (snapshot_every > 0) {
    snapshots.emplace(out);
    snapshots->write(sim);  // step 0: the root planted
  }
  // The effective scene (file, overrides and defaults together), every key.
  if (!(std::ofstream(out + "/scene.yaml") << "# effective scene of " << scene_path
                                            << " with its overrides\n" << sceneToYaml(run)))
    throw ConfigError("grow: -o '" + out + "': cannot write '" + out + "/scene.yaml'");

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
  const std::string cap_path = out + "/cap_force.csv", shape_path = out + "/shape.csv";
  std::ofstream cap, shape;
  if (resumed) {
    // Back to the records up to the checkpoint's step: none twice, none lost.
    const auto reopen = [&](std::ofstream& f, const std::string& path, const char* name, int digits) {
      std::filesystem::resize_file(path, markOf(from, name));
      f.open(path, std::ios::app);
      if (!f) throw ConfigError("cannot write '" + path + "'");
      f.precision(digits);
    };
    reopen(cap, cap_path, "cap_force.csv", 17);
    reopen(shape, shape_path, "shape.csv", 10);
  } else {
    cap = openCsv(cap_path,
                  "step,time,time_tg,force_mg,axial,fx,fy,contacts,tip_x,tip_y,depth,elements", 17);
    shape = openCsv(shape_path, "step,joint,x,y");
  }
  const auto writeCap = [&](const CapForce& c) {
    cap << c.step << "," << c.time << "," << c.time / tg << "," << c.axial / mg << "," << c.axial
        << "," << c.force.x() << "," << c.force.y() << "," << c.contacts << "," << c.tip.x() << ","
        << c.tip.y() << "," << c.depth << "," << c.elements << "\n";
    if (snapshots && c.step % snapshot_every == 0) snapshots->write(sim);
  };
  const auto writeShape = [&](std::int64_t step, const Root& r) {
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
  const auto wallSoFar = [&] {
    return from.wall_seconds +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const int restarts = resumed ? from.restarts + 1 : 0;
  // Between two steps: a checkpoint every `every` wall seconds or on a stop
  // signal; false when a signal came (the run stops there).
  auto last_checkpoint = std::chrono::steady_clock::now();
  const auto checkpointBetweenSteps = [&](const GrowthStats& st) {
    const int sig = g_signal;
    if (sig == 0) {
      if (every <= 0) return true;
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_checkpoint).count() < every) return true;
      last_checkpoint = now;
    }
    RunCheckpoint c;
    c.outputs = {{"cap_force.csv", syncedSize(cap, cap_path)},
                 {"shape.csv", syncedSize(shape, shape_path)}};
    c.state = sim.state();
    c.growth = st;
    c.wall_seconds = wallSoFar();
    c.cpu_seconds = from.cpu_seconds + threadCpuSeconds() - cpu0;
    c.restarts = restarts;
    c.code_versions = from.code_versions;
    try {
      writeCheckpoint(ckpt, identity, c);
    } catch (const ConfigError& e) {
      if (sig) throw;
      std::fprintf(stderr, "%s[grow] warning: %s; the run goes on\n", open_line ? "\n" : "",
                   e.what());
      open_line = false;
    }
    return sig == 0;
  };
  // The run's loop: the stepper reports, this driver answers the growth
  // requests in-process and writes what each step says is due.
  GrowthRun growth(sim, resumed ? &from.growth : nullptr);
  const GrowthRules rules(sim.scene().root);
  try {
    for (;;) {
      StepEvents e = sim.step();
      if (e.growth) e = sim.answerGrowth(rules.decide(*e.growth));
      if (e.new_element) writeShape(sim.stepCount(), sim.root());
      if (e.record_due) writeCap(sim.capForce());
      growth.afterStep(e);
      if (growth.progressDue()) progress(growth.progress());
      if (!growth.stopReason().empty()) break;
      if (checkpointing && !checkpointBetweenSteps(growth.stats())) break;
    }
  } catch (const SimulationError&) {
    if (open_line) std::fprintf(stderr, "\n");
    cap.flush();
    shape.flush();
    if (snapshots) snapshots->flush();
    writeFinalState(sim, out);
    std::fprintf(stderr, "[grow] what was recorded so far is in %s/\n", out.c_str());
    throw;
  }
  const GrowthSummary summary = growth.summary();
  const double cpu = from.cpu_seconds + threadCpuSeconds() - cpu0;
  if (open_line) std::fprintf(stderr, "\n");
  if (summary.stop_reason == "interrupted") {
    cap.flush();
    shape.flush();
    const int sig = g_signal;
    std::fprintf(stderr,
                 "[grow] stopped by %s at step %lld (depth %.3f mm): the run's state is in %s; the "
                 "same command with --resume continues it (exit %d)\n",
                 sig == SIGUSR1 ? "SIGUSR1" : "SIGTERM", static_cast<long long>(sim.stepCount()),
                 1e3 * sim.capForce().depth, ckpt.c_str(), kExitCheckpointed);
    return kExitCheckpointed;
  }
  writeShape(sim.stepCount(), sim.root());
  if (snapshots) snapshots->write(sim);  // the end (exact only on a multiple of N)
  writeFinalState(sim, out);
  const double wall = wallSoFar();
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
  if (restarts > 0) {
    std::snprintf(extra, sizeof extra,
                  "restarts: %d  # continued from a checkpoint (wall and cpu seconds are totals)\n",
                  restarts);
    text += extra;
    std::vector<std::string> versions = from.code_versions;
    if (versions.empty() || versions.back() != codeVersion()) versions.push_back(codeVersion());
    if (versions.size() > 1) {
      text += "code_versions: [";
      for (std::size_t k = 0; k < versions.size(); ++k)
        text += (k ? ", '" : "'") + versions[k] + "'";
      text += "]  # the builds that ran parts of the run, in order\n";
    }
  }
  text += sim.stepPolicy().yaml();
  if (snapshots)
    text += "snapshots: " + std::to_string(snapshot_every) + "  # steps between snapshots/\n" +
            "snapshot_count: " + std::to_string(snapshots->count()) + "\n";
  std::ofstream(out + "/summary.yaml") << text;
  // The run is complete: its checkpoint would only restart a finished run.
  std::filesystem::remove(ckpt);
  std::printf("%s# outputs in %s/: scene.yaml, cap_force.csv, shape.csv, particles.csv, contacts.csv, root_final.csv, summary.yaml%s\n",
              text.c_str(), out.c_str(), snapshots ? ", snapshots/" : "");
  return 0;
}

}  // namespace rhizodem::cli
