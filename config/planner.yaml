# object_search_planner parameters: the private namespace of object_search_planner_node, and the
# --params file of object_search_make_problem. Units in brackets; defaults as written here.
# Every key is a row of the parameter table (include/object_search_planner/io/parameter_table.h;
# `object_search_params --markdown` prints it, `--check FILE` checks a file); test_params checks
# that this file names only table parameters, with their defaults.

# --- frames and solving (node) ---
map_frame: map                 # frame of the map, candidates are transformed into it
base_frame: base_link          # robot frame; map -> base_frame from tf2 is the start
start_from_tf: true            # false: use ~start (or the map origin)
solver: auto                   # auto | dp | compact-milp | heuristic | dmdp-milp | adaptive | adaptive-milp
planning_timeout: 10.0         # [s] wall-clock limit of a whole call: waiting, building, solving, publishing
max_memory_mb: 1024            # [MiB] memory limit of a call: solvers (best plan kept) and the map (refused above it)
candidate_tf_timeout: 0.05     # [s] how long a candidates message waits for its transform
replan_on_result: true         # replan with the remaining budget on every ObservationResult
dump_dir: ""                   # write problem YAML + plan JSON of every plan here ("" = off)
adaptive_viewpoints_per_object: 3  # adaptive / adaptive-milp keep each object's most probable viewpoints
max_looks: 0                   # adaptive / adaptive-milp: observations of one object at most (0 = no cap)
online_policy: replan          # replan | replan-multi: a plan may look at an object again after a miss
team_solver: auto              # auto | heuristic | branch-price: plan_team calls whose solver is ""
robot_timeout: 10.0            # [s] a team robot without a pose (tf) this long is lost: its objects go to the others
inject_cbc_fault: ""           # tests only: abort | segfault | hang in every CBC child

# --- robot and map ---
speed: 0.5                     # [m/s] travel time = grid path length / speed + turn / angular_speed
angular_speed: 1.5             # [rad/s] finite > 0; turn = |yaw of the next pose - yaw of this one| (none back to the end)
robot_radius: 0.2              # [m] inflation of obstacles (distance transform)
allow_unknown: false           # unknown cells traversable?
planning_resolution: 0.0       # [m] planning grid; 0 = map resolution up to max_planning_cells
max_planning_cells: 150000     # automatic coarsening keeps the planning grid below this
obstacle_height: 2.0           # [m] walls of the 2D map extruded into the OcTree
octomap_resolution: 0.1        # [m] OcTree voxel size

# --- viewpoints ---
min_range: 0.6                 # [m] innermost ring around a candidate
max_range: 2.0                 # [m] outermost ring
range_step: 0.35               # [m] between rings
angle_step: 15.0               # [deg] between poses on a ring
sensor_height: 1.0             # [m] camera above the floor (ray-cast origin)
object_radius: 0.15            # [m] voxels this close to the candidate are the object itself
ignore_unknown: true           # unknown voxels do not block the line of sight
# p_success = p_max * exp(-(d - optimal_range)^2 / (2 range_sigma^2)) * cos(elevation) [* score]
optimal_range: 1.0             # [m]
range_sigma: 0.6               # [m]
max_elevation: 60.0            # [deg] steeper views are rejected
p_max: 0.95
min_p_success: 0.05            # viewpoints below are dropped
use_detection_score: true      # multiply p by the detector's score
observe_time: 3.0              # [s] per observation
max_viewpoints_per_object: 6
max_viewpoints_total: 2000     # above it, each object keeps its best viewpoints first (matrix ~ its square)
min_separation: 30.0           # [deg] bearing between two kept viewpoints of one candidate
skip_candidates_in_obstacles: true
