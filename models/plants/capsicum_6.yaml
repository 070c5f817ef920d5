# Derived from the reference fruit layouts (models/plants/README.md): fruit offsets are the fruit centre minus the plant
# position (mean over the scenario rows that use this template), sizes as listed there.
name: capsicum_6
height_m: 0.8
leaf_count: 45
leaf_length_min_m: 0.07
leaf_length_max_m: 0.2
canopy_radius_m: 0.25
fruits:
  - {offset_m: [-0.147, 0.0891, 0.2193], size_m: [0.078, 0.081, 0.09]}
  - {offset_m: [-0.129, -0.0019, 0.283], size_m: [0.075, 0.074, 0.085]}
  - {offset_m: [-0.087, 0.115, 0.318], size_m: [0.064, 0.067, 0.075]}
  - {offset_m: [-0.123, -0.0058, 0.378], size_m: [0.076, 0.079, 0.09]}
  - {offset_m: [-0.0199, -0.0177, 0.372], size_m: [0.052, 0.052, 0.062]}
  - {offset_m: [-0.0121, 0.168, 0.467], size_m: [0.06, 0.06, 0.062]}
  - {offset_m: [-0.082, -0.1199, 0.486], size_m: [0.061, 0.064, 0.074]}
