// Packing fraction: exact area of disks inside axis-aligned windows.
#pragma once

#include <vector>

#include "rhizodem/core/particles.h"

namespace rhizodem {

struct Window {
  double x0, x1, y0, y1;
  double area() const { return (x1 - x0) * (y1 - y0); }
  bool valid() const { return x1 > x0 && y1 > y0; }
};

// Exact area of the disk (centre cx, cy, radius r) inside the window.
double diskWindowArea(double cx, double cy, double r, const Window& w);

// Φ = Σ disk area inside the window / window area (0 for an empty window).
double packingFraction(const Particles& p, const Window& w);

// Height of the free surface: the highest point of any disk.
double surfaceHeight(const Particles& p);

// The measurement window: margin from both walls, the floor and the surface.
Window measurementWindow(const Particles& p, double box_width, double margin);

// Φ in `layers` equal horizontal slices of the window (bottom first).
std::vector<double> layerPackingFractions(const Particles& p, const Window& w, int layers);

}  // namespace rhizodem
