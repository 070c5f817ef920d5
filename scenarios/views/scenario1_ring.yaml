# A ring of free-flying camera views around the two fruit-bearing plants of scenario 1, for
# `nbvsc reconstruct`. Per plant: 12 azimuths every 30 deg on a 0.45 m circle around the centroid of
# its fruits, alternately 0.1 m below and 0.15 m above it, looking at the centroid; views that would
# sit inside a plant's canopy (within 0.22 m of a stem) or the arm's pole are left out.
views:
  - {position_m: [0.372, 0.974, 0.341], look_at_m: [0.147, 0.584, 0.441]}
  - {position_m: [0.147, 1.034, 0.591], look_at_m: [0.147, 0.584, 0.441]}
  - {position_m: [-0.078, 0.974, 0.341], look_at_m: [0.147, 0.584, 0.441]}
  - {position_m: [-0.243, 0.809, 0.591], look_at_m: [0.147, 0.584, 0.441]}
  - {position_m: [0.372, 0.194, 0.341], look_at_m: [0.147, 0.584, 0.441]}
  - {position_m: [0.537, 0.359, 0.591], look_at_m: [0.147, 0.584, 0.441]}
  - {position_m: [0.008, 0.826, 0.463], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [-0.157, 0.990, 0.213], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [-0.382, 1.051, 0.463], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [-0.607, 0.990, 0.213], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [-0.771, 0.826, 0.463], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [-0.832, 0.601, 0.213], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [-0.771, 0.376, 0.463], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [-0.607, 0.211, 0.213], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [-0.382, 0.151, 0.463], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [-0.157, 0.211, 0.213], look_at_m: [-0.382, 0.601, 0.313]}
  - {position_m: [0.008, 0.376, 0.463], look_at_m: [-0.382, 0.601, 0.313]}
