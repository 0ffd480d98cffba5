# One planned observation: go to pose, observe object_id for observe_time seconds.
string object_id
string viewpoint_id            # "<object_id>#<k>": k = the pose's index among the candidate's sampled poses
                               # (stable while the map and the candidate stay); results quote it
geometry_msgs/Pose pose
float64 observe_time           # s
float64 p_success              # identification probability from this pose
float64 arrival_time           # s after the plan starts
float64 departure_time         # s after the plan starts
