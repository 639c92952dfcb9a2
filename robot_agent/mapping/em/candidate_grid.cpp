#include "robot_agent/mapping/em/candidate_grid.h"

#include <algorithm>
#include <cmath>

namespace murmur::mapping {

void CandidateGrid::build(std::span<const Eigen::Vector3f> points_W, float cell_m, std::size_t max_cells) {
  cell_begin_.clear();
  order_.clear();
  cand_begin_.clear();
  candidates_.clear();
  if (points_W.empty()) return;
  Eigen::Vector3f lo = points_W[0];
  Eigen::Vector3f hi = points_W[0];
  for (const Eigen::Vector3f& p : points_W) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3f extent = hi - lo;
  cell_m_ = std::max(cell_m, 1e-4F * std::max(1.0F, extent.maxCoeff()));
  max_cells = std::max<std::size_t>(max_cells, 1);
  for (;;) {
    std::size_t total = 1;
    for (int a = 0; a < 3; ++a) {
      dims_[a] = static_cast<int>(std::floor(extent[a] / cell_m_)) + 1;
      total *= static_cast<std::size_t>(dims_[a]);
    }
    if (total <= max_cells) break;
    cell_m_ *= 1.01F * std::cbrt(static_cast<float>(total) / static_cast<float>(max_cells));
  }
  origin_W_ = lo;

  const std::size_t total = static_cast<std::size_t>(dims_[0]) * static_cast<std::size_t>(dims_[1]) *
                            static_cast<std::size_t>(dims_[2]);
  lookup_.assign(total, -1);
  cell_of_point_.resize(points_W.size());
  std::vector<std::uint32_t>& count = cand_begin_;  // scratch: points per occupied cell
  const float inv = 1.0F / cell_m_;
  for (std::size_t i = 0; i < points_W.size(); ++i) {
    const Eigen::Vector3f q = (points_W[i] - origin_W_) * inv;
    std::size_t lin = 0;
    for (int a = 2; a >= 0; --a) {
      const int c = std::clamp(static_cast<int>(q[a]), 0, dims_[a] - 1);
      lin = lin * static_cast<std::size_t>(dims_[a]) + static_cast<std::size_t>(c);
    }
    std::int32_t& occ = lookup_[lin];
    if (occ < 0) {
      occ = static_cast<std::int32_t>(count.size());
      count.push_back(0);
    }
    ++count[static_cast<std::size_t>(occ)];
    cell_of_point_[i] = static_cast<std::uint32_t>(occ);
  }
  cell_begin_.resize(count.size() + 1);
  cell_begin_[0] = 0;
  for (std::size_t c = 0; c < count.size(); ++c) cell_begin_[c + 1] = cell_begin_[c] + count[c];
  order_.resize(points_W.size());
  std::copy(cell_begin_.begin(), cell_begin_.end() - 1, count.begin());  // fill cursors
  for (std::size_t i = 0; i < points_W.size(); ++i) order_[count[cell_of_point_[i]]++] = static_cast<std::uint32_t>(i);
  cand_begin_.assign(occupiedCells() + 1, 0);
}

std::array<int, 3> CandidateGrid::cellRange(float lo, float hi, int axis) const {
  const float inv = 1.0F / cell_m_;
  const float a = (lo - origin_W_[axis]) * inv;
  const float b = (hi - origin_W_[axis]) * inv;
  if (!(b >= 0.0F) || !(a < static_cast<float>(dims_[axis]))) return {0, -1, 0};  // outside (or NaN)
  const int first = std::max(0, static_cast<int>(a));
  const int last = std::min(dims_[axis] - 1, static_cast<int>(b));
  return {first, last, 1};
}

void CandidateGrid::assign(std::span<const AxisBox> boxes) {
  const std::size_t occupied = occupiedCells();
  cand_begin_.assign(occupied + 1, 0);
  // Two passes over every box's cells: count per occupied cell, then fill (CSR layout).
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t j = 0; j < boxes.size(); ++j) {
      if (!boxes[j].valid) continue;
      const auto rx = cellRange(boxes[j].lo_W.x(), boxes[j].hi_W.x(), 0);
      const auto ry = cellRange(boxes[j].lo_W.y(), boxes[j].hi_W.y(), 1);
      const auto rz = cellRange(boxes[j].lo_W.z(), boxes[j].hi_W.z(), 2);
      if (rx[2] == 0 || ry[2] == 0 || rz[2] == 0) continue;
      // Separating-axis test along the ellipsoid's principal axes: a cell is skipped only if it
      // lies wholly beyond the k-sigma extent along one of them (never drops a cell it reaches).
      const AxisBox& b = boxes[j];
      const Eigen::Vector3f cell_reach = 0.5F * cell_m_ * b.axes_W.cwiseAbs().colwise().sum().transpose();
      const Eigen::Vector3f limit = b.half_m + cell_reach;
      const Eigen::Vector3f first_centre =
          origin_W_ + cell_m_ * Eigen::Vector3f(static_cast<float>(rx[0]) + 0.5F, static_cast<float>(ry[0]) + 0.5F,
                                                static_cast<float>(rz[0]) + 0.5F);
      const Eigen::Vector3f base = b.axes_W.transpose() * (first_centre - b.centre_W);  // in axis coordinates
      const Eigen::Matrix3f step = cell_m_ * b.axes_W.transpose();  // column a: one cell along W axis a
      for (int z = rz[0]; z <= rz[1]; ++z) {
        for (int y = ry[0]; y <= ry[1]; ++y) {
          const std::size_t row = (static_cast<std::size_t>(z) * static_cast<std::size_t>(dims_[1]) +
                                   static_cast<std::size_t>(y)) * static_cast<std::size_t>(dims_[0]);
          Eigen::Vector3f a = base + static_cast<float>(y - ry[0]) * step.col(1) +
                              static_cast<float>(z - rz[0]) * step.col(2);
          for (int x = rx[0]; x <= rx[1]; ++x, a += step.col(0)) {
            if ((a.cwiseAbs().array() > limit.array()).any()) continue;
            const std::int32_t occ = lookup_[row + static_cast<std::size_t>(x)];
            if (occ < 0) continue;
            if (pass == 0) {
              ++cand_begin_[static_cast<std::size_t>(occ) + 1];
            } else {
              candidates_[cand_begin_[static_cast<std::size_t>(occ)]++] = static_cast<std::uint32_t>(j);
            }
          }
        }
      }
    }
    if (pass == 0) {
      for (std::size_t c = 0; c < occupied; ++c) cand_begin_[c + 1] += cand_begin_[c];
      candidates_.resize(cand_begin_[occupied]);
    } else {
      // Fill advanced each start to the next cell's start: shift back by one cell.
      for (std::size_t c = occupied; c > 0; --c) cand_begin_[c] = cand_begin_[c - 1];
      cand_begin_[0] = 0;
    }
  }
}

}  // namespace murmur::mapping
