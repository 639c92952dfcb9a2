#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor/evaluation/evaluation_grid.h"

namespace murmur::monitor {

/// What the evaluation grid knows, seen from above: per pixel unknown, free or obstacle, for the
/// dashboard's map (walls dark, free light, unknown grey). A column of cells (one x, y, all z)
/// is an obstacle when at least `obstacle_share` of its known cells are occupied (a wall's face
/// is occupied over its height; a room's floor and ceiling are two cells of a mostly free
/// column), free when it has known cells otherwise, unknown when it has none. A pixel holds
/// k x k columns and is an obstacle if any of them is, else free if any is. The rule needs no
/// floor or ceiling height, so halls, offices and sloping tunnels read the same way.
struct TopDownView {
  enum Cell : std::uint8_t { kUnknown = 0, kFree = 1, kObstacle = 2 };
  int width = 0;                                 ///< pixels along x
  int height = 0;                                ///< pixels along y
  double pixel_m = 0.0;                          ///< pixel edge
  Eigen::Vector2d min_W = Eigen::Vector2d::Zero();  ///< corner of pixel (0, 0): the grid's x and y minimum
  std::vector<std::uint8_t> cells;               ///< width x height, row by row from y minimum

  Cell at(int x, int y) const { return static_cast<Cell>(cells[static_cast<std::size_t>(y) * width + x]); }
  /// One character per pixel ('0' unknown, '1' free, '2' obstacle), rows from y minimum.
  std::string encoded() const;
};

/// The top-down view of `grid` with at most `max_pixels` pixels along its longer side
/// (k = ceil(cells / max_pixels) columns per pixel edge).
TopDownView topDownView(const EvaluationGrid& grid, int max_pixels = 400, double obstacle_share = 0.5);

}  // namespace murmur::monitor
