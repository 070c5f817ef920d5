# Derived from the reference fruit layouts (models/plants/README.md): fruit offsets are the fruit centre minus the plant
# position (mean over the scenario rows that use this template), sizes as listed there.
name: capsicum_4
height_m: 0.77
leaf_count: 32
leaf_length_min_m: 0.07
leaf_length_max_m: 0.19
canopy_radius_m: 0.23
fruits:
  - {offset_m: [-0.134, 0.056, 0.379], size_m: [0.081, 0.08, 0.09]}
  - {offset_m: [-0.001, 0.06, 0.372], size_m: [0.052, 0.052, 0.062]}
  - {offset_m: [-0.086, -0.056, 0.487], size_m: [0.063, 0.067, 0.074]}
  - {offset_m: [-0.055, 0.0, 0.543], size_m: [0.041, 0.039, 0.051]}
