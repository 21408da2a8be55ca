// The cell lists of the neighbour search (docs/MODEL.md §4.3): points binned
// by a counting sort on a grid of cells at least `cell` wide, covering the
// box's width and the points. One grid serves the soil's neighbour list and
// the root's pair list (§6.4): the root looks up only the cells near each of
// its bodies.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "rhizodem/core/eigen_abi.h"

namespace rhizodem {

class CellGrid {
 public:
  // Bins the columns of x; the grid spans [min(0, x), max(box_width, x)]
  // across and the points' heights up. A far-flung point widens the cells
  // rather than making the grid huge (lookups stay exact either way).
  void bin(const Eigen::Matrix2Xd& x, double cell, double box_width);
  void clear();

  // The number of points binned.
  std::size_t size() const { return cell_of_.size(); }
  int cols() const { return ncx_; }
  int rows() const { return ncy_; }
  int cellOf(int i) const { return cell_of_[i]; }
  // The points binned in cell c = row · cols() + col.
  const int* begin(int c) const { return items_.data() + start_[c]; }
  const int* end(int c) const { return items_.data() + start_[c + 1]; }

  // The columns and rows of the cells holding every binned point inside the
  // box [lo, hi] (closed ranges, clamped to the grid; empty when lo > hi).
  void cellRange(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int& col0, int& col1,
                 int& row0, int& row1) const {
    col0 = index(lo.x(), x0_, cw_, ncx_);
    col1 = index(hi.x(), x0_, cw_, ncx_);
    row0 = index(lo.y(), y0_, ch_, ncy_);
    row1 = index(hi.y(), y0_, ch_, ncy_);
  }

 private:
  // The cell index of coordinate v along an axis of n cells of width w from
  // v0, clamped to [0, n − 1]; monotone in v, as the binning is.
  static int index(double v, double v0, double w, int n) {
    const double k = (v - v0) / w;
    if (!(k > 0.0)) return 0;
    if (k >= n - 1) return n - 1;
    return static_cast<int>(k);
  }

  double x0_ = 0, y0_ = 0, cw_ = 1, ch_ = 1;
  int ncx_ = 1, ncy_ = 1;
  std::vector<int> start_{0, 0}, items_, cell_of_;
};

}  // namespace rhizodem
