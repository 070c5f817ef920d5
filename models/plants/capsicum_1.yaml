# Derived from the reference fruit layouts (models/plants/README.md), which list no fruits for
# this template:
# foliage only.
# The Gazebo plant is 0.36 m tall; 0.40 m is the smallest height this harness allows.
name: capsicum_1
height_m: 0.4
leaf_count: 24
leaf_length_min_m: 0.05
leaf_length_max_m: 0.14
canopy_radius_m: 0.18
fruits: []
