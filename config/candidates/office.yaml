# Candidates seen by the colour-histogram detector on the TurtleBot3 office map
# (data/maps/turtlebot3_office_real). Positions in the map frame, z = object height (m).
frame_id: map
start: {x: -0.38, y: 0.98, yaw: 0.0}
candidates:
  - {id: red_mug_1, label: red_mug, x: 0.62, y: 2.03, z: 0.75, score: 0.8}
  - {id: box_1, label: box, x: -2.02, y: -2.97, z: 0.4, score: 0.7, reward: 2.0}
  - {id: red_mug_2, label: red_mug, x: 6.07, y: -0.53, z: 0.75, score: 0.6}
  - {id: bottle_1, label: bottle, x: 0.88, y: -3.88, z: 0.9, score: 0.9}
  - {id: box_2, label: box, x: 6.43, y: -2.32, z: 0.3, score: 0.5}
  - {id: bottle_2, label: bottle, x: -1.12, y: -8.62, z: 0.9, score: 0.75}
