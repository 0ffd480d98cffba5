// The Coin side of the compact arc model's subtour cuts, shared by compact_milp.cpp and bounds.cpp.
// Internal to the solvers library (not installed): no public header names a Coin type.
#pragma once

#include <vector>

#include <coin/OsiRowCut.hpp>

#include "object_search_planner/core/solvers/compact_milp.h"

namespace osp {

/// The cut x(delta-(S)) - y_k >= 0 as a row over a model's columns: y_col per node (the start's
/// unused), arc_col dense n x n, -1 where an arc has no column.
OsiRowCut subtourRow(std::size_t num_nodes, const std::vector<int>& y_col, const std::vector<int>& arc_col,
                     const SubtourCut& cut);

}  // namespace osp
