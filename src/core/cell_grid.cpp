#include "rhizodem/core/cell_grid.h"

namespace rhizodem {

void CellGrid::bin(const Eigen::Matrix2Xd& x, double cell, double box_width) {
  const int n = static_cast<int>(x.cols());
  double xmin = 0, xmax = box_width, ymin = 0, ymax = 0;
  if (n) {
    xmin = std::min(0.0, x.row(0).minCoeff());
    xmax = std::max(box_width, x.row(0).maxCoeff());
    ymin = x.row(1).minCoeff();
    ymax = x.row(1).maxCoeff();
  }
  constexpr double kMaxCellsPerAxis = 2048;
  x0_ = xmin;
  y0_ = ymin;
  cw_ = std::max(cell, (xmax - xmin) / kMaxCellsPerAxis);
  ch_ = std::max(cell, (ymax - ymin) / kMaxCellsPerAxis);
  ncx_ = std::max(1, static_cast<int>((xmax - xmin) / cw_) + 1);
  ncy_ = std::max(1, static_cast<int>((ymax - ymin) / ch_) + 1);
  start_.assign(static_cast<std::size_t>(ncx_) * ncy_ + 1, 0);
  cell_of_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int cx = std::min(ncx_ - 1, static_cast<int>((x(0, i) - xmin) / cw_));
    const int cy = std::min(ncy_ - 1, static_cast<int>((x(1, i) - ymin) / ch_));
    cell_of_[i] = cy * ncx_ + cx;
    ++start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  items_.resize(n);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) items_[fill[cell_of_[i]]++] = i;
}

void CellGrid::clear() {
  x0_ = y0_ = 0;
  cw_ = ch_ = 1;
  ncx_ = ncy_ = 1;
  start_.assign(2, 0);
  items_.clear();
  cell_of_.clear();
}

}  // namespace rhizodem
