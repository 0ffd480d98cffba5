# A tin printed with the texture of OpenCV's box (data/images/box.png) in green (green_tin.png = box.png with
# B, G, R gains 0.45, 1.0, 0.35): the second target type of the simulated worlds.
label: green_tin
model_images: [data/images/green_tin.png]
histogram: {hue_bins: 30, saturation_bins: 32, min_saturation: 60, min_value: 40}
threshold: 0.3
min_area: 150
size: 0.36
size_tolerance: 0.5
identifier_images: [data/images/green_tin.png]
