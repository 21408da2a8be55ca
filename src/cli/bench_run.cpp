// bench-run: times a fixed number of steps of one configuration and prints
// one JSON line; bench/run_bench.py drives it side by side with LAMMPS.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "args.h"
#include "progress.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth.h"
#include "rhizodem/core/sedimentation.h"
#include "rhizodem/io/cpu_time.h"
#include "rhizodem/io/sample_file.h"
#include "rhizodem/io/scene_yaml.h"

namespace rhizodem::cli {
namespace {

// Plain-text lattice from shared/anchors/gen_lattice.py: "x y z r" per line.
Particles readLattice(const std::string& path, double density) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read lattice file '" + path + "'");
  std::vector<double> xs, ys, rs;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    double x, y, z, r;
    if (!(is >> x >> y >> z >> r) || !(r > 0))
      throw ConfigError("lattice file '" + path + "' line " + std::to_string(lineno) +
                        ": expected 'x y z r' with r > 0");
    xs.push_back(x);
    ys.push_back(y);
    rs.push_back(r);
  }
  Particles p;
  p.resize(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    p.x(0, i) = xs[i];
    p.x(1, i) = ys[i];
    p.setDisk(i, rs[i], density);
  }
  return p;
}

// LAMMPS data file (atom_style sphere, 2d) of the current configuration.
void exportLammps(const Simulation& sim, const std::string& path) {
  const Particles& p = sim.particles();
  std::ofstream out(path);
  if (!out) throw ConfigError("cannot write '" + path + "'");
  out.precision(17);
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.x(1, i) + p.radius[i]);
  out << "rhizodem settled bed N=" << p.size() << "\n\n" << p.size() << " atoms\n1 atom types\n\n"
      << "0.0 " << sim.boxWidth() << " xlo xhi\n0.0 " << 1.1 * top << " ylo yhi\n"
      << -p.maxRadius() << " " << p.maxRadius() << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    out << i + 1 << " 1 " << 2 * p.radius[i] << " " << sim.scene().particles.density << " "
        << p.x(0, i) << " " << p.x(1, i) << " 0.0\n";
}

// The sample's disks under the effect set `effects` (the soil's and the
// root's, comma-separated), the root of the grow scene planted and grown
// `depth` deep before the timing starts: the cost of an effect on a root run.
// The sample's springs are released, so that every effect set, with friction
// or without, starts from the same state.
std::unique_ptr<Simulation> plantRoot(const Simulation& sample, const std::string& grow_path,
                                      const std::string& effects, double depth) {
  Scene grow = loadScene(grow_path);
  if (!effects.empty()) {
    std::vector<std::string> names;
    std::stringstream in(effects);
    for (std::string n; std::getline(in, n, ',');) names.push_back(n);
    grow.effects = parseEffects(names, "--effects");
  }
  const EffectSet root_only =
      EffectSet().with(Effect::Root).with(Effect::RootSelfContact).with(Effect::RootGravity);
  Scene soil = sample.scene();
  soil.effects = EffectSet(grow.effects.bits() & ~root_only.bits());
  if (soil.effects.has(Effect::Cohesion) && !(soil.contact.cohesion_mg > 0))
    soil.contact.cohesion_mg = grow.contact.cohesion_mg > 0 ? grow.contact.cohesion_mg : 2.0;
  auto sim = std::make_unique<Simulation>(soil, sample.particles(), sample.boxWidth());
  sim->adoptRunScene(grow);
  addRoot(*sim, grow.kind == SceneKind::Penetrometer);
  while (sim->capForce().depth < depth) stepWithRules(*sim);
  return sim;
}

}  // namespace

