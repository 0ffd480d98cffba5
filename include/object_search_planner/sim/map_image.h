// Drawing an occupancy grid and per-object colours: shared by the mission report, the
// make_problem CLI's image and anything else that draws a map (OpenCV BGR images).
#pragma once

#include <opencv2/core.hpp>

#include "object_search_planner/mapping/occupancy_grid.h"

namespace osp {

/// BGR grey of a map cell: light grey unknown (< 0), near-white free, dark grey occupied
/// (>= occupied_value).
cv::Scalar mapCellColour(int value, int occupied_value = kOccupiedValue);

/// Paints the cells [x0, x1] x [y0, y1] of `grid` into `img` at `scale` px per cell, rows going
/// up (cell (x0, y1) at pixel (0, 0)); each cell a ceil(scale)-px square at its floored corner.
void drawGridCells(cv::Mat& img, const OccupancyGrid& grid, int x0, int y0, int x1, int y1, double scale,
                   int occupied_value = kOccupiedValue);

/// BGR colour of object i in drawings: 10 distinct colours, cycled.
cv::Scalar objectColour(int i);

}  // namespace osp
