// Exact disk–window areas and packing fractions, checked against an
// independent raster count.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rhizodem/core/lattice.h"
#include "rhizodem/core/packing.h"

namespace rhizodem {
namespace {

// Area of the disk inside the window by counting cell centres of a fine grid.
double rasterArea(double cx, double cy, double r, const Window& w, int cells) {
  const double h = 2 * r / cells;
  double area = 0;
  for (int a = 0; a < cells; ++a)
    for (int b = 0; b < cells; ++b) {
      const double x = cx - r + (a + 0.5) * h, y = cy - r + (b + 0.5) * h;
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r && x > w.x0 && x < w.x1 &&
          y > w.y0 && y < w.y1)
        area += h * h;
    }
  return area;
}

TEST(Packing, DiskWindowAreaIsExact) {
  const Window w{0.0, 1.0, 0.0, 1.0};
  EXPECT_NEAR(diskWindowArea(0.5, 0.5, 0.1, w), M_PI * 0.01, 1e-15);     // inside
  EXPECT_NEAR(diskWindowArea(0.0, 0.5, 0.1, w), M_PI * 0.01 / 2, 1e-15); // half
  EXPECT_NEAR(diskWindowArea(0.0, 0.0, 0.1, w), M_PI * 0.01 / 4, 1e-15); // quarter
  EXPECT_EQ(diskWindowArea(2.0, 0.5, 0.1, w), 0.0);                      // outside
  // A thin window through the centre: area ≈ 2r · width.
  EXPECT_NEAR(diskWindowArea(0.5, 0.5, 0.1, {0.0, 1.0, 0.5, 0.5 + 1e-6}), 0.2e-6, 1e-12);
}

TEST(Packing, DiskWindowAreaMatchesRasterOnRandomCases) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double r = 0.05 + 0.1 * u(rng);
    const Window w{0.3 * u(rng), 0.5 + 0.5 * u(rng), 0.3 * u(rng), 0.5 + 0.5 * u(rng)};
    const double cx = 1.2 * u(rng) - 0.1, cy = 1.2 * u(rng) - 0.1;
    const double exact = diskWindowArea(cx, cy, r, w);
    EXPECT_NEAR(exact, rasterArea(cx, cy, r, w, 800), 2e-3 * M_PI * r * r)
        << "case " << k << ": disk (" << cx << ", " << cy << ", " << r << ")";
  }
}

TEST(Packing, PhiOfALatticeEqualsItsRasterRecomputation) {
  ParticleOptions o;
  o.count = 300;
  o.columns = 15;
  Lattice lat = triangularLattice(o);
  const Window w = measurementWindow(lat.particles, lat.box_width, 2 * lat.particles.meanDiameter());
  const double phi = packingFraction(lat.particles, w);
  // Independent recomputation: raster over the whole window.
  const int nx = 1500;
  const double h = (w.x1 - w.x0) / nx;
  const int ny = static_cast<int>((w.y1 - w.y0) / h);
  long covered = 0;
  for (int a = 0; a < nx; ++a)
    for (int b = 0; b < ny; ++b) {
      const double x = w.x0 + (a + 0.5) * h, y = w.y0 + (b + 0.5) * h;
      for (std::size_t i = 0; i < lat.particles.size(); ++i) {
        const double dx = x - lat.particles.x(0, i), dy = y - lat.particles.x(1, i);
        if (dx * dx + dy * dy < lat.particles.radius[i] * lat.particles.radius[i]) {
          ++covered;
          break;
        }
      }
    }
  const double raster = static_cast<double>(covered) / (static_cast<double>(nx) * ny);
  EXPECT_NEAR(phi, raster, 2e-3) << "tolerance 2e-3 (raster of " << nx << " x " << ny << ")";
  EXPECT_GT(phi, 0.4);
  EXPECT_LT(phi, 0.91);
  const auto layers = layerPackingFractions(lat.particles, w, 8);
  double mean = 0;
  for (double l : layers) mean += l / 8;
  EXPECT_NEAR(mean, phi, 1e-12) << "equal layers average to the whole window";
}

}  // namespace
}  // namespace rhizodem
