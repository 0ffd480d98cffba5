# A candidate object proposed by the long-range detector.
string id
string label
geometry_msgs/Point position   # in the header frame of the enclosing CandidateObjectArray
float32 score                  # detector confidence in [0, 1]
float32 reward                 # value of identifying it, in [0.001, 1000]; 0 means 1 (others: dropped with a note)
