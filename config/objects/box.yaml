# The textured box of OpenCV's samples (data/images/box.png) for the SIFT identifier.
label: box
model_images: [data/images/box.png]
histogram: {hue_bins: 30, saturation_bins: 32, min_saturation: 20, min_value: 40}
threshold: 0.3
min_area: 300
size: 0.2
identifier_images: [data/images/box.png]
