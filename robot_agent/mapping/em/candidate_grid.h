#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace murmur::mapping {

/// A component's k-sigma ellipsoid as the grid sees it: its axis-aligned bounding box plus its
/// principal axes, used as extra separating axes so thin tilted ellipsoids skip the cells their
/// bounding box covers but they do not reach. Metres, frame W.
struct AxisBox {
  Eigen::Vector3f lo_W = Eigen::Vector3f::Zero();
  Eigen::Vector3f hi_W = Eigen::Vector3f::Zero();
  Eigen::Vector3f centre_W = Eigen::Vector3f::Zero();
  Eigen::Matrix3f axes_W = Eigen::Matrix3f::Identity();  ///< unit principal axes (columns)
  Eigen::Vector3f half_m = Eigen::Vector3f::Zero();      ///< k-sigma half-extent along each axis
  bool valid = false;  ///< false: the component takes part in no candidate list
};

/// Uniform 3D grid over a fixed point set, for EM neighbourhoods: the points are bucketed by
/// cell once (build), then each EM iteration lists, per occupied cell, the components whose box
/// overlaps that cell (assign). A point only evaluates its cell's list. Not thread-safe.
class CandidateGrid {
 public:
  /// Buckets points into cells of edge cell_m (grown if the grid would exceed max_cells).
  void build(std::span<const Eigen::Vector3f> points_W, float cell_m, std::size_t max_cells);
  /// Rebuilds every occupied cell's candidate list from the components' boxes (index = component).
  void assign(std::span<const AxisBox> boxes);

  /// Number of cells that contain points.
  std::size_t occupiedCells() const { return cell_begin_.empty() ? 0 : cell_begin_.size() - 1; }
  /// Indices (into the built point set) of the points of occupied cell c, contiguous per cell.
  std::span<const std::uint32_t> pointsOf(std::size_t c) const {
    return {order_.data() + cell_begin_[c], order_.data() + cell_begin_[c + 1]};
  }
  /// Positions [first, last) of occupied cell c's points in the cell-sorted order.
  std::pair<std::size_t, std::size_t> positionsOf(std::size_t c) const { return {cell_begin_[c], cell_begin_[c + 1]}; }
  /// Point indices in cell-sorted order (position -> index into the built point set).
  std::span<const std::uint32_t> order() const { return order_; }
  /// Components whose box overlaps occupied cell c (may be empty).
  std::span<const std::uint32_t> candidatesOf(std::size_t c) const {
    return {candidates_.data() + cand_begin_[c], candidates_.data() + cand_begin_[c + 1]};
  }
  /// The edge length actually used, metres.
  float cellSize() const { return cell_m_; }

 private:
  std::array<int, 3> cellRange(float lo, float hi, int axis) const;

  Eigen::Vector3f origin_W_ = Eigen::Vector3f::Zero();
  float cell_m_ = 1.0F;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::int32_t> lookup_;       // linear cell -> occupied cell index or -1
  std::vector<std::uint32_t> cell_of_point_;
  std::vector<std::uint32_t> cell_begin_;  // occupied cell -> first entry in order_
  std::vector<std::uint32_t> order_;       // point indices sorted by occupied cell
  std::vector<std::uint32_t> cand_begin_;
  std::vector<std::uint32_t> candidates_;
};

}  // namespace murmur::mapping
