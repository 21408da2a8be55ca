#include "rhizodem/core/packing.h"

#include <algorithm>
#include <cmath>

namespace rhizodem {
namespace {

// ∫ √(R² − x²) dx = ½ (x √(R² − x²) + R² asin(x/R)).
double halfChordPrimitive(double x, double r) {
  x = std::clamp(x, -r, r);
  // (r − x)(r + x), not r² − x²: exact at |x| = r, even with fused multiply-adds.
  return 0.5 * (x * std::sqrt(std::max(0.0, (r - x) * (r + x))) + r * r * std::asin(x / r));
}

// Area of the centred disk of radius r inside {x ≤ a, y ≤ b}.
double quadrantArea(double a, double b, double r) {
  if (a <= -r || b <= -r) return 0.0;
  a = std::min(a, r);
  const auto s = [r](double x0, double x1) {  // ∫ s(x) dx
    return halfChordPrimitive(x1, r) - halfChordPrimitive(x0, r);
  };
  if (b >= r) return 2.0 * s(-r, a);
  // chord length of the column at x: s(x) + min(b, s(x)) when b > −s(x).
  const double xb = std::sqrt(std::max(0.0, (r - b) * (r + b)));
  if (b >= 0.0) {
    // |x| < xb: s(x) > b → length b + s; |x| ≥ xb: length 2 s.
    double area = 2.0 * s(-r, std::min(a, -xb));
    if (a > -xb) area += b * (std::min(a, xb) + xb) + s(-xb, std::min(a, xb));
    if (a > xb) area += 2.0 * s(xb, a);
    return area;
  }
  // b < 0: only |x| < xb has length b + s(x) > 0.
  if (a <= -xb) return 0.0;
  const double hi = std::min(a, xb);
  return b * (hi + xb) + s(-xb, hi);
}

}  // namespace

double diskWindowArea(double cx, double cy, double r, const Window& w) {
  const double x0 = w.x0 - cx, x1 = w.x1 - cx, y0 = w.y0 - cy, y1 = w.y1 - cy;
  if (x1 <= -r || x0 >= r || y1 <= -r || y0 >= r) return 0.0;
  return quadrantArea(x1, y1, r) - quadrantArea(x0, y1, r) - quadrantArea(x1, y0, r) +
         quadrantArea(x0, y0, r);
}

double packingFraction(const Particles& p, const Window& w) {
  if (!w.valid()) return 0.0;
  double area = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    area += diskWindowArea(p.x(0, i), p.x(1, i), p.radius[i], w);
  return area / w.area();
}

double surfaceHeight(const Particles& p) {
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.x(1, i) + p.radius[i]);
  return top;
}

Window measurementWindow(const Particles& p, double box_width, double margin) {
  return {margin, box_width - margin, margin, surfaceHeight(p) - margin};
}

std::vector<double> layerPackingFractions(const Particles& p, const Window& w, int layers) {
  std::vector<double> out;
  const double h = (w.y1 - w.y0) / layers;
  for (int k = 0; k < layers; ++k)
    out.push_back(packingFraction(p, {w.x0, w.x1, w.y0 + k * h, w.y0 + (k + 1) * h}));
  return out;
}

}  // namespace rhizodem
