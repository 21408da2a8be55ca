// A program that uses the rhizodem core as another package would, built on its
// own (test/abi_consumer/CMakeLists.txt) with the distribution's default
// compiler flags, none of the core's. It passes the core's Eigen objects back
// and forth (created here and resized there, and the other way round), then
// grows the scene's root through a sample exactly as `rhizodem_cli grow` does,
// and writes every cap-force record and the final particle centres to the
// last bit (hexadecimal floats). test/py/test_abi_consumer.py compares them
// with the CLI's run of the same scene.
//
//   abi_consumer SCENE.yaml SAMPLE OUT.txt [section.key=value ...]
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "rhizodem/core/eigen_abi.h"
#include "rhizodem/core/growth.h"
#include "rhizodem/core/simulation.h"
#include "rhizodem/io/sample_file.h"
#include "rhizodem/io/scene_yaml.h"

namespace {

std::string describe(const rhizodem::EigenAbi& a) {
  return "max_align " + std::to_string(a.max_align) + ", static_align " +
         std::to_string(a.static_align) + ", heap_align " + std::to_string(a.heap_align) +
         ", malloc_aligned " + std::to_string(a.malloc_aligned);
}

// Heap blocks that change hands: allocated by one side, freed or resized by
// the other (Particles::resize and removeSwapLast are compiled in the core).
void exchangeObjects() {
  rhizodem::Particles p;
  p.resize(8);        // the core allocates
  p.x.resize(2, 16);  // this program frees the core's block and allocates
  p.radius = Eigen::VectorXd::Constant(16, 1e-3);
  p.resize(32);       // the core resizes this program's blocks
  for (std::size_t i = 0; i < p.size(); ++i) p.setDisk(i, 1e-3, 2600);
  p.removeSwapLast(0);
  rhizodem::Particles copy = p;  // copied here, destroyed here
  if (copy.size() != 31 || copy.meanMass() <= 0) throw std::runtime_error("particle arrays corrupted");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s SCENE.yaml SAMPLE OUT.txt [section.key=value ...]\n", argv[0]);
    return 2;
  }
  try {
    const rhizodem::EigenAbi here = RHIZODEM_EIGEN_ABI_HERE, core = rhizodem::coreEigenAbi();
    std::printf("abi_consumer: Eigen ABI here: %s\nabi_consumer: Eigen ABI of the core: %s\n",
                describe(here).c_str(), describe(core).c_str());
    std::fflush(stdout);  // before anything can abort
    // On a mismatch, go on: what breaks (the allocator, most likely) shows below.
    const bool same_abi = here == core;
    if (!same_abi) std::fprintf(stderr, "abi_consumer: this program's Eigen ABI differs from the core's\n");
    exchangeObjects();

    rhizodem::SceneOverrides overrides;
    for (int k = 4; k < argc; ++k) {
      const std::string kv = argv[k];
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw std::runtime_error("not section.key=value: " + kv);
      overrides.emplace_back(kv.substr(0, eq), std::stod(kv.substr(eq + 1)));
    }
    const rhizodem::Scene run = rhizodem::loadScene(argv[1], overrides);
    rhizodem::Simulation sim = rhizodem::loadSample(argv[2]);
    sim.adoptRunScene(run);
    addRoot(sim, run.kind == rhizodem::SceneKind::Penetrometer);

    std::FILE* out = std::fopen(argv[3], "w");
    if (!out) throw std::runtime_error(std::string("cannot write ") + argv[3]);
    std::fprintf(out, "# step time axial fx fy contacts tip_x tip_y depth elements\n");
    rhizodem::RootObserver obs;
    obs.on_cap = [&](const rhizodem::CapForce& c) {
      std::fprintf(out, "cap %lld %a %a %a %a %d %a %a %a %d\n", static_cast<long long>(c.step),
                   c.time, c.axial, c.force.x(), c.force.y(), c.contacts, c.tip.x(), c.tip.y(),
                   c.depth, c.elements);
    };
    const rhizodem::GrowthSummary s = rhizodem::runGrowth(sim, obs, nullptr);
    std::fprintf(out, "summary %s %lld %a %a %d\n", s.stop_reason.c_str(),
                 static_cast<long long>(s.steps), s.mean_f, s.mg, s.elements);
    const rhizodem::Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      std::fprintf(out, "particle %zu %a %a\n", i, p.x(0, i), p.x(1, i));
    std::fclose(out);
    std::printf("abi_consumer: %lld steps, stop: %s, mean_force_mg %.6g\n",
                static_cast<long long>(s.steps), s.stop_reason.c_str(), s.mean_f / s.mg);
    if (!same_abi) return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abi_consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
