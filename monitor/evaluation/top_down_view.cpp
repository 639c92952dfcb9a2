#include "monitor/evaluation/top_down_view.h"

#include <algorithm>

namespace murmur::monitor {

std::string TopDownView::encoded() const {
  std::string out(cells.size(), '0');
  for (std::size_t i = 0; i < cells.size(); ++i) out[i] = static_cast<char>('0' + cells[i]);
  return out;
}

TopDownView topDownView(const EvaluationGrid& grid, int max_pixels, double obstacle_share) {
  const CellLattice lattice = grid.lattice();
  const long nx = lattice.dims[0], ny = lattice.dims[1], nz = lattice.dims[2];
  const long k = std::max<long>(1, (std::max(nx, ny) + std::max(1, max_pixels) - 1) / std::max(1, max_pixels));
  TopDownView view;
  view.width = static_cast<int>((nx + k - 1) / k);
  view.height = static_cast<int>((ny + k - 1) / k);
  view.pixel_m = lattice.resolution_m * static_cast<double>(k);
  view.min_W = lattice.origin_W.head<2>();
  view.cells.assign(static_cast<std::size_t>(view.width) * static_cast<std::size_t>(view.height), TopDownView::kUnknown);
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) {
      long known = 0, occupied = 0;
      for (long z = 0; z < nz; ++z) {
        const std::size_t index = lattice.index(i, j, z);
        if (!grid.isKnown(index)) continue;
        ++known;
        if (grid.isOccupied(index)) ++occupied;
      }
      if (known == 0) continue;
      const auto column = static_cast<double>(occupied) >= obstacle_share * static_cast<double>(known)
                              ? TopDownView::kObstacle
                              : TopDownView::kFree;
      std::uint8_t& pixel = view.cells[static_cast<std::size_t>(j / k) * static_cast<std::size_t>(view.width) +
                                       static_cast<std::size_t>(i / k)];
      pixel = std::max<std::uint8_t>(pixel, column);
    }
  return view;
}

}  // namespace murmur::monitor
