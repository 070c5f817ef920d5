# The paper's protocol with one speed switch on: the superellipsoid fits clamp their steps onto the
# bounds instead of Ceres' projected line search (docs/defaults.md, "Other switches"). Read beside
# experiments/paper.yaml: the same scenarios, planners, seeds and budget; only this key differs.
# What it buys and costs: docs/performance.md, "Speed switches on the paper protocol".
#   nbvsc run experiments/speed_clamped_steps.yaml -j 2 --out out/speed_clamped_steps
name: speed_clamped_steps
description: >-
  The paper's protocol (3 scenarios x 3 planners x seeds 0-9 x 120 s) with the fits' steps clamped
  onto the bounds (fit.projected_line_search=false).
scenarios: [../scenarios/scenario1.yaml, ../scenarios/scenario2.yaml, ../scenarios/scenario3.yaml]
planners: [nbvsc, rvp, rvp_vpd]
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
budget_s: 120
overrides:
  - reconstruction.completion.fit.projected_line_search=false
