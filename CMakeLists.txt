cmake_minimum_required(VERSION 3.10)
project(object_search_planner)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# OSP_CORE_ONLY builds the ROS-free core, its CLIs, unit tests and benchmarks with plain CMake
# (used by the sanitizer and fuzzer builds); the default is the full catkin package.
option(OSP_CORE_ONLY "Build only the ROS-free core (no catkin)" OFF)
option(OSP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(OSP_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(OSP_BENCH "Build the benchmark programs" ON)

if(OSP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The project's own targets build without warnings (CI would fail on one); OSP_WERROR=OFF to try a
# newer compiler.
option(OSP_WERROR "Treat warnings as errors" ON)
add_compile_options(-Wall -Wextra -Wshadow)
if(OSP_WERROR)
  add_compile_options(-Werror)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
find_package(octomap REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

get_filename_component(OSP_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}" REALPATH)
get_filename_component(OSP_SHARED_DIR "${OSP_SOURCE_DIR}/../shared" ABSOLUTE)

set(ROS_COMPONENTS
  roscpp roslib rosbag std_msgs geometry_msgs nav_msgs sensor_msgs visualization_msgs
  tf2 tf2_ros tf2_geometry_msgs message_filters actionlib actionlib_msgs move_base_msgs cv_bridge rosgraph_msgs
  std_srvs dynamic_reconfigure diagnostic_updater diagnostic_msgs)

if(NOT OSP_CORE_ONLY)
  find_package(catkin REQUIRED COMPONENTS ${ROS_COMPONENTS} message_generation rostest)
  add_message_files(FILES
    CandidateObject.msg CandidateObjectArray.msg Viewpoint.msg ViewpointPlan.msg ObservationResult.msg
    RobotRequest.msg TeamPlan.msg)
  add_service_files(FILES PlanSearch.srv Identify.srv PlanTeam.srv RobotLost.srv)
  add_action_files(FILES PlanSearch.action)
  generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES ${PROJECT_NAME}_ros ${PROJECT_NAME}_io ${PROJECT_NAME}_sim ${PROJECT_NAME}_stochastic
      ${PROJECT_NAME}_perception ${PROJECT_NAME}_mapping ${PROJECT_NAME}_solvers ${PROJECT_NAME}_model
    CATKIN_DEPENDS ${ROS_COMPONENTS} message_runtime)
else()
  enable_testing()
  set(CATKIN_PACKAGE_BIN_DESTINATION bin)
endif()

# ---------------------------------------------------------------- core libraries (no ROS headers)
# The core in layers (doc/DESIGN.md section 2), each linking the layers below it and only the
# third-party libraries it uses; nothing links upwards:
#   model <- solvers <- stochastic          model <- mapping <- sim
#   model <- perception                     solvers + mapping <- io
# CBC/CLP are private to the solvers: their headers and the CBC driver (src/core/solvers/*.h)
# stay inside it, and no public header names a Coin type (checked below). The executables, tests
# and ROS targets link the umbrella ${PROJECT_NAME}_core.

# model: the problem, teams, plans and policies (their exact evaluation); geometry.h, errors.h
add_library(${PROJECT_NAME}_model
  src/core/problem.cpp
  src/core/team.cpp
  src/core/stochastic/policy.cpp)
target_include_directories(${PROJECT_NAME}_model PUBLIC include)

# solvers: every solver makeSolver names (the adaptive ones too), the team solvers, bounds, CBC
add_library(${PROJECT_NAME}_solvers
  src/core/isolation.cpp
  src/core/dmdp.cpp
  src/core/iterative.cpp
  src/core/random_problem.cpp
  src/core/solvers/solver.cpp
  src/core/solvers/dp.cpp
  src/core/solvers/cbc_milp.cpp
  src/core/solvers/dmdp_milp.cpp
  src/core/solvers/insertion.cpp
  src/core/solvers/heuristic.cpp
  src/core/solvers/vns_moves.cpp
  src/core/solvers/compact_milp.cpp
  src/core/solvers/arc_model.cpp
  src/core/solvers/bounds.cpp
  src/core/solvers/team_solver.cpp
  src/core/solvers/team_heuristic.cpp
  src/core/solvers/team_auto.cpp
  src/core/solvers/team_branch_price.cpp
  src/core/stochastic/adaptive.cpp
  src/core/stochastic/adaptive_milp.cpp)
target_include_directories(${PROJECT_NAME}_solvers PRIVATE src)
target_link_libraries(${PROJECT_NAME}_solvers PUBLIC ${PROJECT_NAME}_model PRIVATE PkgConfig::CBC)

# stochastic: online policies, following a policy, Monte-Carlo simulation (solvers by name)
add_library(${PROJECT_NAME}_stochastic
  src/core/stochastic/policy_follower.cpp
  src/core/stochastic/online_policies.cpp
  src/core/stochastic/simulate.cpp
  src/core/stochastic/team_simulate.cpp)
target_link_libraries(${PROJECT_NAME}_stochastic PUBLIC ${PROJECT_NAME}_solvers)

# mapping: grids, OctoMap, viewpoints and travel times -> SearchProblem / TeamProblem
add_library(${PROJECT_NAME}_mapping
  src/mapping/occupancy_grid.cpp
  src/mapping/grid_paths.cpp
  src/mapping/octomap_world.cpp
  src/mapping/viewpoint_generator.cpp
  src/mapping/sensor_model.cpp
  src/mapping/motion_model.cpp)
target_include_directories(${PROJECT_NAME}_mapping PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_mapping PUBLIC ${PROJECT_NAME}_model ${OCTOMAP_LIBRARIES}
  PRIVATE opencv_imgcodecs opencv_imgproc yaml-cpp Threads::Threads)

# perception: colour-histogram detection, candidate fusion, SIFT identification
add_library(${PROJECT_NAME}_perception
  src/perception/colour_histogram.cpp
  src/perception/sift_identifier.cpp
  src/perception/candidate_fusion.cpp)
target_include_directories(${PROJECT_NAME}_perception PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_perception PUBLIC ${PROJECT_NAME}_model opencv_core opencv_features2d
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d yaml-cpp)

# io: problem and team files (YAML, SOP, TOP), plan JSON, the parameter table and config files
add_library(${PROJECT_NAME}_io
  src/io/problem_yaml.cpp
  src/io/sop_format.cpp
  src/io/top_format.cpp
  src/io/team_file.cpp
  src/io/plan_json.cpp
  src/io/problem_file.cpp
  src/io/planner_params.cpp
  src/io/parameter_table.cpp)
target_link_libraries(${PROJECT_NAME}_io PUBLIC ${PROJECT_NAME}_solvers ${PROJECT_NAME}_mapping
  nlohmann_json::nlohmann_json PRIVATE yaml-cpp)

# sim: the simulated world and camera, map images, mission reports
add_library(${PROJECT_NAME}_sim
  src/sim/sim_world.cpp
  src/sim/scene_renderer.cpp
  src/sim/mission_report.cpp
  src/sim/map_image.cpp
  src/sim/sim_robots.cpp)
target_include_directories(${PROJECT_NAME}_sim PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_sim PUBLIC ${PROJECT_NAME}_mapping opencv_core nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc opencv_imgcodecs yaml-cpp)

# session: a mission as the planner and the executors see it (PlanningSession: candidates, results,
# robots, team replans; MissionStateMachine: one executor's decisions), ROS-free
add_library(${PROJECT_NAME}_session
  src/session/planning_session.cpp
  src/session/online_plan.cpp
  src/session/mission_state_machine.cpp)
target_link_libraries(${PROJECT_NAME}_session PUBLIC ${PROJECT_NAME}_stochastic ${PROJECT_NAME}_mapping)

set(OSP_CORE_LAYERS model solvers stochastic mapping perception io sim session)
set(OSP_CORE_LIBRARIES)
foreach(layer ${OSP_CORE_LAYERS})
  list(APPEND OSP_CORE_LIBRARIES ${PROJECT_NAME}_${layer})
  # A shared layer (the catkin build) must resolve every symbol in the layers it links: a
  # reference upwards fails its link instead of working by luck of the link order.
  if(BUILD_SHARED_LIBS AND NOT OSP_SANITIZE)
    target_link_options(${PROJECT_NAME}_${layer} PRIVATE -Wl,--no-undefined)
  endif()
endforeach()
# The umbrella: every layer, plus what the old single core target gave its users (the CLIs, tests
# and nodes call OpenCV and yaml-cpp themselves), CBC excepted.
add_library(${PROJECT_NAME}_core INTERFACE)
target_link_libraries(${PROJECT_NAME}_core INTERFACE ${OSP_CORE_LIBRARIES} ${OpenCV_LIBS} yaml-cpp Threads::Threads)

# No public header may include a Coin (CBC/CLP/Osi/Cgl) header: CBC is the solvers' private affair.
file(GLOB_RECURSE OSP_PUBLIC_HEADERS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.h")
foreach(header ${OSP_PUBLIC_HEADERS})
  file(STRINGS "${header}" coin_includes REGEX "^#include [<\"]coin/")
  if(coin_includes)
    message(FATAL_ERROR "${header} includes a Coin header (${coin_includes}): keep CBC inside the solvers "
      "library (src/core/solvers/*.h)")
  endif()
endforeach()

# ---------------------------------------------------------------- command-line tools
add_executable(object_search_solve src/tools/solve_main.cpp)
target_link_libraries(object_search_solve ${PROJECT_NAME}_core)
add_executable(object_search_evaluate src/tools/evaluate_main.cpp)
target_link_libraries(object_search_evaluate ${PROJECT_NAME}_core)
add_executable(object_search_detect src/tools/detect_main.cpp)
target_link_libraries(object_search_detect ${PROJECT_NAME}_core)
add_executable(object_search_identify src/tools/identify_main.cpp)
target_link_libraries(object_search_identify ${PROJECT_NAME}_core)
add_executable(object_search_make_problem src/tools/make_problem_main.cpp)
add_executable(object_search_sim_view src/tools/sim_view_main.cpp)
target_link_libraries(object_search_sim_view ${PROJECT_NAME}_core)
target_link_libraries(object_search_make_problem ${PROJECT_NAME}_core)
add_executable(object_search_params src/tools/params_main.cpp)
target_link_libraries(object_search_params ${PROJECT_NAME}_core)

# ---------------------------------------------------------------- ROS library and nodes
if(NOT OSP_CORE_ONLY)
  # Every node's class; the src/nodes/*_main.cpp only construct and spin them.
  add_library(${PROJECT_NAME}_ros src/ros/conversions.cpp src/ros/planner_node.cpp src/ros/planner_team.cpp
    src/ros/parameter_reconfigure.cpp src/ros/planner_diagnostics.cpp
    src/ros/executor_node.cpp src/ros/identifier_node.cpp src/ros/detector_node.cpp src/ros/sim_node.cpp
    src/ros/scenario_publisher_node.cpp)
  target_include_directories(${PROJECT_NAME}_ros PUBLIC include ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
  add_executable(object_search_planner_node src/nodes/planner_main.cpp)
  target_link_libraries(object_search_planner_node ${PROJECT_NAME}_ros)
  add_executable(object_search_detector_node src/nodes/detector_main.cpp)
  target_link_libraries(object_search_detector_node ${PROJECT_NAME}_ros)
  add_dependencies(object_search_detector_node ${PROJECT_NAME}_generate_messages_cpp)
  add_executable(object_search_identifier_node src/nodes/identifier_main.cpp)
  target_link_libraries(object_search_identifier_node ${PROJECT_NAME}_ros)
  add_dependencies(object_search_identifier_node ${PROJECT_NAME}_generate_messages_cpp)
  add_executable(object_search_scenario_publisher src/nodes/scenario_publisher_main.cpp)
  target_link_libraries(object_search_scenario_publisher ${PROJECT_NAME}_ros)
  add_executable(object_search_sim_node src/nodes/sim_main.cpp)
  target_link_libraries(object_search_sim_node ${PROJECT_NAME}_ros)
  add_executable(object_search_executor_node src/nodes/executor_main.cpp)
  target_link_libraries(object_search_executor_node ${PROJECT_NAME}_ros)
  add_dependencies(object_search_executor_node ${PROJECT_NAME}_generate_messages_cpp)
endif()

# ---------------------------------------------------------------- unit tests (core only)
set(OSP_TEST_DEFS
  OSP_TEST_DATA_DIR="${OSP_SOURCE_DIR}/test/data"
  OSP_CONFIG_DIR="${OSP_SOURCE_DIR}/config"
  OSP_SHARED_DIR="${OSP_SHARED_DIR}"
  OSP_SOLVE_CLI="$<TARGET_FILE:object_search_solve>"
  OSP_EVALUATE_CLI="$<TARGET_FILE:object_search_evaluate>"
  OSP_MAKE_PROBLEM_CLI="$<TARGET_FILE:object_search_make_problem>"
  OSP_SIM_VIEW_CLI="$<TARGET_FILE:object_search_sim_view>")

function(osp_unit_test name)
  if(OSP_CORE_ONLY)
    find_package(GTest REQUIRED)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} ${PROJECT_NAME}_core GTest::gtest GTest::gtest_main)
    add_test(NAME ${name} COMMAND ${name})
  else()
    catkin_add_gtest(${name} ${ARGN})
    target_link_libraries(${name} ${PROJECT_NAME}_core GTest::gtest_main)
  endif()
  target_include_directories(${name} PRIVATE test/unit)
  target_compile_definitions(${name} PRIVATE ${OSP_TEST_DEFS})
endfunction()

if(OSP_CORE_ONLY OR CATKIN_ENABLE_TESTING)
  osp_unit_test(test_problem test/unit/test_problem.cpp)
  osp_unit_test(test_deadline test/unit/test_deadline.cpp)
  osp_unit_test(test_team test/unit/test_team.cpp)
  osp_unit_test(test_motion test/unit/test_motion.cpp)
  osp_unit_test(test_team_exact test/unit/test_team_exact.cpp)
  osp_unit_test(test_io test/unit/test_io.cpp)
  osp_unit_test(test_random_cluster test/unit/test_random_cluster.cpp)
  osp_unit_test(test_dp test/unit/test_dp.cpp)
  osp_unit_test(test_dmdp_milp test/unit/test_dmdp_milp.cpp)
  osp_unit_test(test_scalable test/unit/test_scalable.cpp)
  osp_unit_test(test_object_bound test/unit/test_object_bound.cpp)
  osp_unit_test(test_arc_model test/unit/test_arc_model.cpp)
  # The arc model is internal to the solvers library (Coin types): its test reaches inside.
  target_include_directories(test_arc_model PRIVATE src)
  target_link_libraries(test_arc_model PkgConfig::CBC)
  osp_unit_test(test_mapping test/unit/test_mapping.cpp)
  osp_unit_test(test_perception test/unit/test_perception.cpp)
  osp_unit_test(test_sim test/unit/test_sim.cpp)
  osp_unit_test(test_robustness test/unit/test_robustness.cpp)
  osp_unit_test(test_policy test/unit/test_policy.cpp)
  osp_unit_test(test_mission_state_machine test/unit/test_mission_state_machine.cpp)
  osp_unit_test(test_planning_session test/unit/test_planning_session.cpp)
  osp_unit_test(test_online_plan test/unit/test_online_plan.cpp)
  osp_unit_test(test_adaptive test/unit/test_adaptive.cpp)
  osp_unit_test(test_adaptive_milp test/unit/test_adaptive_milp.cpp)
  osp_unit_test(test_stochastic_sim test/unit/test_stochastic_sim.cpp)
  osp_unit_test(test_cli test/unit/test_cli.cpp)
  osp_unit_test(test_params test/unit/test_params.cpp)
  osp_unit_test(test_team_report test/unit/test_team_report.cpp)
  osp_unit_test(test_team_sim test/unit/test_team_sim.cpp)
  target_compile_definitions(test_params PRIVATE OSP_README="${OSP_SOURCE_DIR}/doc/ros.md"
    OSP_PARAMS_CLI="$<TARGET_FILE:object_search_params>")
  add_dependencies(test_params object_search_params)
  add_dependencies(test_cli object_search_solve object_search_evaluate object_search_make_problem object_search_sim_view
    object_search_detect object_search_identify)
endif()

# ---------------------------------------------------------------- rostests (nodes, topics, bags)
if(NOT OSP_CORE_ONLY AND CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_executable(test_planner_node EXCLUDE_FROM_ALL test/ros/test_planner_node.cpp)
  target_link_libraries(test_planner_node ${PROJECT_NAME}_core ${catkin_LIBRARIES} GTest::gtest)
  add_dependencies(test_planner_node ${PROJECT_NAME}_generate_messages_cpp)
  add_dependencies(test_planner_node ${PROJECT_NAME}_generate_messages_cpp object_search_planner_node
    object_search_scenario_publisher)
  add_dependencies(tests test_planner_node)
  target_include_directories(test_planner_node PRIVATE ${catkin_INCLUDE_DIRS})
  add_executable(test_detector_node EXCLUDE_FROM_ALL test/ros/test_detector_node.cpp)
  target_link_libraries(test_detector_node ${PROJECT_NAME}_core ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(test_detector_node PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_detector_node object_search_detector_node ${PROJECT_NAME}_generate_messages_cpp)
  add_dependencies(tests test_detector_node)
  add_rostest(test/ros/detector.test DEPENDENCIES test_detector_node)
  add_executable(test_identifier_node EXCLUDE_FROM_ALL test/ros/test_identifier_node.cpp)
  target_link_libraries(test_identifier_node ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(test_identifier_node PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_identifier_node object_search_identifier_node ${PROJECT_NAME}_generate_messages_cpp)
  add_dependencies(tests test_identifier_node)
  add_rostest(test/ros/identifier.test DEPENDENCIES test_identifier_node)
  add_rostest(test/ros/planner.test DEPENDENCIES test_planner_node)
  add_rostest(test/ros/planner_bag.test DEPENDENCIES test_planner_node)
  add_rostest(test/ros/planner_stress.test DEPENDENCIES test_planner_node)
  add_executable(test_planner_team EXCLUDE_FROM_ALL test/ros/test_planner_team.cpp)
  target_link_libraries(test_planner_team ${PROJECT_NAME}_core ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(test_planner_team PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_planner_team ${PROJECT_NAME}_generate_messages_cpp object_search_planner_node)
  add_dependencies(tests test_planner_team)
  add_rostest(test/ros/planner_team.test DEPENDENCIES test_planner_team)
  add_executable(test_planner_reconfigure EXCLUDE_FROM_ALL test/ros/test_planner_reconfigure.cpp)
  target_link_libraries(test_planner_reconfigure ${PROJECT_NAME}_core ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(test_planner_reconfigure PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_planner_reconfigure ${PROJECT_NAME}_generate_messages_cpp object_search_planner_node
    object_search_scenario_publisher)
  add_dependencies(tests test_planner_reconfigure)
  add_rostest(test/ros/planner_reconfigure.test DEPENDENCIES test_planner_reconfigure)
  add_executable(test_mission_node EXCLUDE_FROM_ALL test/ros/test_mission_node.cpp)
  target_link_libraries(test_mission_node ${PROJECT_NAME}_core ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(test_mission_node PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_mission_node ${PROJECT_NAME}_generate_messages_cpp object_search_sim_node
    object_search_executor_node object_search_detector_node object_search_identifier_node object_search_planner_node)
  add_dependencies(tests test_mission_node)
  add_rostest(test/ros/mission_bag.test DEPENDENCIES test_mission_node)
  add_rostest(test/ros/mission.test DEPENDENCIES test_mission_node)
  add_rostest(test/ros/mission_team.test DEPENDENCIES test_mission_node)
  add_rostest(test/ros/mission_tiny_budget.test DEPENDENCIES test_mission_node)
  foreach(budget 18 20 25)  # several missions: the budget must hold on every one
    add_rostest(test/ros/mission_tight_budget.test ARGS budget:=${budget} DEPENDENCIES test_mission_node)
  endforeach()
endif()

# ---------------------------------------------------------------- fuzzers and benchmarks
if(OSP_FUZZ)
  foreach(target fuzz_problem_yaml fuzz_sop)
    add_executable(${target} test/fuzz/${target}.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${target} ${PROJECT_NAME}_core)
  endforeach()
endif()

if(OSP_BENCH)
  add_executable(bench_sop bench/bench_sop.cpp)
  target_link_libraries(bench_sop ${PROJECT_NAME}_core)
  target_compile_definitions(bench_sop PRIVATE OSP_SHARED_DIR="${OSP_SHARED_DIR}")
  add_executable(bench_team bench/bench_team.cpp)
  target_link_libraries(bench_team ${PROJECT_NAME}_core)
  target_compile_definitions(bench_team PRIVATE OSP_SHARED_DIR="${OSP_SHARED_DIR}")
  add_executable(bench_team_exact bench/bench_team_exact.cpp)
  target_link_libraries(bench_team_exact ${PROJECT_NAME}_core)
  target_compile_definitions(bench_team_exact PRIVATE OSP_SHARED_DIR="${OSP_SHARED_DIR}")
  add_executable(make_random_cluster bench/make_random_cluster.cpp)
  target_link_libraries(make_random_cluster ${PROJECT_NAME}_core)
  target_compile_definitions(make_random_cluster PRIVATE OSP_SHARED_DIR="${OSP_SHARED_DIR}")
  add_executable(bench_mapping bench/bench_mapping.cpp)
  target_link_libraries(bench_mapping ${PROJECT_NAME}_core)
  add_executable(bench_missions bench/bench_missions.cpp)
  target_link_libraries(bench_missions ${PROJECT_NAME}_core)
  add_executable(bench_bounds bench/bench_bounds.cpp)
  target_link_libraries(bench_bounds ${PROJECT_NAME}_core)
  add_executable(bench_perception bench/bench_perception.cpp)
  target_link_libraries(bench_perception ${PROJECT_NAME}_core)
  add_executable(bench_paper bench/bench_paper.cpp)
  target_link_libraries(bench_paper ${PROJECT_NAME}_core)
  # Google Benchmark (libbenchmark-dev, from scripts/setup); without it only bench_adaptive is skipped.
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_adaptive bench/bench_adaptive.cpp)
    target_link_libraries(bench_adaptive ${PROJECT_NAME}_core benchmark::benchmark)
  else()
    message(WARNING "Google Benchmark not found (apt install libbenchmark-dev): bench_adaptive is not built")
  endif()
  add_executable(bench_stochastic bench/bench_stochastic.cpp)
  target_link_libraries(bench_stochastic ${PROJECT_NAME}_core)
  target_include_directories(bench_stochastic PRIVATE test/unit)  # the exact references of the tests
endif()

# Everything a user runs or loads: every node and CLI, the launch files and the configs with
# the data they name (data/: never test/data), the rviz setup and the interface definitions.
if(NOT OSP_CORE_ONLY)
  install(TARGETS ${OSP_CORE_LIBRARIES} ${PROJECT_NAME}_ros
    object_search_solve object_search_evaluate object_search_make_problem object_search_params object_search_detect
    object_search_identify object_search_sim_view object_search_planner_node object_search_scenario_publisher
    object_search_detector_node object_search_identifier_node object_search_sim_node object_search_executor_node
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  install(DIRECTORY launch config rviz data msg srv action DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
endif()

# ---------------------------------------------------------------- issue 24: the team's simulator side
# The fusion node (several detectors' candidates -> one set) and the multi-robot simulator rostest.
if(NOT OSP_CORE_ONLY)
  add_executable(object_search_fusion_node src/nodes/fusion_main.cpp src/ros/fusion_node.cpp)
  target_link_libraries(object_search_fusion_node ${PROJECT_NAME}_ros)
  add_dependencies(object_search_fusion_node ${PROJECT_NAME}_generate_messages_cpp)
  install(TARGETS object_search_fusion_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  if(CATKIN_ENABLE_TESTING)
    add_executable(test_team_sim_node EXCLUDE_FROM_ALL test/ros/test_team_sim_node.cpp)
    target_link_libraries(test_team_sim_node ${PROJECT_NAME}_core ${catkin_LIBRARIES} GTest::gtest)
    target_include_directories(test_team_sim_node PRIVATE ${catkin_INCLUDE_DIRS})
    add_dependencies(test_team_sim_node ${PROJECT_NAME}_generate_messages_cpp object_search_sim_node
      object_search_fusion_node object_search_detector_node object_search_identifier_node)
    add_dependencies(tests test_team_sim_node)
    add_rostest(test/ros/team_sim.test DEPENDENCIES test_team_sim_node)
    add_rostest(test/ros/team_launch.test DEPENDENCIES test_team_sim_node)
  endif()
endif()
