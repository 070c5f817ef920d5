# Two views of scenario 1's first plant, for the reconstruct command's test.
views:
  - {position_m: [0.372, 0.974, 0.341], look_at_m: [0.147, 0.584, 0.441]}
  - {position_m: [0.537, 0.359, 0.591], look_at_m: [0.147, 0.584, 0.441]}
