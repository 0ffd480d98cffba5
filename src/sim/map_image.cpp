#include "object_search_planner/sim/map_image.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace osp {

cv::Scalar mapCellColour(int value, int occupied_value) {
  return value < 0                 ? cv::Scalar(205, 205, 205)
         : value >= occupied_value ? cv::Scalar(40, 40, 40)
                                   : cv::Scalar(250, 250, 250);
}

void drawGridCells(cv::Mat& img, const OccupancyGrid& grid, int x0, int y0, int x1, int y1, double scale,
                   int occupied_value) {
  const int side = static_cast<int>(std::ceil(scale));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const int px = static_cast<int>((x - x0) * scale), py = static_cast<int>((y1 - y) * scale);
      cv::rectangle(img, cv::Rect(px, py, side, side), mapCellColour(grid.at(x, y), occupied_value), cv::FILLED);
    }
}

cv::Scalar objectColour(int i) {
  static const cv::Scalar palette[] = {{40, 40, 220},  {40, 160, 40}, {220, 120, 30}, {200, 40, 200}, {30, 200, 220},
                                       {120, 60, 160}, {0, 140, 255}, {160, 160, 0},  {90, 90, 255},  {60, 200, 120}};
  return palette[((i % 10) + 10) % 10];
}

}  // namespace osp
