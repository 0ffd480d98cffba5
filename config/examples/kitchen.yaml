# A small kitchen: five candidate objects seen from far away by the colour-histogram detector,
# two or three viewpoints each. Travel times are Euclidean distance / speed.
name: kitchen
budget: 60.0            # s
speed: 0.5              # m/s
start: {x: 0.0, y: 0.0, yaw: 0.0}
objects:
  - id: red_mug
    reward: 1.0
    viewpoints:
      - {x: 2.0, y: 1.0, yaw: 0.5, observe_time: 2.0, p_success: 0.9}
      - {x: 2.5, y: 2.2, yaw: -1.2, observe_time: 2.0, p_success: 0.7}
  - id: cereal_box
    reward: 1.0
    viewpoints:
      - {x: 4.0, y: -1.0, yaw: 0.0, observe_time: 3.0, p_success: 0.95}
      - {x: 3.2, y: -2.0, yaw: 1.0, observe_time: 3.0, p_success: 0.8}
  - id: blue_bowl
    reward: 2.0
    viewpoints:
      - {x: 6.0, y: 3.0, yaw: 2.0, observe_time: 2.5}
      - {x: 5.0, y: 4.0, yaw: -0.8, observe_time: 2.5, p_success: 0.85}
      - {x: 7.0, y: 2.0, yaw: 3.0, observe_time: 2.5, p_success: 0.6}
  - id: green_bottle
    viewpoints:
      - {x: -3.0, y: 2.0, yaw: 0.2, observe_time: 1.5, p_success: 0.9}
      - {x: -2.0, y: 3.5, yaw: -1.6, observe_time: 1.5, p_success: 0.75}
  - id: yellow_can
    reward: 0.5
    viewpoints:
      - {x: 8.0, y: -4.0, yaw: 1.1, observe_time: 2.0, p_success: 0.9}
      - {x: 9.0, y: -3.0, yaw: 2.6, observe_time: 2.0}
