# The default demo world: the TurtleBot3 office map (data/maps/turtlebot3_office_real) with
# five targets and three decoys. Decoys wear a target's colours without its texture (a blurred
# copy), so the colour-histogram detector proposes them and the SIFT identifier must reject them.
# Paths are relative to this file or to the package. x, y: centre of the base in the map frame
# (m); z: height of the base; size: [x, y, z] extents (m; a cylinder's diameter is x). A box
# shows its texture on each vertical face; a cylinder (a cup, a tin) shows it from every side.
name: office
map: data/maps/turtlebot3_office_real/map_office_raw.yaml
start: {x: -0.38, y: 0.98, yaw: 0.0}
wall_height: 2.0
objects:
  - {id: cup_kitchen, label: red_cup, role: target, shape: cylinder, x: 2.0, y: 3.5, size: [0.3, 0.3, 0.36], texture: data/images/red_cup_model.png}
  - {id: cup_desk, label: red_cup, role: target, shape: cylinder, x: 4.0, y: 0.5, size: [0.3, 0.3, 0.36], texture: data/images/red_cup_model.png}
  - {id: cup_corner, label: red_cup, role: target, shape: cylinder, x: 5.0, y: 1.0, size: [0.3, 0.3, 0.36], texture: data/images/red_cup_model.png}
  - {id: tin_shelf, label: green_tin, role: target, shape: cylinder, x: -1.5, y: 3.0, size: [0.32, 0.32, 0.3], texture: data/images/box.png, tint: [0.35, 1.0, 0.45]}
  - {id: tin_hall, label: green_tin, role: target, shape: cylinder, x: -0.5, y: -3.5, size: [0.32, 0.32, 0.3], texture: data/images/box.png, tint: [0.35, 1.0, 0.45]}
  - {id: decoy_red_1, label: red_cup, role: decoy, shape: cylinder, x: 2.5, y: 2.0, size: [0.3, 0.3, 0.36], texture: data/images/red_cup_crop.png, texture_blur: 6}
  - {id: decoy_red_2, label: red_cup, role: decoy, shape: box, x: 0.5, y: 4.0, yaw: 0.3, size: [0.3, 0.3, 0.36], texture: data/images/red_cup_crop.png, texture_blur: 6}
  - {id: decoy_green, label: green_tin, role: decoy, shape: cylinder, x: 3.3, y: 3.0, size: [0.32, 0.32, 0.3], texture: data/images/box.png, tint: [0.35, 1.0, 0.45], texture_blur: 12}
