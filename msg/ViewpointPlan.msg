Header header
Viewpoint[] viewpoints         # in visiting order; the return to the start is implicit
float64 time_budget            # s
float64 mission_time           # s, including the return to the start
float64 expected_reward
uint32 objects
string solver
string status                  # optimal | feasible | infeasible | not solved (refused, or no plan before a limit)
