#pragma once

#include <string>

#include "monitor/evaluation/evaluation_grid.h"

namespace murmur::monitor {

/// Outcome of writing a grid file.
enum class GridFileStatus { kOk, kCannotOpen, kWriteFailed };

/// Writes the evaluation grid as an OctoMap .bt file (open it with octovis). The one place the
/// evaluation module touches the file system.
GridFileStatus writeGridBt(const EvaluationGrid& grid, const std::string& path);

}  // namespace murmur::monitor
