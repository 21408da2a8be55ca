// bench-ab: several settled beds stepped in turn in one process, a few steps
// each per round, so that a shared machine's slow and quick spells fall on
// all of them alike (separate processes minutes apart do not compare to a
// few per cent there). Each bed takes --chunk steps per round, or with --work
// P about P particle-steps (P / N steps, at least 1): the same time for every
// size, so that a small bed's reload into the cache after a large one weighs
// no more than a large one's. Prints one JSON line per bed, with the touching
// particle pairs and the neighbor-list entries the force pass evaluated at
// its last step (the work per disk, to compare beds by). Each bed starts from
// its sample's positions and velocities with the springs released, as
// bench-run's timed runs do.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "args.h"
#include "commands.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/io/cpu_time.h"
#include "rhizodem/io/sample_file.h"

namespace rhizodem::cli {

int benchAb(const Args& args) {
  const Parsed a = parse(args, {"samples", "dt", "chunk", "rounds", "work"}, {}, 0, "bench-ab");
  if (!a.has("samples")) throw ConfigError("bench-ab: --samples A[:strips],B[:strips],... is required");
  const double dt = a.num("dt", 3e-7), chunk = a.num("chunk", 48), rounds = a.num("rounds", 25);
  if (!(dt > 0)) throw ConfigError("bench-ab: --dt " + a.get("dt") + ": must be > 0 s");
  const auto count = [](double v) { return v >= 1 && v <= 1e9 && v == std::floor(v); };
  if (!count(chunk) || !count(rounds))
    throw ConfigError("bench-ab: --chunk and --rounds must be integers >= 1 (got " +
                      a.get("chunk", "48") + ", " + a.get("rounds", "25") + ")");
  if (a.has("chunk") && a.has("work"))
    throw ConfigError("bench-ab: --chunk and --work: give one (steps per round, or particle-steps)");
  const double work = a.num("work", 0);
  if (a.has("work") && !(work >= 1 && work <= 1e12))
    throw ConfigError("bench-ab: --work " + a.get("work") + ": must be 1 to 1e12 particle-steps");
  std::vector<std::string> names;
  std::vector<Simulation> beds;
  std::stringstream in(a.get("samples"));
  for (std::string item; std::getline(in, item, ',');) {
    const bool strips = item.size() > 7 && item.compare(item.size() - 7, 7, ":strips") == 0;
    const std::string path = strips ? item.substr(0, item.size() - 7) : item;
    const Simulation sample = loadSample(path);
    Scene s = sample.scene();
    s.time.dt = dt;
    beds.emplace_back(s, sample.particles(), sample.boxWidth());
    if (strips) beds.back().sortIntoStrips();
    names.push_back(item);
  }
  std::vector<std::int64_t> per_round;
  for (const Simulation& b : beds) {
    const double n = static_cast<double>(b.particles().size());
    per_round.push_back(a.has("work") ? std::max<std::int64_t>(1, std::llround(work / n))
                                      : static_cast<std::int64_t>(chunk));
  }
  std::vector<std::vector<double>> ns(beds.size());
  for (int r = 0; r < static_cast<int>(rounds); ++r)
    for (std::size_t b = 0; b < beds.size(); ++b) {
      const std::int64_t k = per_round[b];
      const double t0 = threadCpuSeconds();
      beds[b].steps(k);
      const double n = static_cast<double>(beds[b].particles().size());
      ns[b].push_back(1e9 * (threadCpuSeconds() - t0) / (n * static_cast<double>(k)));
    }
  for (std::size_t b = 0; b < beds.size(); ++b) {
    std::vector<double> v = ns[b];
    std::sort(v.begin(), v.end());
    double mean = 0;
    for (double x : v) mean += x / static_cast<double>(v.size());
    std::printf("{\"sample\": \"%s\", \"n\": %zu, \"rounds\": %d, \"steps_per_round\": %lld, "
                "\"median_ns_per_particle_step\": %.3f, \"min\": %.3f, \"mean\": %.3f, "
                "\"contacts\": %lld, \"active_entries\": %zu}\n",
                names[b].c_str(), beds[b].particles().size(), static_cast<int>(rounds),
                static_cast<long long>(per_round[b]), v[v.size() / 2], v.front(), mean,
                static_cast<long long>(beds[b].lastForceStats().pair_contacts),
                beds[b].neighbors().nb.size());
  }
  return 0;
}

}  // namespace rhizodem::cli
