# Derived from the reference fruit layouts (models/plants/README.md): fruit offsets are the fruit centre minus the plant
# position (mean over the scenario rows that use this template), sizes as listed there.
name: capsicum_5
height_m: 1.1
leaf_count: 46
leaf_length_min_m: 0.08
leaf_length_max_m: 0.2
canopy_radius_m: 0.27
fruits:
  - {offset_m: [-0.193, 0.024, 0.601], size_m: [0.076, 0.084, 0.089]}
  - {offset_m: [0.0, 0.077, 0.659], size_m: [0.059, 0.055, 0.067]}
  - {offset_m: [-0.167, -0.078, 0.669], size_m: [0.076, 0.071, 0.082]}
  - {offset_m: [0.042, 0.121, 0.707], size_m: [0.05, 0.047, 0.055]}
  - {offset_m: [-0.117, 0.026, 0.752], size_m: [0.07, 0.062, 0.074]}