int benchRun(const Args& args) {
  const Parsed a = parse(args, {"scene", "lattice", "width", "sample", "steps", "dt", "save",
                                 "export-lammps", "root", "effects", "depth"},
                         {"settle", "strips"}, 0, "bench-run");
  if (!a.has("scene") && !a.has("sample"))
    throw ConfigError("bench-run: --scene SCENE.yaml (with --lattice) or --sample FILE is required");
  const long steps = static_cast<long>(a.num("steps", 0));

  std::unique_ptr<Simulation> sim;
  if (a.has("sample")) {
    sim = std::make_unique<Simulation>(loadSample(a.get("sample")));
  } else if (a.has("lattice")) {
    if (!a.has("width")) throw ConfigError("bench-run: --lattice needs --width W");
    if (!a.has("scene")) throw ConfigError("bench-run: --lattice needs --scene SCENE.yaml");
    const Scene scene = loadScene(a.get("scene"));
    Particles p = readLattice(a.get("lattice"), scene.particles.density);
    sim = std::make_unique<Simulation>(scene, std::move(p), a.num("width", 0));
  } else {
    throw ConfigError("bench-run: give --lattice TXT --width W or --sample FILE");
  }
  if (a.has("settle")) {
    ProgressLine progress(false);
    settle(*sim, "settle", std::ref(progress));
    progress.finish();
  }
  if (a.has("strips")) sim->sortIntoStrips();
  if (a.has("save")) saveSample(*sim, a.get("save"));
  if (a.has("export-lammps")) exportLammps(*sim, a.get("export-lammps"));
  if (steps <= 0) return 0;

  if (a.has("dt")) {
    // The same positions and velocities with another δt (checked against the
    // bound), the tangential springs released: the state LAMMPS starts from
    // when it reads the bed's data file (bench/README.md, "Both codes start").
    Scene s = sim->scene();
    s.time.dt = a.num("dt", 0);
    Simulation timed(s, sim->particles(), sim->boxWidth());
    sim = std::make_unique<Simulation>(std::move(timed));
  }
  if (a.has("root")) {
    if (!a.has("sample")) throw ConfigError("bench-run: --root needs --sample FILE");
    sim = plantRoot(*sim, a.get("root"), a.has("effects") ? a.get("effects") : "",
                    a.num("depth", 0.003));
  }
  const StageTimes before = sim->stageTimes();
  const auto builds0 = sim->neighbors().builds;
  const auto asides0 = sim->neighbors().set_asides;
  const auto skipped0 = sim->neighbors().checks_skipped;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = threadCpuSeconds();
  if (sim->hasRoot())
    for (long k = 0; k < steps; ++k) stepWithRules(*sim);
  else
    sim->steps(steps);
  const double cpu = threadCpuSeconds() - cpu0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const StageTimes& st = sim->stageTimes();
  const Particles& p = sim->particles();
  const double n = static_cast<double>(p.size());
  // Translational only, as LAMMPS's `compute ke` of the bench deck (bench/same_work.py).
  double ke = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    ke += 0.5 * p.mass[i] * p.v.col(static_cast<Eigen::Index>(i)).squaredNorm();
  std::printf(
      "{\"n\": %.0f, \"steps\": %ld, \"dt\": %.6g, \"seconds\": %.6f, "
      "\"ns_per_particle_step\": %.3f, \"integrate_s\": %.6f, \"neighbors_s\": %.6f, "
      "\"forces_s\": %.6f, \"contacts\": %lld, \"neighbor_builds\": %lld, "
      "\"effects\": \"%s\", \"root_elements\": %d, \"root_contacts\": %lld, "
      "\"substeps\": %d, \"root_s\": %.6f, \"cpu_seconds\": %.6f, "
      "\"cpu_ns_per_particle_step\": %.3f, \"kinetic_energy\": %.9g, "
      "\"list_entries\": %zu, \"active_entries\": %zu, \"set_asides\": %lld, "
      "\"checks_skipped\": %lld}\n",
      n, steps, sim->dt(), wall, wall / (steps * n) * 1e9, st.integrate - before.integrate,
      st.neighbors - before.neighbors, st.forces - before.forces,
      static_cast<long long>(sim->lastForceStats().pair_contacts),
      static_cast<long long>(sim->neighbors().builds - builds0),
      sim->scene().effects.describe().c_str(), sim->hasRoot() ? sim->root().elements() : 0,
      static_cast<long long>(sim->hasRoot() ? sim->lastRootStats().particle_contacts : 0),
      sim->hasRoot() ? sim->rootSubsteps() : 0, st.root - before.root, cpu,
      cpu / (steps * n) * 1e9, ke, sim->neighbors().listed(), sim->neighbors().nb.size(),
      static_cast<long long>(sim->neighbors().set_asides - asides0),
      static_cast<long long>(sim->neighbors().checks_skipped - skipped0));
  return 0;
}

}  // namespace rhizodem::cli
