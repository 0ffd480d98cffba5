# One plan per robot, in the order of robot_ids; no object is in two plans.
Header header                  # stamp: the state the plans start from (results up to then included)
string[] robot_ids
ViewpointPlan[] plans          # plans[k] is robot_ids[k]'s; times from header.stamp
float64 expected_reward        # the team's
float64 makespan               # s, the latest return
uint32 objects                 # planned objects over the team
string solver
string status                  # optimal | feasible | infeasible | not solved
string[] lost_robots           # robots out of the mission (their objects went back to the others)
uint32 replans                 # team replans since the mission's call
string message
