Header header                  # positions are in header.frame_id
CandidateObject[] candidates
