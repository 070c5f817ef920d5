# Derived from the reference fruit layouts (models/plants/README.md): fruit offsets are the fruit centre minus the plant
# position (mean over the scenario rows that use this template), sizes as listed there.
name: capsicum_7
height_m: 0.75
leaf_count: 45
leaf_length_min_m: 0.07
leaf_length_max_m: 0.2
canopy_radius_m: 0.27
fruits:
  - {offset_m: [-0.144, 0.121, 0.22], size_m: [0.065, 0.063, 0.082]}
  - {offset_m: [-0.123, 0.04, 0.293], size_m: [0.055, 0.056, 0.072]}
  - {offset_m: [-0.025, 0.153, 0.308], size_m: [0.054, 0.053, 0.063]}
  - {offset_m: [-0.098, 0.152, 0.316], size_m: [0.048, 0.061, 0.067]}
  - {offset_m: [-0.14, -0.027, 0.347], size_m: [0.083, 0.085, 0.089]}
  - {offset_m: [-0.01, 0.214, 0.338], size_m: [0.051, 0.051, 0.056]}
  - {offset_m: [0.012, -0.018, 0.371], size_m: [0.043, 0.045, 0.062]}
  - {offset_m: [-0.115, -0.124, 0.413], size_m: [0.07, 0.069, 0.074]}
