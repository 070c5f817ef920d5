# Derived from the reference fruit layouts (models/plants/README.md): fruit offsets are the fruit centre minus the plant
# position (mean over the scenario rows that use this template), sizes as listed there.
name: capsicum_8
height_m: 0.8
leaf_count: 44
leaf_length_min_m: 0.07
leaf_length_max_m: 0.2
canopy_radius_m: 0.27
fruits:
  - {offset_m: [-0.024, 0.123, 0.36], size_m: [0.052, 0.054, 0.063]}
  - {offset_m: [-0.169, 0.121, 0.388], size_m: [0.068, 0.068, 0.082]}
  - {offset_m: [0.033, 0.153, 0.382], size_m: [0.062, 0.064, 0.059]}
  - {offset_m: [0.033, -0.067, 0.389], size_m: [0.042, 0.05, 0.056]}
  - {offset_m: [0.005, 0.121, 0.521], size_m: [0.041, 0.037, 0.056]}
