// The bundled office map with the shipped planner parameters and candidates: a real map for the
// tests that build problems from one.
#pragma once

#include <memory>
#include <string>

#include "object_search_planner/io/planner_params.h"
#include "object_search_planner/mapping/occupancy_grid.h"
#include "object_search_planner/mapping/octomap_world.h"
#include "object_search_planner/mapping/viewpoint_generator.h"

namespace osp {

struct Office {
  OccupancyGrid grid;
  ProblemBuildOptions options;
  CandidatesFile candidates;
  std::shared_ptr<OctomapWorld> world;
  Office() {
    grid = readMapServerYaml(std::string(OSP_TEST_DATA_DIR) + "/maps/turtlebot3_office_real/map_office_raw.yaml");
    options = readBuildOptions(std::string(OSP_CONFIG_DIR) + "/planner.yaml");
    candidates = readCandidatesFile(std::string(OSP_CONFIG_DIR) + "/candidates/office.yaml");
    world = std::make_shared<OctomapWorld>(
        OctomapWorld::fromGrid(grid, options.obstacle_height, options.octomap_resolution));
  }
};

}  // namespace osp
