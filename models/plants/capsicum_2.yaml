# Derived from the reference fruit layouts (models/plants/README.md), which list no fruits for
# this template:
# foliage only.
name: capsicum_2
height_m: 0.43
leaf_count: 22
leaf_length_min_m: 0.05
leaf_length_max_m: 0.15
canopy_radius_m: 0.19
fruits: []
