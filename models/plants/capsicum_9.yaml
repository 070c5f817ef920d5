# Derived from the reference fruit layouts (models/plants/README.md): fruit offsets are the fruit centre minus the plant
# position (mean over the scenario rows that use this template), sizes as listed there.
name: capsicum_9
height_m: 0.7
leaf_count: 42
leaf_length_min_m: 0.06
leaf_length_max_m: 0.18
canopy_radius_m: 0.22
fruits:
  - {offset_m: [0.055, -0.027, 0.319], size_m: [0.021, 0.023, 0.034]}
