Header header                  # stamp: when the look ended
string object_id
string robot_id                # "" = the one robot of a one-robot mission
string viewpoint_id            # the plan's Viewpoint.viewpoint_id looked from; "" = matched by pose (older callers)
uint8 IDENTIFIED=0
uint8 REJECTED=1
uint8 FAILED=2                 # the look did not decide: that viewpoint is used up
uint8 UNREACHED=3              # an executor's: the drive to the viewpoint was aborted, no look (twice in a row: the robot is lost)
uint8 result
