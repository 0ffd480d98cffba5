# The red cup of test/data/images/coffee.png (scikit-image, CC0): a crop of its glazed side.
label: red_cup
model_images: [data/images/red_cup_crop.png]   # relative to the package
histogram: {hue_bins: 30, saturation_bins: 32, min_saturation: 60, min_value: 40}
threshold: 0.3          # on the normalised back-projection, (0, 1)
min_area: 150           # px
max_area: 10000000      # px
size: 0.25              # m, largest extent (cup on its saucer)
size_tolerance: 0.5
identifier_images: [data/images/red_cup_model.png]   # the whole cup: textured enough for SIFT
