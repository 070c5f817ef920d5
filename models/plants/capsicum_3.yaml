# Derived from the reference fruit layouts (models/plants/README.md): fruit offsets are the fruit centre minus the plant
# position (mean over the scenario rows that use this template), sizes as listed there.
name: capsicum_3
height_m: 0.8
leaf_count: 34
leaf_length_min_m: 0.07
leaf_length_max_m: 0.19
canopy_radius_m: 0.22
fruits:
  - {offset_m: [-0.038, -0.021, 0.439], size_m: [0.064, 0.064, 0.071]}
  - {offset_m: [-0.07, 0.056, 0.45], size_m: [0.073, 0.077, 0.083]}
  - {offset_m: [-0.036, -0.042, 0.543], size_m: [0.058, 0.062, 0.069]}
  - {offset_m: [0.002, 0.008, 0.588], size_m: [0.047, 0.048, 0.054]}
