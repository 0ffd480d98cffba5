# Three objects along a corridor with a one-way door: the travel-time matrix is asymmetric
# and breaks the triangle inequality (index 0 = start, then viewpoints object by object).
name: corridor_asymmetric
budget: 40.0
start: {x: 0.0, y: 0.0}
objects:
  - id: printer
    viewpoints:
      - {x: 5.0, y: 0.0, observe_time: 2.0}
  - id: plant
    viewpoints:
      - {x: 10.0, y: 0.0, observe_time: 1.0, p_success: 0.8}
      - {x: 10.0, y: 2.0, observe_time: 1.0}
  - id: extinguisher
    reward: 2.0
    viewpoints:
      - {x: 15.0, y: 0.0, observe_time: 3.0}
travel_time:
  - [0.0,  5.0, 10.0, 12.0, 15.0]
  - [9.0,  0.0,  5.0,  6.0, 10.0]
  - [14.0, 5.0,  0.0,  2.0,  5.0]
  - [20.0, 7.0,  2.0,  0.0,  6.0]
  - [4.0,  9.0,  5.0,  6.0,  0.0]
