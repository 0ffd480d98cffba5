# A candidate object proposed by the long-range detector.
string id
string label
geometry_msgs/Point position   # in the header frame of the enclosing CandidateObjectArray
float32 score                  # detector confidence in [0, 1]
float32 reward                 # value of identifying it; 0 means 1
