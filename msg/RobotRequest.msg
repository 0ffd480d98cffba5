# One robot of a team call (PlanTeam, SearchTeam).
string id                      # unique in the call; its tf frame is base_frame, default "<id>/base_link"
float64 time_budget            # s, > 0: its mission time from now
string base_frame              # "" = "<id>/base_link"
bool use_start                 # true: plan from `start` instead of the robot's pose in tf
geometry_msgs/Pose start       # map_frame
bool return_home               # false: its plan ends where it is now (or at `start`); true: at `home`
geometry_msgs/Point home       # map_frame
