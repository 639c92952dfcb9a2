#include "monitor/evaluation/grid_file.h"

#include <fstream>

namespace murmur::monitor {

GridFileStatus writeGridBt(const EvaluationGrid& grid, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return GridFileStatus::kCannotOpen;
  const std::string bytes = grid.toBinaryBt();
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  return out ? GridFileStatus::kOk : GridFileStatus::kWriteFailed;
}

}  // namespace murmur::monitor
