# The simulated mission (launch/demo.launch): private parameters of its nodes, loaded last so
# they override config/planner.yaml; matched to the simulator's robot and camera.
object_search_planner:
  sensor_height: 0.3           # [m] the simulated camera's mount height
  speed: 0.5                   # [m/s] the simulator drives at this speed
  angular_speed: 1.5           # [rad/s] and turns at this rate
  min_range: 0.9               # [m] closer, the 0.3 m-high camera cuts the cup's bottom off (SIFT: 6-7
  max_range: 1.3               #     inliers at 0.6-0.7 m, 13-24 at 0.8-1.3 m; object_search_sim_view)
  range_step: 0.2
  optimal_range: 1.0
  range_sigma: 0.5
  observe_time: 1.0            # [s] settle (0.8) + identify: 0.8-1.4 s measured in the demo (mission.json legs)
  planning_timeout: 5.0
  replan_on_result: false      # the executor replans after every observation itself
object_search_sim:
  time_factor: 4.0             # simulated seconds per wall second
  camera_rate: 3.0             # [Hz] simulated time
  camera: {width: 480, height: 360, hfov: 60.0, mount_height: 0.3, max_range: 8.0, noise: 2.0, depth_noise: 0.005}
  speed: 0.5
  angular_speed: 1.5
object_search_detector:
  fusion_radius: 0.4
  min_hits: 3
object_search_identifier:
  identify_on_arrival: false   # the executor calls ~identify
  min_inliers: 10              # targets give 13-77 inliers from 0.9-1.3 m, decoys 0-7
  inconclusive_inliers: 6      # 6-9 inliers: FAILED, so the planner looks again from elsewhere
object_search_executor:
  look_around: true
  look_around_steps: 4
  settle_time: 1.0
  observe_settle_time: 0.8
  planning_timeout: 5.0
