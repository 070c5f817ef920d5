# The baseline's capsicum_plant_6_no_fruits (scenario 1's two fruitless plants): the capsicum_6 plant
# without its fruits, about 0.8 m tall and dense (its mesh has ~79 leaf components; 75 is our maximum).
name: capsicum_6_no_fruits
height_m: 0.8
leaf_count: 75
leaf_length_min_m: 0.07
leaf_length_max_m: 0.2
canopy_radius_m: 0.25
fruits: []
